// bindings.cpp — what the render kernels bind (shaders/bindings.glsl). The read-only scene
// data are storage texel buffers read with imageLoad: 16-byte texels, and one uint a texel for
// the primitive index. lavapipe gathers an image load for all lanes at once, inline, where a
// storage-buffer load at a per-lane index is a scalar loop over the lanes and a texelFetch is
// a call of a sampling function that spills every live register (README "Speed"). The film
// is a storage texel buffer as well, read and written with imageLoad and imageStore (a pass at
// one sample 0.88x time at 512 x 512); the counters are a storage buffer.
#include "render/bindings.h"

#include "render/sampler.h"

#include <algorithm>
#include <cstdio>

namespace drt {

std::vector<VkDescriptorType> render_bindings() {
    std::vector<VkDescriptorType> b(gpu::BINDING_COUNT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    b[gpu::BINDING_GLOBALS] = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    for (uint32_t t : {gpu::BINDING_NODES, gpu::BINDING_PRIM_INDEX, gpu::BINDING_TRIANGLES,
                       gpu::BINDING_SPHERES, gpu::BINDING_NORMALS, gpu::BINDING_MATERIALS,
                       gpu::BINDING_LIGHTS, gpu::BINDING_PUNCTUAL, gpu::BINDING_MOTION_TRACKS,
                       gpu::BINDING_MOTION_KEYS, gpu::BINDING_TEXTURES, gpu::BINDING_TEXELS,
                       gpu::BINDING_TEXELS_HIGH, gpu::BINDING_MATERIAL_TEXTURES, gpu::BINDING_UVS,
                       gpu::BINDING_COLORS, gpu::BINDING_TANGENTS, gpu::BINDING_ENV_TEXELS,
                       gpu::BINDING_ENV_CDF, gpu::BINDING_ACCUM})
        b[t] = VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
    return b;
}

bool driver_has_loop_limit(VkPhysicalDeviceType type, VkDriverId driver,
                           const std::string& driver_info) {
    if (type != VK_PHYSICAL_DEVICE_TYPE_CPU) return false;
    if (driver != VK_DRIVER_ID_MESA_LLVMPIPE) return true; // an unknown CPU driver: be safe
    // driverInfo is "Mesa MAJOR.MINOR.PATCH[-suffix]" on lavapipe.
    int major = 0;
    if (std::sscanf(driver_info.c_str(), "Mesa %d", &major) != 1) return true;
    return major < 25;
}

bool has_loop_limit(const vk::Context& ctx) {
    return driver_has_loop_limit(ctx.properties.deviceType, ctx.driver_id, ctx.driver_info);
}

std::vector<uint32_t> render_specialization(const vk::Context& ctx, const FlatScene& flat,
                                            uint32_t features, uint32_t sampler,
                                            uint32_t light_samples, uint32_t spp) {
    std::vector<uint32_t> spec(gpu::SPEC_RENDER_COUNT);
    const size_t tracks = flat.tracks.size();
    spec[gpu::SPEC_MOTION_POSES] = tracks <= gpu::MOTION_POSES_MAX ? uint32_t(tracks) : 0u;
    // Nothing scatters without bounces: no bounce to guide.
    spec[gpu::SPEC_GUIDE_TARGETS] = features & gpu::FEATURE_EMISSION_ONLY
                                        ? 0u
                                        : static_cast<uint32_t>(flat.guide_spheres.size());
    spec[gpu::SPEC_FEATURES] = features;
    spec[gpu::SPEC_SAMPLER] = sampler;
    spec[gpu::SPEC_LIGHT_SAMPLES] = light_samples;
    spec[gpu::SPEC_LOOP_LIMITED] = has_loop_limit(ctx);
    strata_grid(std::max(1u, spp), spec[gpu::SPEC_STRATA_X], spec[gpu::SPEC_STRATA_Y]);
    return spec;
}

// The read-only scene data, as storage texel buffers (layout.h gives each record's texel
// count): 16-byte texels, or one uint a texel.
template <typename T>
static vk::Buffer texels(vk::Context& ctx, const T* data, size_t count, const char* what) {
    static_assert(sizeof(T) % 16 == 0 || sizeof(T) == 4, "whole texels: 16 bytes, or one uint");
    vk::Buffer b(ctx, count * sizeof(T), VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT, what,
                 vk::Memory::Device, sizeof(T) == 4 ? vk::UINT_TEXEL_FORMAT : vk::TEXEL_FORMAT);
    b.upload(data, count * sizeof(T));
    return b;
}
template <typename T>
static vk::Buffer texels(vk::Context& ctx, const std::vector<T>& data, const char* what) {
    return texels(ctx, data.data(), data.size(), what);
}

std::vector<vk::Buffer> upload_scene(vk::Context& ctx, const FlatScene& flat,
                                     const gpu::SceneGlobals& globals, uint64_t film_pixels) {
    std::vector<vk::Buffer> b(gpu::BINDING_COUNT);
    b[gpu::BINDING_GLOBALS] =
        vk::Buffer(ctx, sizeof(globals), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, "globals");
    b[gpu::BINDING_GLOBALS].upload(&globals, sizeof(globals));
    b[gpu::BINDING_NODES] = texels(ctx, flat.nodes, "BVH nodes");
    b[gpu::BINDING_PRIM_INDEX] = texels(ctx, flat.prim_index, "BVH primitive index");
    b[gpu::BINDING_TRIANGLES] = texels(ctx, flat.triangles, "triangles");
    b[gpu::BINDING_NORMALS] = texels(ctx, flat.normals, "normals");
    b[gpu::BINDING_SPHERES] = texels(ctx, flat.spheres, "spheres");
    b[gpu::BINDING_MATERIALS] = texels(ctx, flat.materials, "materials");
    b[gpu::BINDING_LIGHTS] = texels(ctx, flat.lights, "lights");
    b[gpu::BINDING_PUNCTUAL] = texels(ctx, flat.punctual, "punctual lights");
    b[gpu::BINDING_MOTION_TRACKS] = texels(ctx, flat.tracks, "motion tracks");
    b[gpu::BINDING_MOTION_KEYS] = texels(ctx, flat.keys, "motion keys");
    b[gpu::BINDING_ENV_TEXELS] = texels(ctx, flat.env_texels, "environment map");
    b[gpu::BINDING_ENV_CDF] = texels(ctx, flat.env_cdf, "environment cdfs");
    b[gpu::BINDING_TEXTURES] = texels(ctx, flat.textures, "textures");
    // The images' texels, split after flat.texel_split of them when there are more than one
    // binding takes (FEATURE_SPLIT_TEXELS).
    const size_t low = flat.texel_split > 0 ? flat.texel_split : flat.texels.size();
    b[gpu::BINDING_TEXELS] = texels(ctx, flat.texels.data(), low, "texture images");
    b[gpu::BINDING_TEXELS_HIGH] = texels(ctx, flat.texels.data() + low, flat.texels.size() - low,
                                         "texture images (second binding)");
    b[gpu::BINDING_MATERIAL_TEXTURES] = texels(ctx, flat.material_textures, "material textures");
    b[gpu::BINDING_UVS] = texels(ctx, flat.uvs, "texture coordinates");
    b[gpu::BINDING_COLORS] = texels(ctx, flat.colors, "vertex colours");
    b[gpu::BINDING_TANGENTS] = texels(ctx, flat.tangents, "tangents");
    uint64_t pixels = film_pixels > 0 ? film_pixels : uint64_t(globals.width) * globals.height;
    // A texel buffer for the render kernels, a storage buffer for the viewer's display.comp.
    b[gpu::BINDING_ACCUM] = vk::Buffer(
        ctx, pixels * gpu::ACCUM_UVEC4S_PER_PIXEL * 16,
        VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
        "accumulation");
    b[gpu::BINDING_STATS] = vk::Buffer(ctx, gpu::STAT_COUNT * sizeof(uint32_t),
                                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "statistics");
    // Bindings no kernel declares yet (layout.h: 13-15 are the environment map's) still need
    // a buffer for the descriptor set to be complete.
    for (vk::Buffer& unused : b)
        if (unused.handle() == VK_NULL_HANDLE)
            unused = vk::Buffer(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "unused binding");
    return b;
}

} // namespace drt
