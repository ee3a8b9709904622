// pipeline.cpp — descriptor set layout, pipeline layout, shader module and compute pipeline.
#include "vk/pipeline.h"

#include "error.h"
#include "vk/kernel_cache.h"
#include "vk/specialize.h"

#include <string>

namespace drt::vk {

ComputePipeline::ComputePipeline(Context& ctx, std::span<const uint32_t> spirv,
                                 const std::vector<VkDescriptorType>& bindings,
                                 uint32_t push_constant_size,
                                 const std::vector<uint32_t>& specialization)
    : ctx_(ctx), bindings_(bindings), push_size_(push_constant_size) {
    std::vector<VkDescriptorSetLayoutBinding> lb(bindings.size());
    for (uint32_t i = 0; i < bindings.size(); ++i)
        lb[i] = {i, bindings[i], 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo dli{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    dli.bindingCount = static_cast<uint32_t>(lb.size());
    dli.pBindings = lb.data();
    check(vkCreateDescriptorSetLayout(ctx.device, &dli, nullptr, &set_layout_),
          "vkCreateDescriptorSetLayout");

    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_size};
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &set_layout_;
    pli.pushConstantRangeCount = push_constant_size ? 1 : 0;
    pli.pPushConstantRanges = &range;
    check(vkCreatePipelineLayout(ctx.device, &pli, nullptr, &layout_), "vkCreatePipelineLayout");

    // The constants frozen into the module where SPIRV-Tools can (specialize.h): lavapipe then
    // compiles only the code the scene uses. Otherwise Vulkan specialises it. A module frozen
    // with the same values by an earlier process is read from the kernel cache
    // (kernel_cache.h).
    std::vector<uint32_t> frozen;
    if (!specialization.empty() && freezing_specialization())
        frozen = frozen_kernel(spirv, specialization, kernel_cache_dir()).words;
    if (!frozen.empty()) spirv = frozen;
    VkShaderModuleCreateInfo smi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    smi.codeSize = spirv.size_bytes();
    smi.pCode = spirv.data();
    VkShaderModule module;
    check(vkCreateShaderModule(ctx.device, &smi, nullptr, &module), "vkCreateShaderModule");

    std::vector<VkSpecializationMapEntry> entries(specialization.size());
    for (uint32_t i = 0; i < specialization.size(); ++i)
        entries[i] = {i, i * 4u, sizeof(uint32_t)};
    VkSpecializationInfo spec{static_cast<uint32_t>(entries.size()), entries.data(),
                              specialization.size() * sizeof(uint32_t), specialization.data()};
    VkComputePipelineCreateInfo cpi{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cpi.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    cpi.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    cpi.stage.module = module;
    cpi.stage.pName = "main";
    cpi.stage.pSpecializationInfo = specialization.empty() || !frozen.empty() ? nullptr : &spec;
    cpi.layout = layout_;
    VkResult r = vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &cpi, nullptr, &pipeline_);
    vkDestroyShaderModule(ctx.device, module, nullptr);
    check(r, "vkCreateComputePipelines");

    std::vector<VkDescriptorPoolSize> sizes;
    for (auto type : bindings) sizes.push_back({type, 1});
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 1;
    dpi.poolSizeCount = static_cast<uint32_t>(sizes.size());
    dpi.pPoolSizes = sizes.data();
    check(vkCreateDescriptorPool(ctx.device, &dpi, nullptr, &pool_), "vkCreateDescriptorPool");
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = pool_;
    dai.descriptorSetCount = 1;
    dai.pSetLayouts = &set_layout_;
    check(vkAllocateDescriptorSets(ctx.device, &dai, &set_), "vkAllocateDescriptorSets");
}

ComputePipeline::~ComputePipeline() {
    vkDestroyDescriptorPool(ctx_.device, pool_, nullptr);
    vkDestroyPipeline(ctx_.device, pipeline_, nullptr);
    vkDestroyPipelineLayout(ctx_.device, layout_, nullptr);
    vkDestroyDescriptorSetLayout(ctx_.device, set_layout_, nullptr);
}

void ComputePipeline::bind_buffer(uint32_t binding, const Buffer& buffer) {
    VkDescriptorBufferInfo info{buffer.handle(), 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set_;
    w.dstBinding = binding;
    w.descriptorCount = 1;
    w.descriptorType = bindings_.at(binding);
    VkBufferView view = buffer.view();
    if (w.descriptorType == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER ||
        w.descriptorType == VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER) {
        if (!view) throw Error("binding " + std::to_string(binding) + " needs a texel buffer");
        w.pTexelBufferView = &view;
    } else {
        w.pBufferInfo = &info;
    }
    vkUpdateDescriptorSets(ctx_.device, 1, &w, 0, nullptr);
}

void ComputePipeline::dispatch(VkCommandBuffer cmd, const void* push, uint32_t gx, uint32_t gy,
                               uint32_t gz) const {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    if (push_size_) vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_size_, push);
    vkCmdDispatch(cmd, gx, gy, gz);
}

void ComputePipeline::dispatch_indirect(VkCommandBuffer cmd, const void* push, const Buffer& args,
                                        VkDeviceSize offset) const {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    if (push_size_)
        vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_size_, push);
    vkCmdDispatchIndirect(cmd, args.handle(), offset);
}

void compute_barrier(VkCommandBuffer cmd) {
    VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                      VK_ACCESS_TRANSFER_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                         1, &b, 0, nullptr, 0, nullptr);
}

} // namespace drt::vk
