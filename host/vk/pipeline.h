// pipeline.h — a compute pipeline with its descriptor set: the binding types, one push-constant
// range, specialization constants (uint32 values, constant_id = index), and the one descriptor
// set the kernels use. The render kernel and every shader unit test are built through this.
#pragma once

#include "vk/buffer.h"

#include <cstdint>
#include <span>
#include <vector>

namespace drt::vk {

class ComputePipeline {
public:
    // bindings[i] is the descriptor type of binding i.
    ComputePipeline(Context& ctx, std::span<const uint32_t> spirv,
                    const std::vector<VkDescriptorType>& bindings, uint32_t push_constant_size,
                    const std::vector<uint32_t>& specialization = {});
    ~ComputePipeline();
    ComputePipeline(const ComputePipeline&) = delete;
    ComputePipeline& operator=(const ComputePipeline&) = delete;

    void bind_buffer(uint32_t binding, const Buffer& buffer);
    // Binds pipeline and set, pushes constants and dispatches groups.
    void dispatch(VkCommandBuffer cmd, const void* push, uint32_t groups_x, uint32_t groups_y,
                  uint32_t groups_z = 1) const;
    // The same with the group counts read from `args` at `offset` (VkDispatchIndirectCommand),
    // written by an earlier dispatch: no round trip to the host.
    void dispatch_indirect(VkCommandBuffer cmd, const void* push, const Buffer& args,
                           VkDeviceSize offset) const;

private:
    Context& ctx_;
    std::vector<VkDescriptorType> bindings_;
    uint32_t push_size_;
    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

// A barrier that makes one dispatch's shader writes visible to the next dispatch and to
// transfers.
void compute_barrier(VkCommandBuffer cmd);

} // namespace drt::vk
