// bindings.h — the render kernels' interface on the host, mirroring shaders/bindings.glsl: the
// descriptor type of each binding, the specialization constants, and the upload of a
// FlatScene into buffers indexed by binding.
#pragma once

#include "layout.h"
#include "render/flatten.h"
#include "vk/buffer.h"

#include <string>
#include <vector>

namespace drt {

// The descriptor types of the render kernel's set, by binding.
std::vector<VkDescriptorType> render_bindings();

// Whether the device is a lavapipe whose loops stop after a fixed count per invocation, so the
// kernels must check it (shaders/bindings.glsl, "lavapipe's loop limit").
bool has_loop_limit(const vk::Context& ctx);
// The rule, on what the device reports: a CPU device has the limit, except llvmpipe from Mesa
// 25 on, whose gallivm no longer counts loop iterations (LP_MAX_TGSI_LOOP_ITERATIONS is gone;
// seen on Debian's bookworm-backports 25.0.7). A GPU has none.
bool driver_has_loop_limit(VkPhysicalDeviceType type, VkDriverId driver,
                           const std::string& driver_info);

// The specialization constants of the render kernels, by layout.h's SPEC_* ids, for the
// flattened scene (its motion tracks, its guide targets) rendered at `spp` (the sampler's epoch).
std::vector<uint32_t> render_specialization(const vk::Context& ctx, const FlatScene& flat,
                                            uint32_t features, uint32_t sampler,
                                            uint32_t light_samples, uint32_t spp);

// A flattened scene in buffers indexed by binding, with the accumulation sized for
// film_pixels (0: the whole image; a region render's film holds only the region).
std::vector<vk::Buffer> upload_scene(vk::Context& ctx, const FlatScene& flat,
                                     const gpu::SceneGlobals& globals, uint64_t film_pixels = 0);

} // namespace drt
