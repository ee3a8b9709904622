// display.cpp — the viewer's presentation: one compute dispatch of display.comp into a pixel
// buffer, a buffer-to-image copy into the swapchain image (layout transitions around it), the
// present, and a fence wait so the next frame's rendering never races the display.
#include "viewer/display.h"

#include "display_spv.h"

#include <cmath>

namespace drt {

Display::Display(vk::Context& ctx) : ctx_(ctx) {
    pipeline_ = std::make_unique<vk::ComputePipeline>(
        ctx, std::span<const uint32_t>(display_spv, sizeof(display_spv) / sizeof(uint32_t)),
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
}

Display::~Display() {
    if (ctx_.device == VK_NULL_HANDLE) return;
    vkDeviceWaitIdle(ctx_.device);
    if (fence_) vkDestroyFence(ctx_.device, fence_, nullptr);
    if (acquired_) vkDestroySemaphore(ctx_.device, acquired_, nullptr);
    if (cmd_) vkFreeCommandBuffers(ctx_.device, ctx_.command_pool, 1, &cmd_);
}

void Display::bind(const vk::Buffer& accum, const vk::Buffer& preview) {
    pipeline_->bind_buffer(gpu::DISPLAY_BINDING_ACCUM, accum);
    pipeline_->bind_buffer(gpu::DISPLAY_BINDING_PIXELS, pixels_);
    pipeline_->bind_buffer(gpu::DISPLAY_BINDING_PREVIEW, preview);
}

void Display::resize(VkExtent2D e) {
    if (extent_.width == e.width && extent_.height == e.height) return;
    pixels_ = vk::Buffer(ctx_, uint64_t(e.width) * e.height * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                         "display pixels");
    pixels_.fill_zero(); // black where nothing was sampled yet
    extent_ = e;
}

Display::Result Display::present(vk::Swapchain& swapchain, const gpu::DisplayParams& p,
                                 bool read_back) {
    Result result;
    VkDevice dev = ctx_.device;
    uint32_t index = 0;
    VkResult r = vkAcquireNextImageKHR(dev, swapchain.handle, UINT64_MAX, acquired_,
                                       VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_ERROR_SURFACE_LOST_KHR) {
        (r == VK_ERROR_OUT_OF_DATE_KHR ? result.stale : result.lost) = true;
        return result;
    }
    if (r == VK_SUBOPTIMAL_KHR)
        result.stale = true; // still usable: present, then recreate
    else
        vk::check(r, "vkAcquireNextImageKHR");

    const VkExtent2D e = swapchain.extent;
    VkImage image = swapchain.images[index];
    vk::check(vkResetCommandBuffer(cmd_, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk::check(vkBeginCommandBuffer(cmd_, &bi), "vkBeginCommandBuffer");
    pipeline_->dispatch(cmd_, &p, (e.width + gpu::WORKGROUP_SIZE_X - 1) / gpu::WORKGROUP_SIZE_X,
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
    si.pSignalSemaphores = &swapchain.ready[index];
    vk::check(vkQueueSubmit(ctx_.queue, 1, &si, fence_), "vkQueueSubmit");

    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &swapchain.ready[index];
    pi.swapchainCount = 1;
    pi.pSwapchains = &swapchain.handle;
    pi.pImageIndices = &index;
    r = vkQueuePresentKHR(ctx_.queue, &pi);
    vk::check(vkWaitForFences(dev, 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    vk::check(vkResetFences(dev, 1, &fence_), "vkResetFences");
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR)
        result.stale = true;
    else if (r == VK_ERROR_SURFACE_LOST_KHR)
        result.lost = true;
    else
        vk::check(r, "vkQueuePresentKHR");
    result.shown = true;
    return result;
}

std::vector<uint8_t> Display::screenshot(const vk::Swapchain& swapchain) {
    const VkExtent2D e = swapchain.extent;
    std::vector<uint8_t> rgba(size_t(e.width) * e.height * 4);
    // What was presented, read back from the swapchain image; else the same bytes from the
    // buffer they were copied from.
    (swapchain.readable ? readback_ : pixels_).download(rgba.data(), rgba.size());
    if (swapchain.swap_rb)
        for (size_t i = 0; i < rgba.size(); i += 4) std::swap(rgba[i], rgba[i + 2]);
    return rgba;
}

} // namespace drt
