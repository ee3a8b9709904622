// timer.h — device time of recorded work: a timestamp before and after, read once the submit
// has finished. Where the queue has no timestamps, the host's wall time around the submit
// stands in, so every caller reports the same kind of figure either way.
#pragma once

#include "vk/context.h"

namespace drt::vk {

class GpuTimer {
  public:
    explicit GpuTimer(Context& ctx);
    ~GpuTimer();
    GpuTimer(const GpuTimer&) = delete;
    GpuTimer& operator=(const GpuTimer&) = delete;

    void begin(VkCommandBuffer cmd); // resets the queries and writes the first timestamp
    void end(VkCommandBuffer cmd);   // the second, after the work
    // Submits cmd, waits, and returns the seconds between begin and end.
    double submit_and_wait(VkCommandBuffer cmd);

  private:
    Context& ctx_;
    VkQueryPool pool_ = VK_NULL_HANDLE;
};

} // namespace drt::vk
