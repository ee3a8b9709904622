// render.h — from a loaded Scene to an accumulated image. flatten() turns the scene into the
// GPU arrays of shaders/layout.h (with the BVH and the light table) and picks the feature bits
// the kernel is specialised with; Renderer owns the buffers and the render pipeline, adds
// samples per pixel in bounded dispatches, and reads back sum / count.
#pragma once

#include "adaptive.h"
#include "bvh.h"
#include "layout.h"
#include "scene/scene.h"
#include "vk/buffer.h"
#include "vk/pipeline.h"

#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace drt {

struct RenderSettings {
    uint32_t width = 512;
    uint32_t height = 512;
    uint32_t spp = 64; // the stratification epoch: jittered visits each stratum once per spp
    uint32_t sampler = gpu::SAMPLER_JITTERED;
    uint32_t max_bounces = 8;
    uint32_t seed = 0;
    uint32_t light_samples = 1; // area-light samples per diffuse hit; 0: BSDF sampling only
};

// Everything the kernel reads, as flat arrays.
struct FlatScene {
    std::vector<gpu::BvhNode> nodes;
    std::vector<uint32_t> prim_index;
    std::vector<gpu::Triangle> triangles;
    std::vector<gpu::TriangleNormals> normals;
    std::vector<gpu::Sphere> spheres;
    std::vector<gpu::Material> materials;
    std::vector<gpu::AreaLight> lights;
    std::vector<gpu::PunctualLight> punctual;
    std::vector<gpu::MotionTrack> tracks;
    std::vector<gpu::MotionKey> keys;
    uint32_t features = 0; // FEATURE_* bits the scene needs
    Bvh bvh;               // the tree's statistics (its arrays are moved into nodes/prim_index)
};

FlatScene flatten(const Scene& scene, const BvhOptions& bvh_options = {});

// Splits spp into strata_x * strata_y = spp with strata_x the largest divisor <= sqrt(spp).
void strata_grid(uint32_t spp, uint32_t& strata_x, uint32_t& strata_y);

gpu::SceneGlobals make_globals(const Scene& scene, const FlatScene& flat,
                               const RenderSettings& settings);

struct Progress {
    uint32_t samples_done;
    uint32_t samples_total;
    double seconds;
};

class Renderer {
public:
    // With sampler SAMPLER_ADAPTIVE every pass runs the AdaptiveSampler (`adaptive`) instead
    // of the render kernel, whose pipeline is then not made.
    Renderer(vk::Context& ctx, const FlatScene& flat, const gpu::SceneGlobals& globals,
             uint32_t sampler, uint32_t light_samples = 1, const AdaptiveSettings& adaptive = {});

    void reset(); // zero the accumulation and the ray counters
    // New camera, bounces, ... for the same scene and image size (the viewer); resets.
    void set_globals(const gpu::SceneGlobals& globals);
    // Adds `samples` per pixel, sample indices continuing from samples_done(). Calls
    // `progress` after each submitted pass.
    void render(uint32_t samples, const std::function<void(const Progress&)>& progress = {});
    // The viewer's partial pass, for when one sample of the whole image takes longer than a
    // frame: adds `samples` (indices from first_sample) to the rows [y, y + band_rows) for each
    // y in band_starts, in one submit (adaptive: whole passes, added by the call whose bands
    // include row 0; the other calls add nothing). band_rows and each y are multiples of
    // gpu::WORKGROUP_SIZE_Y, band_rows <= 256. samples_done() is left alone: pixels then differ
    // in count and the caller knows which have what (the image, sum / count per pixel, stays
    // exact).
    void render_bands(uint32_t first_sample, uint32_t samples,
                      std::span<const uint32_t> band_starts, uint32_t band_rows);
    // Mean radiance, RGBA float, row 0 at the top, A = 1.
    std::vector<float> image();

    uint32_t samples_done() const { return samples_done_; }
    uint64_t primary_rays() const { return primary_rays_; }
    uint64_t total_rays() const { return total_rays_; }
    // lavapipe: the most loop iterations one sample cost a subgroup (summed over its lanes);
    // elsewhere the most one invocation ran. See LAVAPIPE_LOOP_LIMIT in render.cpp.
    uint32_t max_loop_iterations() const { return max_loop_iterations_; }
    double device_seconds() const { return device_seconds_; }
    const gpu::SceneGlobals& globals() const { return globals_; }
    vk::Buffer& buffer(uint32_t binding) { return buffers_.at(binding); }

private:
    // Every pixel when band_starts is empty, else those bands (render_bands).
    void pass(uint32_t first_sample, uint32_t samples, std::span<const uint32_t> band_starts = {},
              uint32_t band_rows = 0);
    vk::Context& ctx_;
    gpu::SceneGlobals globals_;
    std::vector<vk::Buffer> buffers_; // indexed by BINDING_*
    std::unique_ptr<vk::ComputePipeline> pipeline_;
    std::unique_ptr<AdaptiveSampler> adaptive_; // only for SAMPLER_ADAPTIVE
    void adaptive_passes(uint32_t first_pass, uint32_t passes);
    VkQueryPool queries_ = VK_NULL_HANDLE;
    uint32_t samples_done_ = 0;
    uint64_t primary_rays_ = 0;
    uint32_t dispatch_round(uint32_t first_sample, uint32_t samples,
                            std::span<const uint32_t> band_starts, uint32_t band_rows);
    uint64_t total_rays_ = 0;
    uint32_t max_loop_iterations_ = 0;
    bool loop_warning_ = false;
    double device_seconds_ = 0.0;

public:
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;
};

// The specialization constants of the render kernels, by layout.h's SPEC_* ids: the scene's
// feature bits, the sampler, the light samples per hit, and whether lavapipe's loop budget
// applies (CPU devices).
std::vector<uint32_t> render_specialization(const vk::Context& ctx, uint32_t features,
                                            uint32_t sampler, uint32_t light_samples);

// The descriptor types of the render kernel's set, by binding (shaders/bindings.glsl).
std::vector<VkDescriptorType> render_bindings();
// Uploads a flattened scene into buffers indexed by binding (accumulation sized for the image).
std::vector<vk::Buffer> upload_scene(vk::Context& ctx, const FlatScene& flat,
                                     const gpu::SceneGlobals& globals);

} // namespace drt
