// context.h — the Vulkan instance, the chosen device and its compute queue. Picks a GPU when
// there is one, else lavapipe (a discrete GPU first, then integrated, virtual, CPU); a
// substring (--device or DRT_DEVICE) picks by name. With validation on (DRT_VALIDATION=1 or
// ContextOptions::validation) every validation message is printed and counted: tests fail on
// a non-zero count.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace drt::vk {

// Throws drt::Error naming the call when a Vulkan call fails.
void check(VkResult result, const char* what);

struct ContextOptions {
    std::string device; // substring of the device name; empty: DRT_DEVICE or the best device
    bool validation = false; // also switched on by DRT_VALIDATION=1
    // With validation: the layer's synchronization validation too (VK_EXT_validation_features),
    // which checks every barrier between the dispatches and copies of a submit (hazards such
    // as a read after a write with no barrier between). Costly; one test turns it on.
    bool synchronization_validation = false;
    std::vector<std::string> instance_extensions; // e.g. the window system's, for the viewer
    std::vector<std::string> device_extensions;
    // The viewer: makes its window's surface once the instance exists. The context then owns
    // it (destroyed before the instance) and picks only a queue family that can present to it.
    std::function<VkSurfaceKHR(VkInstance)> make_surface;
};

class Context {
public:
    explicit Context(const ContextOptions& options = {});
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    VkCommandPool command_pool = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memory{};
    // VkPhysicalDeviceDriverProperties (Vulkan 1.2, VK_KHR_driver_properties before): which
    // driver, and its own version string ("Mesa 22.3.6"); 0 and empty where not reported.
    VkDriverId driver_id = VkDriverId(0);
    std::string driver_info;
    bool validation = false;
    // From ContextOptions::make_surface, else null. The viewer may replace a lost one (it
    // destroys the old surface first); the context destroys whatever is here at the end.
    VkSurfaceKHR surface = VK_NULL_HANDLE;

    std::string device_name() const { return properties.deviceName; }
    // Nanoseconds per timestamp tick; 0 when the queue has no timestamps.
    double timestamp_period_ns() const { return timestamp_period_; }

    // One-shot command buffer: record, submit, wait.
    VkCommandBuffer begin_commands();
    void submit_and_wait(VkCommandBuffer cmd);

    // Validation messages (warnings and errors) seen by any context of this process.
    static int validation_messages() { return messages_.load(); }

private:
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
    double timestamp_period_ = 0.0;
    static std::atomic<int> messages_;
    static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT*,
                                                     void*);
};

} // namespace drt::vk
