// timer.cpp — a two-entry timestamp query pool (Vulkan 1.1 spec, "Timestamp Queries").
#include "vk/timer.h"

#include <chrono>

namespace drt::vk {

GpuTimer::GpuTimer(Context& ctx) : ctx_(ctx) {
    if (ctx.timestamp_period_ns() <= 0.0) return;
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = 2;
    check(vkCreateQueryPool(ctx.device, &qi, nullptr, &pool_), "vkCreateQueryPool");
}

GpuTimer::~GpuTimer() {
    if (pool_) vkDestroyQueryPool(ctx_.device, pool_, nullptr);
}

void GpuTimer::begin(VkCommandBuffer cmd) {
    if (!pool_) return;
    vkCmdResetQueryPool(cmd, pool_, 0, 2);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, pool_, 0);
}

void GpuTimer::end(VkCommandBuffer cmd) {
    if (pool_) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, 1);
}

double GpuTimer::submit_and_wait(VkCommandBuffer cmd) {
    auto t0 = std::chrono::steady_clock::now();
    ctx_.submit_and_wait(cmd);
    double host = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!pool_) return host;
    uint64_t ts[2];
    check(vkGetQueryPoolResults(ctx_.device, pool_, 0, 2, sizeof(ts), ts, sizeof(uint64_t),
                                VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
          "vkGetQueryPoolResults");
    return double(ts[1] - ts[0]) * ctx_.timestamp_period_ns() * 1e-9;
}

} // namespace drt::vk
