// progressive.h — the viewer's progressive accumulation: how much each frame adds. A frame
// adds a slice of band-samples (one sample of one band of BAND_ROWS rows) to the Renderer, so
// a frame stays near FRAME_TARGET_SECONDS whether one sample of the image takes a millisecond
// (a GPU: many whole samples a frame) or a second (lavapipe at 512 x 512: a few bands a frame,
// after a coarse preview of the whole image).
#pragma once

#include "render/renderer.h"

#include <chrono>
#include <functional>
#include <memory>
#include <vector>

namespace drt {

// ---- Knobs, with their reasons ------------------------------------------------------------------
// Wall time a frame's rendering aims at: 50-100 ms keeps the window responsive on lavapipe;
// a GPU reaches it with many samples per frame.
constexpr double FRAME_TARGET_SECONDS = 0.075;
// How fast the work per frame may grow from one frame to the next: the first estimates (a few
// rows) are dominated by fixed costs and would overshoot.
constexpr double WORK_GROWTH = 4.0;
// Whole samples one pass may add: a bound on a single submit however fast the device is.
constexpr uint32_t MAX_SAMPLES_PER_PASS = 1024;
// Rows of a band, the unit of a partial pass: one workgroup high (Renderer::render_bands).
constexpr uint32_t BAND_ROWS = gpu::WORKGROUP_SIZE_Y;
// Rows of a band when whole samples are added: the Renderer's tile height, few dispatches.
constexpr uint32_t FULL_PASS_ROWS = 256;
// When one sample of the image takes longer than a frame, a restart first renders one sample
// of a preview this many times smaller per side (1/16 of the work), so a moving camera shows a
// whole, coarse image at once instead of a few bands.
constexpr uint32_t PREVIEW_DIVISOR = 4;

class Progressive {
  public:
    // Makes a Renderer of the current view at another size (the preview's).
    using MakeRenderer = std::function<std::unique_ptr<Renderer>(uint32_t width, uint32_t height)>;

    // A new renderer for a width x height view (new size, sampler or features).
    void start(std::unique_ptr<Renderer> renderer, uint32_t width, uint32_t height);
    // Same renderer, new view: the accumulation restarts (and the preview's, if there is one).
    void restart(const gpu::SceneGlobals& globals, const gpu::SceneGlobals& preview_globals);
    // Adds the next slice towards `target` band-samples; `frames` > 0 splits the target evenly
    // over that many frames (scripted runs: timing-independent). Returns the seconds it took.
    double render_slice(uint64_t target, uint32_t frames, const MakeRenderer& make_preview);

    Renderer& renderer() { return *renderer_; }
    Renderer* preview() { return preview_.get(); } // null until a frame needed one
    bool preview_ready() const { return preview_ready_; }
    uint32_t bands() const { return bands_; }
    uint64_t done() const { return done_; }
    double spp() const { return double(done_) / bands_; }
    double seconds() const; // since the accumulation started
    VkExtent2D preview_extent() const;

  private:
    std::unique_ptr<Renderer> renderer_;
    std::unique_ptr<Renderer> preview_; // made once a full sample proves slower than a frame
    bool preview_ready_ = false;        // it holds a sample of the current view
    uint32_t width_ = 0, height_ = 0;
    // done_ of the target band-samples; band-sample i is sample i / bands_ of band
    // order_[i % bands_], order_ interleaving the bands so a part of a sample covers the whole
    // image sparsely.
    uint32_t bands_ = 0;
    std::vector<uint32_t> order_;
    uint64_t done_ = 0;
    double seconds_per_band_sample_ = 0.0; // kept across restarts: the scene costs the same
    uint64_t last_work_ = 1;
    std::chrono::steady_clock::time_point started_;
};

} // namespace drt
