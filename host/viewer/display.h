// display.h — showing the accumulation in the window: display.comp tone-maps sum / count
// (times 2^exposure, clamped, sRGB, as drt render --png does) into 8-bit pixels, which are
// copied into the acquired swapchain image and presented; optionally read back for a
// screenshot.
#pragma once

#include "layout.h"
#include "vk/buffer.h"
#include "vk/pipeline.h"
#include "vk/swapchain.h"

#include <memory>
#include <vector>

namespace drt {

class Display {
  public:
    explicit Display(vk::Context& ctx);
    ~Display();
    Display(const Display&) = delete;
    Display& operator=(const Display&) = delete;

    // The accumulation to show, and a low-resolution one shown where it has no sample yet
    // (the same buffer when there is no preview; the kernel then does not read it).
    void bind(const vk::Buffer& accum, const vk::Buffer& preview);
    // Pixels for a new image size, black until samples cover them; a no-op at the same size.
    void resize(VkExtent2D extent);

    struct Result {
        bool shown = false; // false: nothing was presented, try again next frame
        bool stale = false; // recreate the swapchain (out of date or suboptimal)
        bool lost = false;  // recreate the surface
    };
    // One frame: tone-map, copy into the next swapchain image, present, wait. read_back keeps
    // a copy of the presented image for screenshot() (needs swapchain.readable).
    Result present(vk::Swapchain& swapchain, const gpu::DisplayParams& params, bool read_back);
    // The last presented image (or, without read-back, the same bytes from the display
    // pixels), RGBA8, row 0 at the top.
    std::vector<uint8_t> screenshot(const vk::Swapchain& swapchain);

  private:
    vk::Context& ctx_;
    std::unique_ptr<vk::ComputePipeline> pipeline_;
    vk::Buffer pixels_, readback_;
    VkExtent2D extent_{0, 0};
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    VkSemaphore acquired_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
};

} // namespace drt
