// progressive.cpp — slices of band-samples sized by a running estimate of their cost, in a
// bit-reversed band order so any prefix of a sample is spread evenly over the image.
#include "viewer/progressive.h"

#include <algorithm>

namespace drt {

// The bands of a pass over every row.
static std::vector<uint32_t> full_pass(uint32_t height) {
    std::vector<uint32_t> starts;
    for (uint32_t y = 0; y < height; y += FULL_PASS_ROWS) starts.push_back(y);
    return starts;
}

void Progressive::start(std::unique_ptr<Renderer> renderer, uint32_t width, uint32_t height) {
    preview_.reset();
    renderer_ = std::move(renderer);
    width_ = width;
    height_ = height;
    bands_ = (height + BAND_ROWS - 1) / BAND_ROWS;
    uint32_t bits = 0;
    while ((1u << bits) < bands_) ++bits;
    order_.clear();
    for (uint32_t i = 0; i < (1u << bits); ++i) {
        uint32_t r = 0;
        for (uint32_t b = 0; b < bits; ++b) r |= ((i >> b) & 1u) << (bits - 1 - b);
        if (r < bands_) order_.push_back(r * BAND_ROWS);
    }
    done_ = 0;
    preview_ready_ = false;
    started_ = std::chrono::steady_clock::now();
}

void Progressive::restart(const gpu::SceneGlobals& globals,
                          const gpu::SceneGlobals& preview_globals) {
    renderer_->set_globals(globals);
    if (preview_) preview_->set_globals(preview_globals);
    done_ = 0;
    preview_ready_ = false;
    started_ = std::chrono::steady_clock::now();
}

double Progressive::seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

VkExtent2D Progressive::preview_extent() const {
    return {(width_ + PREVIEW_DIVISOR - 1) / PREVIEW_DIVISOR,
            (height_ + PREVIEW_DIVISOR - 1) / PREVIEW_DIVISOR};
}

double Progressive::render_slice(uint64_t target, uint32_t frames,
                                 const MakeRenderer& make_preview) {
    uint64_t work;
    if (frames > 0) { // scripted: an even, timing-independent split over the frames
        work = (target + frames - 1) / frames;
    } else if (seconds_per_band_sample_ > 0.0) {
        double ideal = FRAME_TARGET_SECONDS / seconds_per_band_sample_;
        work = uint64_t(std::clamp(ideal, 1.0, double(last_work_) * WORK_GROWTH));
    } else {
        work = 1;
    }
    work = std::min(work, target - done_);
    last_work_ = std::max<uint64_t>(1, work);
    const bool slow = seconds_per_band_sample_ * bands_ > FRAME_TARGET_SECONDS;
    if (slow && frames == 0 && done_ < bands_ && !preview_ready_) {
        const VkExtent2D p = preview_extent();
        if (!preview_) preview_ = make_preview(p.width, p.height);
        preview_->render_bands(0, 1, full_pass(p.height), FULL_PASS_ROWS);
        preview_ready_ = true;
        // It took about 1/16 of a sample: this frame's own share is smaller.
        uint64_t share = bands_ / (PREVIEW_DIVISOR * PREVIEW_DIVISOR);
        work = std::max<uint64_t>(1, work > share ? work - share : 1);
    }
    auto t0 = std::chrono::steady_clock::now(); // the estimate is of full-resolution work only
    uint64_t end = done_ + work;
    while (done_ < end) {
        uint32_t sample = uint32_t(done_ / bands_);
        uint32_t band = uint32_t(done_ % bands_);
        if (band == 0 && end - done_ >= bands_) { // whole samples: all rows in one pass
            uint32_t k = uint32_t(std::min<uint64_t>((end - done_) / bands_, MAX_SAMPLES_PER_PASS));
            renderer_->render_bands(sample, k, full_pass(height_), FULL_PASS_ROWS);
            done_ += uint64_t(k) * bands_;
        } else { // part of one sample: the next bands in order_
            uint32_t n = uint32_t(std::min<uint64_t>(end - done_, bands_ - band));
            renderer_->render_bands(sample, 1, std::span(order_).subspan(band, n), BAND_ROWS);
            done_ += n;
        }
    }
    double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (work > 0) {
        double per = dt / double(work);
        // Smoothed: bands differ in cost (sky rows are cheap).
        seconds_per_band_sample_ =
            seconds_per_band_sample_ > 0.0 ? 0.5 * (seconds_per_band_sample_ + per) : per;
    }
    return dt;
}

} // namespace drt
