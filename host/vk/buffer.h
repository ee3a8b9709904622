// buffer.h — storage, uniform and texel buffers. Memory is device-local; when that memory is
// also host-visible (lavapipe, resizable-BAR GPUs) it is mapped and written directly, otherwise
// uploads and downloads go through a staging buffer. A buffer made with a texel-buffer usage
// also has a view over all of it, in TEXEL_FORMAT (four uints a texel, so any 16-byte record's
// bits come through intact; floats by uintBitsToFloat) or UINT_TEXEL_FORMAT, which a shader
// reads with imageLoad (storage) or texelFetch (uniform).
#pragma once

#include "vk/context.h"

#include <cstddef>
#include <string>

namespace drt::vk {

enum class Memory {
    Device,  // device-local, mapped when it is host-visible too
    Staging, // host-visible, for copies
};

constexpr VkFormat TEXEL_FORMAT = VK_FORMAT_R32G32B32A32_UINT;
// One uint a texel (the BVH's primitive index).
constexpr VkFormat UINT_TEXEL_FORMAT = VK_FORMAT_R32_UINT;
constexpr VkDeviceSize texel_bytes(VkFormat f) { return f == UINT_TEXEL_FORMAT ? 4 : 16; }

class Buffer {
public:
    Buffer() = default;
    // `what` names the buffer in errors ("triangles", ...). A zero size is rounded up to 16 so
    // every binding is valid even when the scene has none of that primitive.
    // A texel buffer (uniform or storage) gets a view of texel_format (TEXEL_FORMAT or
    // UINT_TEXEL_FORMAT).
    Buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, const std::string& what,
           Memory memory = Memory::Device, VkFormat texel_format = TEXEL_FORMAT);
    ~Buffer();
    Buffer(Buffer&& other) noexcept;
    Buffer& operator=(Buffer&& other) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    void upload(const void* data, VkDeviceSize size, VkDeviceSize offset = 0);
    void download(void* data, VkDeviceSize size, VkDeviceSize offset = 0);
    void fill_zero();

    VkBuffer handle() const { return buffer_; }
    VkBufferView view() const { return view_; } // VK_NULL_HANDLE unless a texel buffer
    VkDeviceSize size() const { return size_; }

private:
    void release();
    Context* ctx_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkBufferView view_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    void* mapped_ = nullptr;
};

} // namespace drt::vk
