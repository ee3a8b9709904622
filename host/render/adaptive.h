// adaptive.h — the adaptive supersampling sampler (course notes, "Adaptive supersampling";
// Whitted 1980; Shirley 10.11) on the host side: the lattice of one band of rows on the
// device, and a pass = bands of level-by-level dispatches of shaders/adaptive.comp. The
// Renderer owns one when its sampler is SAMPLER_ADAPTIVE (docs/adaptive.md).
#pragma once

#include "layout.h"
#include "vk/buffer.h"
#include "vk/pipeline.h"
#include "vk/timer.h"

#include <glm/glm.hpp>

#include <array>
#include <memory>
#include <vector>

namespace drt {

struct AdaptiveSettings {
    float threshold = 0.3f; // subdivide a cell whose corners differ by at least this (0 .. 3)
    uint32_t depth = 3;     // cells down to 2^-depth of a pixel (0 .. ADAPTIVE_MAX_DEPTH)
    // Lattice points one band may hold; 0: as many as fit the device's buffer limit (at most
    // 2^22). Tests make it small to force many bands.
    uint32_t band_points = 0;
};

// What one pass cost.
struct AdaptiveStats {
    uint64_t primary_rays = 0; // lattice points traced
    uint64_t total_rays = 0;   // every ray, secondary and shadow rays included
    uint64_t cut_samples = 0;  // points the loop limit cut short (bindings.glsl)
    double seconds = 0.0;      // device time (timestamps; host time where there are none)
};

class AdaptiveSampler {
  public:
    // render_buffers: the Renderer's, by binding (the scene, accumulation and counters);
    // render_spec: the render kernel's specialization constants (render_specialization).
    AdaptiveSampler(vk::Context& ctx, std::vector<vk::Buffer>& render_buffers,
                    std::vector<uint32_t> render_spec, uint32_t width, uint32_t height,
                    const AdaptiveSettings& settings);
    ~AdaptiveSampler();
    AdaptiveSampler(const AdaptiveSampler&) = delete;
    AdaptiveSampler& operator=(const AdaptiveSampler&) = delete;

    // Pass `pass` (the sample index): adds every pixel's area-weighted estimate with count 1
    // to the accumulation buffer. Only pixel rows [row_lo, row_hi) are sure to be right: a region
    // render traces just the bands of cell rows they need (the bands the whole pass would
    // have, so their bits are the whole pass's); the other rows get counts, not estimates.
    AdaptiveStats pass(uint32_t pass, uint32_t seed, uint32_t row_lo = 0,
                       uint32_t row_hi = UINT32_MAX);

    // The lattice's offset of a pass, in pixels, in [0, 1)^2: 0 for pass 0 (the classic
    // pixel-corner lattice), then the R2 sequence (Roberts 2018) rotated by a hash of the seed.
    static glm::vec2 shift(uint32_t pass, uint32_t seed);
    // Cell rows one band holds (for tests and the README).
    uint32_t band_rows() const { return band_rows_; }

  private:
    void dispatch(VkCommandBuffer cmd, gpu::AdaptiveParams p, uint32_t count);
    vk::Context& ctx_;
    std::vector<vk::Buffer>& render_;
    AdaptiveSettings settings_;
    uint32_t width_, height_;
    uint32_t band_rows_ = 0;
    uint64_t band_points_ = 0;
    vk::Buffer color_, state_, list_, scratch_;
    // One pipeline per kernel mode (layout.h ADAPTIVE_*): both trace modes use the one at
    // ADAPTIVE_TRACE_COARSE, so ADAPTIVE_TRACE_LIST's entry stays empty.
    std::array<std::unique_ptr<vk::ComputePipeline>, gpu::ADAPTIVE_ARGS + 1> pipelines_;
    vk::ComputePipeline& pipeline(uint32_t mode);
    vk::GpuTimer timer_;
};

} // namespace drt
