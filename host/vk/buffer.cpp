// buffer.cpp — allocation (one VkDeviceMemory a buffer: drt has a dozen buffers, not
// thousands), mapping and staging copies.
#include "vk/buffer.h"

#include "error.h"

#include <cstring>
#include <utility>

namespace drt::vk {

static uint32_t find_memory(const Context& ctx, uint32_t type_bits, VkMemoryPropertyFlags want) {
    for (uint32_t i = 0; i < ctx.memory.memoryTypeCount; ++i)
        if ((type_bits & (1u << i)) && (ctx.memory.memoryTypes[i].propertyFlags & want) == want)
            return i;
    return UINT32_MAX;
}

Buffer::Buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, const std::string& what,
               Memory kind, VkFormat texel_format)
    : ctx_(&ctx), size_(size < 16 ? 16 : (size + 15) / 16 * 16) {
    const VkPhysicalDeviceLimits& limits = ctx.properties.limits;
    auto fits = [&](VkBufferUsageFlags kind, VkDeviceSize limit, const char* per) {
        if ((usage & kind) && size_ > limit)
            throw Error("too large for the device: the " + what + " buffer needs " +
                        std::to_string(size_ >> 20) + " MiB, " + ctx.device_name() + " allows " +
                        std::to_string(limit >> 20) + " MiB per " + per +
                        " (a smaller scene or image fits)");
    };
    fits(VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, limits.maxStorageBufferRange, "storage buffer");
    const VkBufferUsageFlags texel_usage =
        VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
    fits(texel_usage,
         VkDeviceSize(limits.maxTexelBufferElements) * texel_bytes(texel_format), "texel buffer");
    const bool texels = usage & texel_usage;
    // A failure part-way leaves no Vulkan object behind: the destructor of a constructor that
    // throws never runs.
    try {
        VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
        bci.size = size_;
        bci.usage = usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
        bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        check(vkCreateBuffer(ctx.device, &bci, nullptr, &buffer_), "vkCreateBuffer");
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(ctx.device, buffer_, &req);
        const VkMemoryPropertyFlags local = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
        const VkMemoryPropertyFlags host =
            VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        uint32_t type = find_memory(ctx, req.memoryTypeBits, local | host);
        bool mappable = type != UINT32_MAX;
        if (!mappable && kind == Memory::Device) type = find_memory(ctx, req.memoryTypeBits, local);
        if (type == UINT32_MAX) {
            type = find_memory(ctx, req.memoryTypeBits, host);
            mappable = true;
        }
        if (type == UINT32_MAX) throw Error("no memory type for the " + what + " buffer");
        VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        mai.allocationSize = req.size;
        mai.memoryTypeIndex = type;
        VkResult r = vkAllocateMemory(ctx.device, &mai, nullptr, &memory_);
        if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) {
            throw Error("too large for the device: cannot allocate " +
                        std::to_string(req.size >> 20) + " MiB for the " + what + " buffer");
        }
        check(r, "vkAllocateMemory");
        check(vkBindBufferMemory(ctx.device, buffer_, memory_, 0), "vkBindBufferMemory");
        if (mappable)
            check(vkMapMemory(ctx.device, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
        if (texels) {
            VkBufferViewCreateInfo vi{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
            vi.buffer = buffer_;
            vi.format = texel_format;
            vi.range = VK_WHOLE_SIZE;
            check(vkCreateBufferView(ctx.device, &vi, nullptr, &view_), "vkCreateBufferView");
        }
    } catch (...) {
        release();
        throw;
    }
}

Buffer::~Buffer() { release(); }

void Buffer::release() {
    if (!ctx_) return;
    if (view_) vkDestroyBufferView(ctx_->device, view_, nullptr);
    view_ = VK_NULL_HANDLE;
    if (buffer_) vkDestroyBuffer(ctx_->device, buffer_, nullptr);
    if (memory_) vkFreeMemory(ctx_->device, memory_, nullptr);
    buffer_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
    mapped_ = nullptr;
}

Buffer::Buffer(Buffer&& o) noexcept { *this = std::move(o); }

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        release();
        ctx_ = std::exchange(o.ctx_, nullptr);
        buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
        view_ = std::exchange(o.view_, VK_NULL_HANDLE);
        memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
        size_ = std::exchange(o.size_, 0);
        mapped_ = std::exchange(o.mapped_, nullptr);
    }
    return *this;
}

// Copies between this buffer and a host-visible staging buffer.
static void staged_copy(Context& ctx, VkBuffer src, VkBuffer dst, VkDeviceSize src_offset,
                        VkDeviceSize dst_offset, VkDeviceSize size) {
    VkCommandBuffer cmd = ctx.begin_commands();
    VkBufferCopy region{src_offset, dst_offset, size};
    vkCmdCopyBuffer(cmd, src, dst, 1, &region);
    ctx.submit_and_wait(cmd);
}

void Buffer::upload(const void* data, VkDeviceSize size, VkDeviceSize offset) {
    if (size == 0) return;
    if (mapped_) {
        std::memcpy(static_cast<char*>(mapped_) + offset, data, size);
        return;
    }
    Buffer staging(*ctx_, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, "staging", Memory::Staging);
    staging.upload(data, size);
    staged_copy(*ctx_, staging.buffer_, buffer_, 0, offset, size);
}

void Buffer::download(void* data, VkDeviceSize size, VkDeviceSize offset) {
    if (size == 0) return;
    if (mapped_) {
        std::memcpy(data, static_cast<const char*>(mapped_) + offset, size);
        return;
    }
    Buffer staging(*ctx_, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, "staging", Memory::Staging);
    staged_copy(*ctx_, buffer_, staging.buffer_, offset, 0, size);
    staging.download(data, size);
}

void Buffer::fill_zero() {
    VkCommandBuffer cmd = ctx_->begin_commands();
    vkCmdFillBuffer(cmd, buffer_, 0, VK_WHOLE_SIZE, 0);
    ctx_->submit_and_wait(cmd);
}

} // namespace drt::vk
