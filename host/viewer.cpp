// viewer.cpp — `drt view`: a GLFW window (no client API) presenting through a Vulkan swapchain
// on the renderer's own device. Each frame adds a slice of samples to the Renderer's
// accumulation (whole samples, or bands of rows of one sample when a sample takes longer than a
// frame) and display.comp tone-maps sum / count into 8-bit pixels that are copied into the
// swapchain image. Input moves the camera or switches sampler, bounces, lens and motion blur;
// every change restarts the accumulation.
#include "viewer.h"

#include "display_spv.h"
#include "image_io.h"
#include "render.h"
#include "scene/gltf.h"
#include "vk/context.h"
#include "vk/pipeline.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/gtc/quaternion.hpp>
#include <memory>

namespace drt {
namespace {

// ---- Knobs, with their reasons ------------------------------------------------------------------

// Wall time a frame's rendering aims at: 50-100 ms keeps the window responsive on lavapipe;
// a GPU reaches it with many samples per frame.
constexpr double FRAME_TARGET_SECONDS = 0.075;
// How fast the work per frame may grow from one frame to the next: the first estimates (a few
// rows) are dominated by fixed costs and would overshoot.
constexpr double WORK_GROWTH = 4.0;
// Whole samples one pass may add: a bound on a single submit however fast the device is.
constexpr uint32_t MAX_SAMPLES_PER_PASS = 1024;
// Rows of a band, the unit of a partial pass: one workgroup high (Renderer::render_bands).
constexpr uint32_t BAND_ROWS = gpu::WORKGROUP_SIZE_Y;
// Rows of a band when whole samples are added: the Renderer's tile height, few dispatches.
constexpr uint32_t FULL_PASS_ROWS = 256;
// When one sample of the image takes longer than a frame (lavapipe at 512 x 512), a restart
// first renders one sample of a preview this many times smaller per side (1/16 of the work), so
// a moving camera shows a whole, coarse image at once instead of a few bands.
constexpr uint32_t PREVIEW_DIVISOR = 4;
// Camera motion per input event, relative to the scene's size or the pivot distance.
constexpr float ORBIT_RADIANS_PER_PIXEL = 0.005f;
constexpr float DOLLY_PER_WHEEL_STEP = 0.85f; // distance to the pivot, times this per notch
constexpr float FLY_STEP = 0.02f;             // of the bounds' diagonal, per key press/repeat
constexpr float MIN_PIVOT_DISTANCE = 1e-3f;   // of the diagonal: dolly never passes the pivot
// Forward never gets closer than this to straight up or down: orbiting past the pole would
// flip the image.
constexpr float MAX_PITCH_COS = 0.995f;
// Aperture steps: ] opens a pinhole to APERTURE_FIRST of the diagonal, then multiplies.
constexpr float APERTURE_FIRST = 0.002f;
constexpr float APERTURE_STEP = 1.5f;
constexpr float EXPOSURE_STEP = 0.5f; // EV per - or =

// The samplers the keys choose, in one place: key 1 + index. Adaptive is offered once the
// command line accepts it (host/options.cpp), the one list of what drt can render with.
constexpr std::array<uint32_t, 5> SAMPLERS = {gpu::SAMPLER_RANDOM, gpu::SAMPLER_REGULAR,
                                              gpu::SAMPLER_JITTERED, gpu::SAMPLER_SOBOL,
                                              gpu::SAMPLER_ADAPTIVE};

struct KeyHelp {
    const char* keys;
    const char* what;
};
constexpr KeyHelp KEYS[] = {
    {"left drag", "orbit around the pivot"},
    {"right/middle drag", "pan"},
    {"wheel", "dolly towards / away from the pivot"},
    {"W A S D, Q E", "fly forward, left, back, right, down, up"},
    {"F, Ctrl+left click", "focus the thin lens on the surface under the cursor"},
    {"[ ]", "close / open the aperture (fully closed is a pinhole)"},
    {"- =", "exposure down / up by 0.5 EV (no restart)"},
    {"1 2 3 4 5", "sampler: random, regular, jittered, sobol, adaptive"},
    {", .", "max bounces down / up"},
    {"M", "motion blur on / off"},
    {"Ctrl+S", "save the accumulation as EXR and PNG"},
    {"R", "restart the accumulation"},
    {"H", "print this help"},
    {"Esc", "quit"},
};

// ---- GLFW -------------------------------------------------------------------------------------

std::string glfw_error = "unknown reason"; // the last GLFW error, for the one line we print
void on_glfw_error(int, const char* text) {
    glfw_error = text;
}

struct Glfw {
    Glfw() {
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
    ~Glfw() { glfwTerminate(); }
    Glfw(const Glfw&) = delete;
    Glfw& operator=(const Glfw&) = delete;
};

struct Window {
    GLFWwindow* handle = nullptr;
    Window(uint32_t width, uint32_t height) {
        glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
        handle = glfwCreateWindow(int(width), int(height), "drt", nullptr, nullptr);
        if (!handle) throw Error("cannot open a window (" + glfw_error + ")");
    }
    ~Window() { glfwDestroyWindow(handle); }
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;
};

VkSurfaceKHR create_surface(VkInstance instance, GLFWwindow* window) {
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    vk::check(glfwCreateWindowSurface(instance, window, nullptr, &surface),
              "glfwCreateWindowSurface");
    return surface;
}

vk::ContextOptions context_options(const Options& o, GLFWwindow* window) {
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

// ---- Swapchain ----------------------------------------------------------------------------------

// The window's swapchain: images the display pixels are copied into (TRANSFER_DST), read back
// for screenshots when the surface allows TRANSFER_SRC. An 8-bit UNORM format is preferred and
// an SRGB one accepted: a buffer copy moves bytes unconverted, so either way the kernel writes
// sRGB-encoded bytes, exactly to_srgb8's.
class Swapchain {
  public:
    Swapchain(vk::Context& ctx, GLFWwindow* window) : ctx_(ctx), window_(window) {}
    ~Swapchain() { destroy(handle); }
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // For the window's size now; false while it has none (minimised).
    bool recreate();
    // A lost surface: a new one for the same window, then a new swapchain.
    void recreate_surface();

    VkSwapchainKHR handle = VK_NULL_HANDLE;
    VkExtent2D extent{0, 0};
    VkFormat format = VK_FORMAT_UNDEFINED;
    bool swap_rb = false;  // B8G8R8A8 byte order
    bool readable = false; // TRANSFER_SRC: screenshots read the presented image back
    std::vector<VkImage> images;
    std::vector<VkSemaphore> ready; // per image: its copy is done, present may start

  private:
    void destroy(VkSwapchainKHR swapchain);
    vk::Context& ctx_;
    GLFWwindow* window_;
};

void Swapchain::destroy(VkSwapchainKHR swapchain) {
    if (ctx_.device == VK_NULL_HANDLE) return;
    for (VkSemaphore s : ready)
        vkDestroySemaphore(ctx_.device, s, nullptr);
    ready.clear();
    images.clear();
    if (swapchain) vkDestroySwapchainKHR(ctx_.device, swapchain, nullptr);
}

static VkSurfaceFormatKHR choose_format(const std::vector<VkSurfaceFormatKHR>& formats) {
    const VkFormat preferred[] = {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM,
                                  VK_FORMAT_B8G8R8A8_SRGB, VK_FORMAT_R8G8B8A8_SRGB};
    for (VkFormat want : preferred)
        for (const auto& f : formats)
            if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return f;
    throw Error("the window offers no 8-bit RGBA/BGRA swapchain format");
}

bool Swapchain::recreate() {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    if (fw <= 0 || fh <= 0) return false;
    vkDeviceWaitIdle(ctx_.device);
    VkSurfaceCapabilitiesKHR caps;
    vk::check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_.physical, ctx_.surface, &caps),
              "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
    VkExtent2D e = caps.currentExtent;
    if (e.width == UINT32_MAX) e = {uint32_t(fw), uint32_t(fh)};
    e.width = std::clamp(e.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    e.height = std::clamp(e.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    if (e.width == 0 || e.height == 0) return false;
    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
        throw Error("the window's swapchain images cannot be copied into on " + ctx_.device_name());
    uint32_t n = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_.physical, ctx_.surface, &n, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(n);
    vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_.physical, ctx_.surface, &n, formats.data());
    VkSurfaceFormatKHR f = choose_format(formats);

    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = ctx_.surface;
    ci.minImageCount = caps.minImageCount + 1;
    if (caps.maxImageCount > 0) ci.minImageCount = std::min(ci.minImageCount, caps.maxImageCount);
    ci.imageFormat = f.format;
    ci.imageColorSpace = f.colorSpace;
    ci.imageExtent = e;
    ci.imageArrayLayers = 1;
    readable = caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    ci.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                    (readable ? VkImageUsageFlags(VK_IMAGE_USAGE_TRANSFER_SRC_BIT) : 0u);
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = caps.currentTransform;
    ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    if (!(caps.supportedCompositeAlpha & ci.compositeAlpha))
        ci.compositeAlpha = VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha &
                                                        -caps.supportedCompositeAlpha);
    ci.presentMode = VK_PRESENT_MODE_FIFO_KHR; // always there; a frame takes longer anyway
    ci.clipped = VK_TRUE;
    ci.oldSwapchain = handle;
    VkSwapchainKHR created = VK_NULL_HANDLE;
    vk::check(vkCreateSwapchainKHR(ctx_.device, &ci, nullptr, &created), "vkCreateSwapchainKHR");
    destroy(handle);
    handle = created;
    extent = e;
    format = f.format;
    swap_rb = f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_B8G8R8A8_SRGB;
    vkGetSwapchainImagesKHR(ctx_.device, handle, &n, nullptr);
    images.resize(n);
    vkGetSwapchainImagesKHR(ctx_.device, handle, &n, images.data());
    ready.resize(n);
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    for (auto& s : ready)
        vk::check(vkCreateSemaphore(ctx_.device, &si, nullptr, &s), "semaphore");
    return true;
}

void Swapchain::recreate_surface() {
    vkDeviceWaitIdle(ctx_.device);
    destroy(handle);
    handle = VK_NULL_HANDLE;
    vkDestroySurfaceKHR(ctx_.instance, ctx_.surface, nullptr);
    ctx_.surface = VK_NULL_HANDLE;
    ctx_.surface = create_surface(ctx_.instance, window_);
    VkBool32 ok = VK_FALSE;
    vkGetPhysicalDeviceSurfaceSupportKHR(ctx_.physical, ctx_.queue_family, ctx_.surface, &ok);
    if (!ok) throw Error("the window's new surface cannot be presented from " + ctx_.device_name());
}

// ---- CPU picking --------------------------------------------------------------------------------

// Nearest hit t > 0 of o + t d with the scene's triangles and spheres, or -1. Brute force:
// F is pressed rarely, and a million triangles take milliseconds.
float pick(const Scene& scene, glm::vec3 o, glm::vec3 d) {
    float best = -1.0f;
    auto take = [&](float t) {
        if (t > 0.0f && (best < 0.0f || t < best)) best = t;
    };
    for (const Triangle& tri : scene.triangles) { // Moller-Trumbore
        glm::vec3 e1 = tri.p[1] - tri.p[0], e2 = tri.p[2] - tri.p[0];
        glm::vec3 p = glm::cross(d, e2);
        float det = glm::dot(e1, p);
        if (std::abs(det) < 1e-12f) continue;
        glm::vec3 s = o - tri.p[0];
        float u = glm::dot(s, p) / det;
        if (u < 0.0f || u > 1.0f) continue;
        glm::vec3 q = glm::cross(s, e1);
        float v = glm::dot(d, q) / det;
        if (v < 0.0f || u + v > 1.0f) continue;
        take(glm::dot(e2, q) / det);
    }
    for (const Sphere& sp : scene.spheres) {
        glm::vec3 oc = o - sp.center;
        float a = glm::dot(d, d), b = glm::dot(oc, d), c = glm::dot(oc, oc) - sp.radius * sp.radius;
        float disc = b * b - a * c;
        if (disc < 0.0f) continue;
        float r = std::sqrt(disc);
        take((-b - r) / a);
        if (best < 0.0f) take((-b + r) / a); // inside the sphere
    }
    return best;
}

// ---- The view: camera and switches --------------------------------------------------------------

struct ViewCamera {
    glm::vec3 position, right, up, forward;
    glm::vec3 pivot; // what orbit turns around and dolly approaches
    float aperture = 0.0f;
    float focus = 1.0f;
};

bool sampler_accepted(uint32_t sampler) {
    // The command line is the one list of samplers drt renders with: ask it.
    std::string name = sampler_name(sampler);
    const char* argv[] = {"drt", "view", "scene.gltf", "--sampler", name.c_str(), "--spp", "1"};
    try {
        parse_options(7, const_cast<char**>(argv));
        return true;
    } catch (const Error&) {
        return false;
    }
}

std::string next_free_path(const std::string& stem, const std::string& ext) {
    for (int i = 1;; ++i) {
        char name[64];
        std::snprintf(name, sizeof(name), "%s-%03d%s", stem.c_str(), i, ext.c_str());
        if (!std::filesystem::exists(name)) return name;
    }
}

class Viewer {
  public:
    static Viewer* of(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }
    explicit Viewer(const Options& o);
    ~Viewer();
    Viewer(const Viewer&) = delete;
    Viewer& operator=(const Viewer&) = delete;
    int run();

  private:
    // Input (GLFW callbacks forward here).
    void on_key(int key, int mods);
    void on_button(int button, int action, int mods);
    void on_cursor(double x, double y);
    void on_scroll(double dy);
    void orbit(float dx, float dy);
    void pan(float dx, float dy);
    void fly(glm::vec3 move);
    void focus_at_cursor();
    void set_sampler(uint32_t sampler);
    void save();
    void print_help() const;

    // Rendering.
    uint32_t epoch_spp() const; // the jittered/regular stratification epoch
    uint64_t target_band_samples() const;
    gpu::SceneGlobals globals(uint32_t width, uint32_t height) const;
    gpu::SceneGlobals globals() const;
    VkExtent2D preview_extent() const;
    void bind_display();
    uint32_t features() const;
    void apply_changes();
    double render_slice();
    enum class Presented { Shown, Retry };
    Presented present(bool read_back);
    void write_screenshot();
    void update_title(double frame_seconds);

    const Options& o_;
    Glfw glfw_;
    Scene scene_;
    uint32_t width_ = 0, height_ = 0; // the first window size
    Window window_;
    vk::Context ctx_;
    FlatScene flat_;
    float diagonal_ = 1.0f;

    // What the user controls.
    ViewCamera camera_;
    uint32_t sampler_;
    uint32_t bounces_;
    bool motion_ = true;
    float exposure_;

    // Accumulation: done_ of total band-samples (one sample of one band of BAND_ROWS rows);
    // band-sample i is sample i / bands of band order_[i % bands], order_ interleaving the bands
    // so a part of a sample covers the whole image sparsely.
    std::unique_ptr<Renderer> renderer_;
    std::unique_ptr<Renderer> preview_; // made once a full sample proves slower than a frame
    bool preview_ready_ = false;        // it holds a sample of the current view
    uint32_t renderer_sampler_ = 0, renderer_features_ = 0;
    uint32_t bands_ = 0;
    std::vector<uint32_t> order_;
    uint64_t done_ = 0;
    double seconds_per_band_sample_ = 0.0; // kept across restarts: the scene costs the same
    uint64_t last_work_ = 1;
    std::chrono::steady_clock::time_point started_;
    uint32_t accumulation_ = 0; // restarts so far: names each "done" line
    bool restart_ = true, rebuild_ = true, redraw_ = true, reported_ = false;

    // Presentation.
    Swapchain swapchain_;
    bool stale_ = true, lost_ = false;
    std::unique_ptr<vk::ComputePipeline> display_;
    vk::Buffer pixels_, readback_;
    VkExtent2D pixels_extent_{0, 0};
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    VkSemaphore acquired_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;

    // Mouse.
    double cursor_x_ = 0.0, cursor_y_ = 0.0;
    bool orbiting_ = false, panning_ = false;
};

Scene load_scene(const Options& o) {
    Scene s = load_gltf(o.scene, LoadOptions{o.camera});
    for (const auto& w : s.warnings)
        std::fprintf(stderr, "drt: warning: %s\n", w.c_str());
    return s;
}

uint32_t resolved_width(const Options& o, const Scene& s) {
    uint32_t w, h;
    resolve_size(o, s.camera.aspect, w, h);
    return w;
}

uint32_t resolved_height(const Options& o, const Scene& s) {
    uint32_t w, h;
    resolve_size(o, s.camera.aspect, w, h);
    return h;
}

Viewer::Viewer(const Options& o)
    : o_(o), scene_(load_scene(o)), width_(resolved_width(o, scene_)),
      height_(resolved_height(o, scene_)), window_(width_, height_),
      ctx_(context_options(o, window_.handle)), flat_(flatten(scene_)), sampler_(o.sampler),
      bounces_(o.max_bounces), exposure_(o.exposure), swapchain_(ctx_, window_.handle) {
    if (flat_.bvh.depth > gpu::BVH_STACK_SIZE) throw Error("BVH too deep for the traversal stack");
    if (scene_.bounds_lo.x <= scene_.bounds_hi.x)
        diagonal_ = std::max(1e-6f, glm::length(scene_.bounds_hi - scene_.bounds_lo));
    const Camera& c = scene_.camera;
    camera_ = {c.position,        c.right,         c.up, c.forward, c.position,
               c.aperture_radius, c.focus_distance};
    glm::vec3 centre = 0.5f * (scene_.bounds_lo + scene_.bounds_hi);
    float d = glm::dot(centre - c.position, c.forward);
    camera_.pivot = c.position + c.forward * (d > 0.0f ? d : 0.5f * diagonal_);

    display_ = std::make_unique<vk::ComputePipeline>(
        ctx_, std::span<const uint32_t>(display_spv, sizeof(display_spv) / sizeof(uint32_t)),
        std::vector<VkDescriptorType>(gpu::DISPLAY_BINDING_COUNT,
                                      VK_DESCRIPTOR_TYPE_STORAGE_BUFFER),
        static_cast<uint32_t>(sizeof(gpu::DisplayParams)));
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = ctx_.command_pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    vk::check(vkAllocateCommandBuffers(ctx_.device, &ai, &cmd_), "vkAllocateCommandBuffers");
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    vk::check(vkCreateSemaphore(ctx_.device, &si, nullptr, &acquired_), "vkCreateSemaphore");
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    vk::check(vkCreateFence(ctx_.device, &fi, nullptr, &fence_), "vkCreateFence");

    GLFWwindow* w = window_.handle;
    glfwSetWindowUserPointer(w, this);
    glfwSetKeyCallback(w, [](GLFWwindow* w, int key, int, int action, int mods) {
        if (action != GLFW_RELEASE) of(w)->on_key(key, mods);
    });
    glfwSetMouseButtonCallback(w, [](GLFWwindow* w, int button, int action, int mods) {
        of(w)->on_button(button, action, mods);
    });
    glfwSetCursorPosCallback(w, [](GLFWwindow* w, double x, double y) { of(w)->on_cursor(x, y); });
    glfwSetScrollCallback(w, [](GLFWwindow* w, double, double dy) { of(w)->on_scroll(dy); });
    glfwSetFramebufferSizeCallback(w, [](GLFWwindow* w, int, int) { of(w)->stale_ = true; });
    glfwSetWindowRefreshCallback(w, [](GLFWwindow* w) { of(w)->redraw_ = true; });
}

Viewer::~Viewer() {
    if (ctx_.device == VK_NULL_HANDLE) return;
    vkDeviceWaitIdle(ctx_.device);
    if (fence_) vkDestroyFence(ctx_.device, fence_, nullptr);
    if (acquired_) vkDestroySemaphore(ctx_.device, acquired_, nullptr);
    if (cmd_) vkFreeCommandBuffers(ctx_.device, ctx_.command_pool, 1, &cmd_);
}

// ---- Input --------------------------------------------------------------------------------------

void Viewer::print_help() const {
    std::printf("drt view keys:\n");
    for (const KeyHelp& k : KEYS)
        std::printf("  %-20s %s\n", k.keys, k.what);
    std::fflush(stdout);
}

void Viewer::on_key(int key, int mods) {
    const bool ctrl = mods & GLFW_MOD_CONTROL;
    const float step = FLY_STEP * diagonal_;
    switch (key) {
    case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window_.handle, GLFW_TRUE);
        return;
    case GLFW_KEY_H:
        print_help();
        return;
    case GLFW_KEY_R:
        std::printf("drt view: restart\n");
        restart_ = true;
        break;
    case GLFW_KEY_S:
        if (ctrl)
            save();
        else
            fly(-step * camera_.forward);
        return;
    case GLFW_KEY_W:
        fly(step * camera_.forward);
        return;
    case GLFW_KEY_A:
        fly(-step * camera_.right);
        return;
    case GLFW_KEY_D:
        fly(step * camera_.right);
        return;
    case GLFW_KEY_Q:
        fly(-step * camera_.up);
        return;
    case GLFW_KEY_E:
        fly(step * camera_.up);
        return;
    case GLFW_KEY_F:
        focus_at_cursor();
        return;
    case GLFW_KEY_LEFT_BRACKET:
    case GLFW_KEY_RIGHT_BRACKET: {
        float first = APERTURE_FIRST * diagonal_;
        float& a = camera_.aperture;
        if (key == GLFW_KEY_RIGHT_BRACKET)
            a = a > 0.0f ? a * APERTURE_STEP : first;
        else
            a = a / APERTURE_STEP < first * 0.999f ? 0.0f : a / APERTURE_STEP;
        std::printf("drt view: aperture radius %g%s\n", a, a > 0.0f ? "" : " (pinhole)");
        restart_ = true;
        break;
    }
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
        exposure_ +=
            (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT) ? -EXPOSURE_STEP : EXPOSURE_STEP;
        std::printf("drt view: exposure %+.1f EV\n", exposure_);
        redraw_ = true;
        break;
    case GLFW_KEY_COMMA:
    case GLFW_KEY_PERIOD:
        if (key == GLFW_KEY_COMMA && bounces_ > 0) --bounces_;
        if (key == GLFW_KEY_PERIOD && bounces_ < MAX_BOUNCES) ++bounces_;
        std::printf("drt view: max bounces %u\n", bounces_);
        restart_ = true;
        break;
    case GLFW_KEY_M:
        motion_ = !motion_;
        std::printf("drt view: motion blur %s\n", motion_ ? "on" : "off");
        restart_ = true;
        break;
    default:
        if (key >= GLFW_KEY_1 && key < GLFW_KEY_1 + int(SAMPLERS.size()))
            set_sampler(SAMPLERS[key - GLFW_KEY_1]);
        return;
    }
    std::fflush(stdout);
}

void Viewer::set_sampler(uint32_t sampler) {
    if (!sampler_accepted(sampler)) {
        std::printf("drt view: the %s sampler is not available yet\n", sampler_name(sampler));
    } else {
        sampler_ = sampler;
        std::printf("drt view: sampler %s", sampler_name(sampler));
        if (sampler == gpu::SAMPLER_REGULAR && epoch_spp() != o_.spp)
            std::printf(" (an n x n grid: %u spp instead of %u)", epoch_spp(), o_.spp);
        std::printf("\n");
        rebuild_ = true;
    }
    std::fflush(stdout);
}

void Viewer::on_button(int button, int action, int mods) {
    // The cursor is where the last motion event put it, not where glfwGetCursorPos says it is
    // now: events may be processed after the pointer moved on (scripted input, slow frames).
    bool down = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_LEFT && down && (mods & GLFW_MOD_CONTROL)) {
        focus_at_cursor();
        return;
    }
    if (button == GLFW_MOUSE_BUTTON_LEFT) orbiting_ = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT || button == GLFW_MOUSE_BUTTON_MIDDLE) panning_ = down;
}

void Viewer::on_cursor(double x, double y) {
    float dx = float(x - cursor_x_), dy = float(y - cursor_y_);
    cursor_x_ = x;
    cursor_y_ = y;
    if (dx == 0.0f && dy == 0.0f) return;
    if (orbiting_)
        orbit(dx, dy);
    else if (panning_)
        pan(dx, dy);
}

void Viewer::on_scroll(double dy) {
    ViewCamera& c = camera_;
    float dist = glm::length(c.pivot - c.position);
    float next =
        std::max(MIN_PIVOT_DISTANCE * diagonal_, dist * std::pow(DOLLY_PER_WHEEL_STEP, float(dy)));
    c.position = c.pivot - c.forward * next;
    restart_ = true;
}

void Viewer::orbit(float dx, float dy) {
    ViewCamera& c = camera_;
    const glm::vec3 world_up(0.0f, 1.0f, 0.0f);
    glm::quat yaw = glm::angleAxis(-dx * ORBIT_RADIANS_PER_PIXEL, world_up);
    glm::quat pitch = glm::angleAxis(-dy * ORBIT_RADIANS_PER_PIXEL, c.right);
    glm::quat r = yaw * pitch;
    if (std::abs(glm::dot(r * c.forward, world_up)) > MAX_PITCH_COS) r = yaw; // not over a pole
    c.position = c.pivot + r * (c.position - c.pivot);
    c.right = glm::normalize(r * c.right);
    c.up = glm::normalize(r * c.up);
    c.forward = glm::normalize(r * c.forward);
    restart_ = true;
}

void Viewer::pan(float dx, float dy) {
    ViewCamera& c = camera_;
    // The pivot's plane follows the cursor: one pixel there spans this many scene units.
    float per_pixel = glm::length(c.pivot - c.position) * 2.0f *
                      std::tan(0.5f * scene_.camera.yfov) /
                      float(std::max(1u, swapchain_.extent.height));
    glm::vec3 move = (-dx * c.right + dy * c.up) * per_pixel;
    c.position += move;
    c.pivot += move;
    restart_ = true;
}

void Viewer::fly(glm::vec3 move) {
    camera_.position += move;
    camera_.pivot += move;
    restart_ = true;
}

void Viewer::focus_at_cursor() {
    int ww, wh, fw, fh;
    glfwGetWindowSize(window_.handle, &ww, &wh);
    glfwGetFramebufferSize(window_.handle, &fw, &fh);
    if (ww <= 0 || wh <= 0 || fw <= 0 || fh <= 0) return;
    // The pinhole ray through the cursor, as camera.glsl builds it: its view-axis component is
    // 1, so the hit's t is the focus distance along the view axis.
    float fx = float(cursor_x_ * fw / ww), fy = float(cursor_y_ * fh / wh);
    float t = std::tan(0.5f * scene_.camera.yfov);
    float px = (2.0f * fx / float(fw) - 1.0f) * t * float(fw) / float(fh);
    float py = (1.0f - 2.0f * fy / float(fh)) * t;
    const ViewCamera& c = camera_;
    glm::vec3 d = px * c.right + py * c.up + c.forward;
    float hit = pick(scene_, c.position, d);
    if (hit <= 0.0f) {
        std::printf("drt view: nothing under the cursor to focus on\n");
    } else {
        camera_.focus = hit;
        std::printf("drt view: focus distance %g%s\n", hit,
                    camera_.aperture > 0.0f ? "" : " (open the aperture with ] to see it)");
        restart_ = true;
    }
    std::fflush(stdout);
}

void Viewer::save() {
    if (!renderer_) return;
    std::string exr = !o_.out.empty() ? o_.out : next_free_path("drt-view", ".exr");
    std::string png =
        !o_.png.empty() ? o_.png : std::filesystem::path(exr).replace_extension(".png").string();
    try {
        Image image{renderer_->globals().width, renderer_->globals().height, renderer_->image()};
        write_exr(exr, image);
        write_png(png, image, exposure_);
        std::printf("drt view: saved %s and %s (%.1f spp)\n", exr.c_str(), png.c_str(),
                    double(done_) / bands_);
    } catch (const Error& e) {
        std::printf("drt view: not saved: %s\n", e.what());
    }
    std::fflush(stdout);
}

// ---- Rendering ----------------------------------------------------------------------------------

uint32_t Viewer::epoch_spp() const {
    if (sampler_ != gpu::SAMPLER_REGULAR) return o_.spp;
    uint32_t n = std::max(1u, uint32_t(std::lround(std::sqrt(double(o_.spp)))));
    return n * n; // the nearest square: regular traces an n x n grid
}

uint64_t Viewer::target_band_samples() const {
    uint32_t spp = o_.spp_given || o_.frames > 0 ? epoch_spp() : MAX_SPP;
    return uint64_t(spp) * bands_;
}

uint32_t Viewer::features() const {
    // The lens and the shutter are the user's now: the kernel is specialised for what they use.
    uint32_t f = flat_.features & ~(gpu::FEATURE_THIN_LENS | gpu::FEATURE_MOTION);
    if (camera_.aperture > 0.0f) f |= gpu::FEATURE_THIN_LENS;
    if (motion_) f |= flat_.features & gpu::FEATURE_MOTION;
    return f;
}

gpu::SceneGlobals Viewer::globals() const {
    return globals(swapchain_.extent.width, swapchain_.extent.height);
}

VkExtent2D Viewer::preview_extent() const {
    const VkExtent2D e = swapchain_.extent;
    return {(e.width + PREVIEW_DIVISOR - 1) / PREVIEW_DIVISOR,
            (e.height + PREVIEW_DIVISOR - 1) / PREVIEW_DIVISOR};
}

void Viewer::bind_display() {
    display_->bind_buffer(gpu::DISPLAY_BINDING_ACCUM, renderer_->buffer(gpu::BINDING_ACCUM));
    display_->bind_buffer(gpu::DISPLAY_BINDING_PIXELS, pixels_);
    // Without a preview the binding still needs a buffer; the kernel does not read it then.
    display_->bind_buffer(gpu::DISPLAY_BINDING_PREVIEW,
                          (preview_ ? preview_ : renderer_)->buffer(gpu::BINDING_ACCUM));
}

gpu::SceneGlobals Viewer::globals(uint32_t width, uint32_t height) const {
    RenderSettings s;
    s.width = width;
    s.height = height;
    s.spp = epoch_spp();
    s.sampler = sampler_;
    s.max_bounces = bounces_;
    s.seed = o_.seed;
    gpu::SceneGlobals g = make_globals(scene_, flat_, s);
    const ViewCamera& c = camera_;
    g.camera_position = glm::vec4(c.position, 1.0f);
    g.camera_right = glm::vec4(c.right, 0.0f);
    g.camera_up = glm::vec4(c.up, 0.0f);
    g.camera_forward = glm::vec4(c.forward, 0.0f);
    g.aperture_radius = c.aperture;
    g.focus_distance = c.focus;
    if (!motion_) g.shutter_close = g.shutter_open;
    return g;
}

void Viewer::apply_changes() {
    const VkExtent2D e = swapchain_.extent;
    uint32_t f = features();
    if (renderer_ &&
        (renderer_->globals().width != e.width || renderer_->globals().height != e.height ||
         renderer_sampler_ != sampler_ || renderer_features_ != f))
        rebuild_ = true;
    if (rebuild_) {
        // A new size, sampler (a specialization constant) or feature set: a new Renderer, the
        // old one released first so the two never hold memory together.
        renderer_.reset();
        preview_.reset();
        uint32_t saved = flat_.features;
        flat_.features = f;
        renderer_ = std::make_unique<Renderer>(
            ctx_, flat_, globals(), sampler_, 1u,
            AdaptiveSettings{o_.adaptive_threshold, o_.adaptive_depth});
        flat_.features = saved;
        renderer_sampler_ = sampler_;
        renderer_features_ = f;
        if (pixels_extent_.width != e.width || pixels_extent_.height != e.height) {
            // Same size (a new sampler, lens): the old pixels stay until new samples cover them.
            pixels_ = vk::Buffer(ctx_, uint64_t(e.width) * e.height * 4,
                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "display pixels");
            pixels_.fill_zero(); // black where nothing was sampled yet
            pixels_extent_ = e;
        }
        bind_display();
        bands_ = (e.height + BAND_ROWS - 1) / BAND_ROWS;
        // Bit-reversed band order: any prefix of it is spread evenly over the image.
        uint32_t bits = 0;
        while ((1u << bits) < bands_)
            ++bits;
        order_.clear();
        for (uint32_t i = 0; i < (1u << bits); ++i) {
            uint32_t r = 0;
            for (uint32_t b = 0; b < bits; ++b)
                r |= ((i >> b) & 1u) << (bits - 1 - b);
            if (r < bands_) order_.push_back(r * BAND_ROWS);
        }
    } else if (restart_) {
        renderer_->set_globals(globals());
        if (preview_)
            preview_->set_globals(globals(preview_extent().width, preview_extent().height));
    }
    if (rebuild_ || restart_) {
        done_ = 0;
        preview_ready_ = false;
        ++accumulation_;
        reported_ = false;
        redraw_ = true;
        started_ = std::chrono::steady_clock::now();
    }
    rebuild_ = restart_ = false;
}

// The bands of a pass over every row.
std::vector<uint32_t> full_pass(uint32_t height) {
    std::vector<uint32_t> starts;
    for (uint32_t y = 0; y < height; y += FULL_PASS_ROWS)
        starts.push_back(y);
    return starts;
}

// Adds the next slice of band-samples; returns the seconds it took.
double Viewer::render_slice() {
    const uint64_t total = target_band_samples();
    uint64_t work;
    if (o_.frames > 0) { // scripted: an even, timing-independent split over the frames
        work = (total + o_.frames - 1) / o_.frames;
    } else if (seconds_per_band_sample_ > 0.0) {
        double ideal = FRAME_TARGET_SECONDS / seconds_per_band_sample_;
        work = uint64_t(std::clamp(ideal, 1.0, double(last_work_) * WORK_GROWTH));
    } else {
        work = 1;
    }
    work = std::min(work, total - done_);
    last_work_ = std::max<uint64_t>(1, work);
    const bool slow = seconds_per_band_sample_ * bands_ > FRAME_TARGET_SECONDS;
    if (slow && o_.frames == 0 && done_ < bands_ && !preview_ready_) {
        const VkExtent2D p = preview_extent();
        if (!preview_) {
            uint32_t saved = flat_.features;
            flat_.features = renderer_features_;
            preview_ =
                std::make_unique<Renderer>(ctx_, flat_, globals(p.width, p.height), sampler_, 1u,
                                           AdaptiveSettings{o_.adaptive_threshold,
                                                            o_.adaptive_depth});
            flat_.features = saved;
            bind_display();
        }
        preview_->render_bands(0, 1, full_pass(p.height), FULL_PASS_ROWS);
        preview_ready_ = true;
        // It took about 1/16 of a sample: this frame's own share is smaller.
        uint64_t share = bands_ / (PREVIEW_DIVISOR * PREVIEW_DIVISOR);
        work = std::max<uint64_t>(1, work > share ? work - share : 1);
    }
    auto t0 = std::chrono::steady_clock::now(); // the estimate is of full-resolution work only
    uint64_t end = done_ + work;
    while (done_ < end) {
        uint32_t sample = uint32_t(done_ / bands_);
        uint32_t band = uint32_t(done_ % bands_);
        if (band == 0 && end - done_ >= bands_) { // whole samples: all rows in one pass
            uint32_t k = uint32_t(std::min<uint64_t>((end - done_) / bands_, MAX_SAMPLES_PER_PASS));
            renderer_->render_bands(sample, k, full_pass(swapchain_.extent.height), FULL_PASS_ROWS);
            done_ += uint64_t(k) * bands_;
        } else { // part of one sample: the next bands in order_
            uint32_t n = uint32_t(std::min<uint64_t>(end - done_, bands_ - band));
            renderer_->render_bands(sample, 1, std::span(order_).subspan(band, n), BAND_ROWS);
            done_ += n;
        }
    }
    double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (work > 0) {
        double per = dt / double(work);
        // Smoothed: bands differ in cost (sky rows are cheap).
        seconds_per_band_sample_ =
            seconds_per_band_sample_ > 0.0 ? 0.5 * (seconds_per_band_sample_ + per) : per;
    }
    return dt;
}

Viewer::Presented Viewer::present(bool read_back) {
    VkDevice dev = ctx_.device;
    uint32_t index = 0;
    VkResult r = vkAcquireNextImageKHR(dev, swapchain_.handle, UINT64_MAX, acquired_,
                                       VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_ERROR_SURFACE_LOST_KHR) {
        (r == VK_ERROR_OUT_OF_DATE_KHR ? stale_ : lost_) = true;
        return Presented::Retry;
    }
    if (r == VK_SUBOPTIMAL_KHR)
        stale_ = true; // still usable: present, then recreate
    else
        vk::check(r, "vkAcquireNextImageKHR");

    const VkExtent2D e = swapchain_.extent;
    VkImage image = swapchain_.images[index];
    vk::check(vkResetCommandBuffer(cmd_, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk::check(vkBeginCommandBuffer(cmd_, &bi), "vkBeginCommandBuffer");
    const VkExtent2D pe = preview_extent();
    gpu::DisplayParams p{e.width,
                         e.height,
                         std::exp2(exposure_),
                         swapchain_.swap_rb ? 1u : 0u,
                         pe.width,
                         pe.height,
                         preview_ready_ ? PREVIEW_DIVISOR : 0u,
                         0u};
    display_->dispatch(cmd_, &p, (e.width + gpu::WORKGROUP_SIZE_X - 1) / gpu::WORKGROUP_SIZE_X,
                       (e.height + gpu::WORKGROUP_SIZE_Y - 1) / gpu::WORKGROUP_SIZE_Y);
    vk::compute_barrier(cmd_);

    auto layout = [&](VkImageLayout from, VkImageLayout to, VkAccessFlags src_access,
                      VkAccessFlags dst_access, VkPipelineStageFlags dst_stage) {
        VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
        b.srcAccessMask = src_access;
        b.dstAccessMask = dst_access;
        b.oldLayout = from;
        b.newLayout = to;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = image;
        b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, dst_stage, 0, 0, nullptr, 0,
                             nullptr, 1, &b);
    };
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {e.width, e.height, 1};
    // The acquire semaphore is waited on at the transfer stage, the barrier's source scope.
    layout(VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
           VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    vkCmdCopyBufferToImage(cmd_, pixels_.handle(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                           &region);
    VkImageLayout now = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    if (read_back) {
        layout(now, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT,
               VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
        now = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        readback_ = vk::Buffer(ctx_, uint64_t(e.width) * e.height * 4,
                               VK_BUFFER_USAGE_TRANSFER_DST_BIT, "screenshot", vk::Memory::Staging);
        vkCmdCopyImageToBuffer(cmd_, image, now, readback_.handle(), 1, &region);
        VkMemoryBarrier host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                             &host, 0, nullptr, 0, nullptr);
    }
    layout(now, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
           read_back ? VK_ACCESS_TRANSFER_READ_BIT : VK_ACCESS_TRANSFER_WRITE_BIT, 0,
           VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT);
    vk::check(vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");

    VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = &acquired_;
    si.pWaitDstStageMask = &wait_stage;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd_;
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = &swapchain_.ready[index];
    vk::check(vkQueueSubmit(ctx_.queue, 1, &si, fence_), "vkQueueSubmit");

    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &swapchain_.ready[index];
    pi.swapchainCount = 1;
    pi.pSwapchains = &swapchain_.handle;
    pi.pImageIndices = &index;
    r = vkQueuePresentKHR(ctx_.queue, &pi);
    vk::check(vkWaitForFences(dev, 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    vk::check(vkResetFences(dev, 1, &fence_), "vkResetFences");
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR)
        stale_ = true;
    else if (r == VK_ERROR_SURFACE_LOST_KHR)
        lost_ = true;
    else
        vk::check(r, "vkQueuePresentKHR");
    return Presented::Shown;
}

void Viewer::write_screenshot() {
    const VkExtent2D e = swapchain_.extent;
    std::vector<uint8_t> rgba(size_t(e.width) * e.height * 4);
    // What was presented, read back from the swapchain image; else the same bytes from the
    // buffer they were copied from.
    (swapchain_.readable ? readback_ : pixels_).download(rgba.data(), rgba.size());
    if (swapchain_.swap_rb)
        for (size_t i = 0; i < rgba.size(); i += 4)
            std::swap(rgba[i], rgba[i + 2]);
    write_png_rgba8(o_.screenshot, e.width, e.height, rgba);
    std::printf("drt view: screenshot %s (%ux%u, %.1f spp)\n", o_.screenshot.c_str(), e.width,
                e.height, double(done_) / bands_);
}

void Viewer::update_title(double frame_seconds) {
    double seconds = renderer_->device_seconds();
    double mrays = seconds > 0.0 ? double(renderer_->total_rays()) / seconds * 1e-6 : 0.0;
    const uint64_t total = target_band_samples();
    char spp[64];
    if (total / bands_ >= MAX_SPP)
        std::snprintf(spp, sizeof(spp), "%.1f spp", double(done_) / bands_);
    else
        std::snprintf(spp, sizeof(spp), "%.1f/%u spp", double(done_) / bands_,
                      uint32_t(total / bands_));
    char title[512];
    std::snprintf(title, sizeof(title), "drt - %s - %.0f ms/frame - %.2f Mrays/s - %s - %s", spp,
                  frame_seconds * 1e3, mrays, sampler_name(sampler_), ctx_.device_name().c_str());
    glfwSetWindowTitle(window_.handle, title);
}

int Viewer::run() {
    std::printf("drt view: %s on %s; H prints the keys\n", o_.scene.c_str(),
                ctx_.device_name().c_str());
    std::fflush(stdout);
    uint32_t frames = 0;
    double frame_seconds = 0.0;
    bool idle = false;
    while (!glfwWindowShouldClose(window_.handle)) {
        // Nothing to add and nothing to show: sleep until an event (no busy loop).
        if (idle && o_.frames == 0)
            glfwWaitEvents();
        else
            glfwPollEvents();
        if (glfwWindowShouldClose(window_.handle)) break;
        if (glfwGetWindowAttrib(window_.handle, GLFW_ICONIFIED)) { // minimised: nothing to show
            glfwWaitEvents();
            continue;
        }
        auto t0 = std::chrono::steady_clock::now();
        if (lost_) {
            swapchain_.recreate_surface();
            lost_ = false;
            stale_ = true;
        }
        if (stale_) {
            if (!swapchain_.recreate()) { // minimised: no size, nothing to draw until it has one
                glfwWaitEvents();
                continue;
            }
            stale_ = false;
            redraw_ = true;
        }
        apply_changes();
        const bool adding = done_ < target_band_samples();
        if (adding) render_slice();
        if (!adding && !redraw_ && o_.frames == 0) {
            idle = true;
            continue;
        }
        const bool last = o_.frames > 0 && frames + 1 == o_.frames;
        const bool read_back = last && !o_.screenshot.empty() && swapchain_.readable;
        if (present(read_back) == Presented::Retry) {
            idle = false;
            continue;
        }
        redraw_ = false;
        frame_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (adding) update_title(frame_seconds);
        if (done_ >= target_band_samples() && !reported_) {
            reported_ = true;
            update_title(frame_seconds);
            double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
            std::printf("drt view: #%u done: %u spp in %.2f s\n", accumulation_,
                        uint32_t(done_ / bands_), s);
            std::fflush(stdout);
        }
        idle = done_ >= target_band_samples();
        if (o_.frames > 0 && ++frames == o_.frames) {
            if (!o_.screenshot.empty()) write_screenshot();
            break;
        }
    }
    return 0;
}

} // namespace

int run_view(const Options& options) {
    Viewer viewer(options);
    return viewer.run();
}

} // namespace drt
