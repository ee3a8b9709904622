// window.cpp — GLFW (https://www.glfw.org/docs/latest/vulkan_guide.html): no client API, the
// instance extensions it asks for, and a surface made once the instance exists.
#include "viewer/window.h"

#include "error.h"

#include <string>

namespace drt {

static std::string glfw_error = "unknown reason"; // the last GLFW error, for our one line
static void on_glfw_error(int, const char* text) { glfw_error = text; }

Glfw::Glfw() {
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit())
        throw Error("drt view needs a display (" + glfw_error +
                    "); use drt render SCENE --out IMAGE.exr, or run under xvfb-run");
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        throw Error("drt view: the window system offers no Vulkan surface (" + glfw_error +
                    "); use drt render SCENE --out IMAGE.exr");
    }
}

Glfw::~Glfw() { glfwTerminate(); }

Window::Window(uint32_t width, uint32_t height) {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    handle = glfwCreateWindow(int(width), int(height), "drt", nullptr, nullptr);
    if (!handle) throw Error("cannot open a window (" + glfw_error + ")");
}

Window::~Window() { glfwDestroyWindow(handle); }

VkExtent2D Window::framebuffer() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(handle, &w, &h);
    if (w <= 0 || h <= 0) return {0, 0};
    return {uint32_t(w), uint32_t(h)};
}

VkSurfaceKHR create_surface(VkInstance instance, GLFWwindow* window) {
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    vk::check(glfwCreateWindowSurface(instance, window, nullptr, &surface),
              "glfwCreateWindowSurface");
    return surface;
}

vk::ContextOptions window_context_options(const Options& o, GLFWwindow* window) {
    vk::ContextOptions c;
    c.device = o.device;
    c.validation = o.validate;
    uint32_t n = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&n);
    if (!names) throw Error("drt view: no Vulkan surface extensions (" + glfw_error + ")");
    c.instance_extensions.assign(names, names + n);
    c.device_extensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
    c.make_surface = [window](VkInstance instance) { return create_surface(instance, window); };
    return c;
}

} // namespace drt
