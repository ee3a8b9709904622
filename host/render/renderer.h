// renderer.h — from a flattened scene to an accumulated image. make_renderer() is the one way
// drt render, drt view and the tests make a Renderer; the Renderer owns the scene's buffers
// and the render pipeline (or the adaptive sampler), adds samples per pixel in bounded passes
// and reads back sum / count.
#pragma once

#include "layout.h"
#include "render/adaptive.h"
#include "render/film.h"
#include "render/flatten.h"
#include "scene/scene.h"
#include "vk/buffer.h"
#include "vk/pipeline.h"
#include "vk/timer.h"

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace drt {

// Wall time a pass aims at by default: short enough for progress reports, interruption and
// watchdogs, long enough that a pixel gets several samples a pass where it can, so the kernel's
// lanes have a next sample to start when their path ends (render.comp; about 7 % at 8 bounces
// on the default scene at 128 x 128 with long passes).
inline constexpr double PASS_TARGET_SECONDS = 1.0;

// What a render is asked for, beyond the scene.
struct RenderSettings {
    uint32_t width = 512;
    uint32_t height = 512;
    uint32_t spp = 64; // the stratification epoch: jittered visits each stratum once per spp
    uint32_t sampler = gpu::SAMPLER_JITTERED;
    uint32_t max_bounces = 8;
    uint32_t seed = 0;
    uint32_t light_samples = 1;   // area-light samples per diffuse hit; 0: BSDF sampling only
    AdaptiveSettings adaptive;    // with SAMPLER_ADAPTIVE
    std::optional<Camera> camera; // the scene's when empty (the viewer moves its own)
    // A piece of the render (README "Rendering on a cluster"): its samples start at index
    // first_sample (a --sample-range's A; strata stay spp's), and its film holds only
    // `region` of the frame (Region{}: all of it).
    uint32_t first_sample = 0;
    Region region;
};

// The per-render constants of the kernels.
gpu::SceneGlobals make_globals(const Scene& scene, const FlatScene& flat,
                               const RenderSettings& settings);

struct Progress {
    uint32_t samples_done;
    uint32_t samples_total;
    double seconds;
};

class Renderer {
  public:
    // The kernel is specialised for scene_features(flat, globals). With SAMPLER_ADAPTIVE every
    // pass runs the AdaptiveSampler instead, and the render pipeline is not made.
    Renderer(vk::Context& ctx, const FlatScene& flat, const gpu::SceneGlobals& globals,
             const RenderSettings& settings);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    void reset(); // zero the accumulation and the ray counters; samples_done() = first_sample
    // New camera, bounces, ... for the same scene, image size and features (the viewer); resets.
    void set_globals(const gpu::SceneGlobals& globals);
    // Adds `samples` per pixel, sample indices continuing from samples_done(). Calls
    // `progress` after each submitted pass, then `stop`: true ends the render there, between
    // passes, every pixel holding samples_done() - first_sample samples. Passes aim at
    // `pass_seconds` of wall time each (after a first pass of one sample that measures).
    void render(uint32_t samples, const std::function<void(const Progress&)>& progress = {},
                const std::function<bool()>& stop = {},
                double pass_seconds = PASS_TARGET_SECONDS);
    // The viewer's partial pass, for when one sample of the whole image takes longer than a
    // frame: adds `samples` (indices from first_sample) to the rows [y, y + band_rows) for each
    // y in band_starts, in one submit (adaptive: whole passes, added by the call whose bands
    // include row 0; the other calls add nothing). band_rows and each y are multiples of
    // gpu::WORKGROUP_SIZE_Y, band_rows <= 256. samples_done() is left alone: pixels then differ
    // in count and the caller knows which have what (the image, sum / count per pixel, stays
    // exact).
    void render_bands(uint32_t first_sample, uint32_t samples,
                      std::span<const uint32_t> band_starts, uint32_t band_rows);
    // Mean radiance of the region's pixels, RGBA float, row 0 at the top, A = 1.
    std::vector<float> image();
    // The exact per-pixel sums and counts behind it (render/film.h), the region's pixels row
    // by row; a count is the samples the film holds, from first_sample on.
    std::vector<FilmPixel> film();
    // Continues a film that film() returned (a checkpoint): its pixels become the
    // accumulation and samples_done() = first_sample + their least count. Counts above the
    // render's spp - first_sample are refused.
    void load_film(const std::vector<FilmPixel>& film);
    // The pixels this Renderer renders, in the frame (settings.region resolved).
    const Region& region() const { return region_; }
    uint32_t first_sample() const { return first_sample_; }

    uint32_t samples_done() const { return samples_done_; }
    uint64_t primary_rays() const { return primary_rays_; }
    uint64_t total_rays() const { return total_rays_; }
    // Device time of every pass so far (timestamps; host time where the queue has none).
    double device_seconds() const { return device_seconds_; }
    // Dispatch rounds repeated because lavapipe's loop limit stopped pixels short, and
    // samples kept although the limit cut them (one sample alone needed more than it).
    uint32_t repeated_rounds() const { return repeated_rounds_; }
    uint64_t cut_samples() const { return cut_samples_; }
    uint32_t features() const { return features_; }
    uint32_t sampler() const { return sampler_; }
    uint32_t spp() const { return spp_; } // the sampler's epoch, a constant of the kernel
    const gpu::SceneGlobals& globals() const { return globals_; }
    vk::Buffer& buffer(uint32_t binding) { return buffers_.at(binding); }

  private:
    // One dispatch that renders nothing, so the driver compiles the kernel before any timed pass.
    void compile_kernel();
    // Every pixel when band_starts is empty, else those bands (render_bands).
    void pass(uint32_t first_sample, uint32_t samples, std::span<const uint32_t> band_starts = {},
              uint32_t band_rows = 0);
    struct Round {
        uint32_t pixels_behind; // stopped short of the pass's samples by the loop limit
        uint32_t pixels_stuck;  // ... without finishing a single sample
    };
    Round dispatch_round(uint32_t first_sample, uint32_t samples,
                         std::span<const uint32_t> band_starts, uint32_t band_rows, bool keep_cut);
    void adaptive_passes(uint32_t first_pass, uint32_t passes);
    void count_cut(uint64_t cut);

    vk::Context& ctx_;
    gpu::SceneGlobals globals_;
    uint32_t features_;
    uint32_t sampler_;
    uint32_t spp_;          // the render's total (the strata), bounding a loaded film's counts
    uint32_t first_sample_; // samples_done() after reset()
    Region region_;         // the pixels rendered
    Region film_rect_;      // the pixels the accumulation buffer holds: the region, or the
                            // whole frame for the adaptive sampler (its lattice is the frame's)
    std::vector<vk::Buffer> buffers_; // indexed by BINDING_*
    std::unique_ptr<vk::ComputePipeline> pipeline_;
    std::unique_ptr<AdaptiveSampler> adaptive_; // only for SAMPLER_ADAPTIVE
    vk::GpuTimer timer_;
    uint32_t samples_done_ = 0;
    uint64_t primary_rays_ = 0;
    uint64_t total_rays_ = 0;
    double device_seconds_ = 0.0;
    uint32_t repeated_rounds_ = 0;
    uint64_t cut_samples_ = 0;
};

// Globals from the scene and settings, then the Renderer: what every front end calls.
std::unique_ptr<Renderer> make_renderer(vk::Context& ctx, const Scene& scene, const FlatScene& flat,
                                        const RenderSettings& settings);

} // namespace drt
