// swapchain.cpp — swapchain (re)creation for a surface (Vulkan 1.1 spec, "WSI Swapchain"):
// FIFO presentation, the surface's current extent, one "ready" semaphore per image.
#include "vk/swapchain.h"

#include "error.h"

#include <algorithm>

namespace drt::vk {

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

bool Swapchain::recreate(VkExtent2D framebuffer) {
    if (framebuffer.width == 0 || framebuffer.height == 0) return false;
    vkDeviceWaitIdle(ctx_.device);
    VkSurfaceCapabilitiesKHR caps;
    check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_.physical, ctx_.surface, &caps),
              "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
    VkExtent2D e = caps.currentExtent;
    if (e.width == UINT32_MAX) e = framebuffer;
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
    check(vkCreateSwapchainKHR(ctx_.device, &ci, nullptr, &created), "vkCreateSwapchainKHR");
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
        check(vkCreateSemaphore(ctx_.device, &si, nullptr, &s), "semaphore");
    return true;
}

void Swapchain::recreate_surface(const std::function<VkSurfaceKHR(VkInstance)>& make_surface) {
    vkDeviceWaitIdle(ctx_.device);
    destroy(handle);
    handle = VK_NULL_HANDLE;
    vkDestroySurfaceKHR(ctx_.instance, ctx_.surface, nullptr);
    ctx_.surface = VK_NULL_HANDLE;
    ctx_.surface = make_surface(ctx_.instance);
    VkBool32 ok = VK_FALSE;
    vkGetPhysicalDeviceSurfaceSupportKHR(ctx_.physical, ctx_.queue_family, ctx_.surface, &ok);
    if (!ok) throw Error("the window's new surface cannot be presented from " + ctx_.device_name());
}

} // namespace drt::vk
