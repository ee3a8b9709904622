// limits.h — every resource limit of the glTF loader, with its reason, in one place. Each is
// checked before the memory it bounds is allocated, and a file over a limit is refused with one
// line naming the limit and the file's value (docs/reliability.md lists them). The device's own
// limits are checked again when the GPU buffers are made (vk/buffer.cpp).
#pragma once

#include "layout.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace drt::limits {

// The scene file, and each file it references (buffers, images), is read whole into memory, and
// tinygltf copies a GLB's binary chunk once more. The triangle limit below is reached by about
// 300 MB of vertex data, so 1 GiB leaves room for the textures drt ignores.
inline constexpr uint64_t kMaxFileBytes = 1ull << 30;

// Every file a scene's buffers and images name, read through drt's callbacks, together: images
// may name one large file many times and tinygltf reads it once for each.
inline constexpr uint64_t kMaxReadBytes = 2 * kMaxFileBytes;

// tinygltf keeps every buffer in memory, each as large as its byteLength (checked against its
// data), and buffers may name the same file again: their byteLengths together are bounded as
// one file is.
inline constexpr uint64_t kMaxBuffersBytes = kMaxFileBytes;

// JSON nesting, checked on the raw bytes before any parser runs: tinygltf converts extras and
// extension values recursively (one stack frame per level, and its Value destructor recurses
// as deep), so a deep file would overflow the stack. glTF's own structure is at most 8 levels
// deep; 64 leaves extras 56 levels of application data.
inline constexpr size_t kMaxJsonDepth = 64;

// JSON values (objects, arrays, keys and scalars), counted on the raw bytes before parsing:
// nlohmann keeps each in a 16-byte node plus its container's share (an object entry costs
// about 80 bytes), so 2^24 values bound the parsed document to about 1.3 GiB. A scene of
// 250,000 nodes with a mesh and a translation each has 1.5 million.
inline constexpr uint64_t kMaxJsonValues = 1ull << 24;

// tinygltf's model, estimated from the JSON before tinygltf builds it: each array element costs
// the size of its tinygltf struct (a material is 2 KiB, a node 456 bytes, even when the JSON
// says "{}") and each value inside extras or extensions a tinygltf::Value (152 bytes).
inline constexpr uint64_t kMaxModelBytes = 2ull << 30;

// Triangles: at most 2^26, the BVH's primitive references (shaders/layout.h), and what host
// memory allows: loading, flattening and the BVH build peak at about 310 bytes a triangle
// (3.0 GiB for tools/bench's 9.9M-triangle scene), so 2^25 (33.5 million) need some 10 GiB. Whether the device can hold the scene's texel buffers is checked against its
// own limits (maxTexelBufferElements, memory) when they are made (vk/buffer.cpp): lavapipe
// takes 2^27 texels a buffer, 44 million 48-byte triangles, and no table takes more texels a
// triangle than the triangle table (the BVH's nodes at most 4: 2^27 - 2 at 2^25 triangles). Before, drt sized the scene by the
// smallest maxStorageBufferRange Vulkan allows (128 MiB, 2.8 million triangles), although
// the scene lives in texel buffers.
inline constexpr uint64_t kMaxTriangles = 1ull << 26;
inline constexpr uint64_t kMaxSceneTriangles = 1ull << 25;
inline constexpr uint64_t kGpuTriangleBytes = sizeof(gpu::Triangle);
inline constexpr uint64_t kGpuSphereBytes = sizeof(gpu::Sphere);
// Spheres are small records and need no more than triangles do.
inline constexpr uint64_t kMaxSceneSpheres = 1ull << 24;

// An accessor without a bufferView is all zeros: its count is backed by no bytes in the file, so
// it is bounded on its own, by 128 MiB (2.8 million triangles of 3 VEC4 FLOAT vertices): zeros
// make no useful geometry, only a degenerate BVH.
inline constexpr uint64_t kMaxUnbackedAccessorBytes = 128ull << 20;

// Accessor data the meshes use, decoded to floats (or 32-bit indices) once per accessor however
// many primitives share it: 1 GiB is five times what the triangle limit can draw (2.8 million
// triangles x 3 vertices x 24 bytes of position and normal = 200 MB), for accessors that hold
// more vertices than their primitives use.
inline constexpr uint64_t kMaxDecodedBytes = 1ull << 30;

// Decoded images, 8-bit RGBA: one image of at most 2^26 texels (8192 x 8192, 256 MiB), all
// together at most 1 GiB, checked on the image header before stb_image allocates. The
// renderer keeps them in one texel buffer, or two beyond 2^27 texels (gpu::TEXEL_SPLIT), which the
// device bounds again (maxTexelBufferElements).
inline constexpr uint64_t kMaxImageTexels = 1ull << 26;
inline constexpr uint64_t kMaxImageBytes = 1ull << 30;

// Animation keys, counted over the channels: each channel keeps its own decoded times and values
// (20 bytes a key), and channels may share one accessor, so the file's bytes do not bound them.
inline constexpr uint64_t kMaxAnimationKeys = 1ull << 22;

// Motion blur: each moving node's track holds a key (a gpu::MotionKey) per sample time, all in
// one texel buffer: 128 MiB of keys bounds what a file can make the loader build from a few keys.
inline constexpr uint64_t kMaxMotionKeyBytes = 128ull << 20;
inline constexpr uint64_t kMaxMotionKeys = kMaxMotionKeyBytes / sizeof(gpu::MotionKey);
// Sample times added where a node turns too far between keys (animation.h), per shutter.
inline constexpr size_t kMaxMotionSamples = 4096;

} // namespace drt::limits
