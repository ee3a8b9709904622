// swapchain.h — a window's swapchain: images the viewer's display pixels are copied into
// (TRANSFER_DST), read back for screenshots when the surface allows TRANSFER_SRC. An 8-bit
// UNORM format is preferred and an SRGB one accepted: a buffer copy moves bytes unconverted,
// so either way the display kernel writes sRGB-encoded bytes, exactly image_io's to_srgb8.
#pragma once

#include "vk/context.h"

#include <functional>
#include <vector>

namespace drt::vk {

class Swapchain {
  public:
    explicit Swapchain(Context& ctx) : ctx_(ctx) {}
    ~Swapchain() { destroy(handle); }
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // For the window's framebuffer size now; false while it has none (minimised).
    bool recreate(VkExtent2D framebuffer);
    // A lost surface: a new one from make_surface, then a new swapchain on the next recreate.
    void recreate_surface(const std::function<VkSurfaceKHR(VkInstance)>& make_surface);

    VkSwapchainKHR handle = VK_NULL_HANDLE;
    VkExtent2D extent{0, 0};
    VkFormat format = VK_FORMAT_UNDEFINED;
    bool swap_rb = false;  // B8G8R8A8 byte order
    bool readable = false; // TRANSFER_SRC: screenshots read the presented image back
    std::vector<VkImage> images;
    std::vector<VkSemaphore> ready; // per image: its copy is done, present may start

  private:
    void destroy(VkSwapchainKHR swapchain);
    Context& ctx_;
};

} // namespace drt::vk
