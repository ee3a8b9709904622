// window.h — the window system for drt view: GLFW set up and torn down, one window with no
// client API, and the Vulkan context options that let it present to that window.
#pragma once

#include "app/options.h"
#include "vk/context.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <cstdint>

namespace drt {

// glfwInit / glfwTerminate; an Error naming the reason when there is no display.
struct Glfw {
    Glfw();
    ~Glfw();
    Glfw(const Glfw&) = delete;
    Glfw& operator=(const Glfw&) = delete;
};

struct Window {
    GLFWwindow* handle = nullptr;
    Window(uint32_t width, uint32_t height);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;
    VkExtent2D framebuffer() const; // {0, 0} while minimised
};

VkSurfaceKHR create_surface(VkInstance instance, GLFWwindow* window);
// The device from the options, with the window system's instance extensions, the swapchain
// extension and the window's surface.
vk::ContextOptions window_context_options(const Options& options, GLFWwindow* window);

} // namespace drt
