// renderer.cpp — the render loop: a pass adds k samples per pixel as one dispatch per tile,
// all in one submit; k adapts so a pass takes about PASS_TARGET_SECONDS, bounding the work of
// every submit (a GPU watchdog never sees a long one) while keeping lavapipe's threads busy.
#include "render/renderer.h"

#include "render/bindings.h"
#include "render/camera.h"
#include "render/features.h"
#include "render/film.h"
#include "render/sampler.h"
#include "render_spv.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace drt {

// Tile of one dispatch: 256 x 256 pixels = 1024 workgroups of 8 x 8, enough to fill a GPU's
// or lavapipe's threads, small enough that a dispatch of a few samples stays short.
constexpr uint32_t TILE = 256;

gpu::SceneGlobals make_globals(const Scene& scene, const FlatScene& flat,
                               const RenderSettings& settings) {
    gpu::SceneGlobals g{};
    pack_camera(settings.camera ? *settings.camera : scene.camera, settings.width, settings.height,
                !flat.tracks.empty(), g);
    g.background = glm::vec4(scene.background, 0.0f);
    g.width = settings.width;
    g.height = settings.height;
    g.num_triangles = static_cast<uint32_t>(flat.triangles.size());
    g.num_spheres = static_cast<uint32_t>(flat.spheres.size());
    g.num_lights = static_cast<uint32_t>(flat.lights.size());
    g.num_punctual = static_cast<uint32_t>(flat.punctual.size());
    g.max_bounces = settings.max_bounces;
    g.seed = settings.seed;
    g.loop_probe = gpu::LOOP_PROBE_ITERATIONS;
    g.env_width = flat.env_width;
    g.env_height = flat.env_height;
    g.env_cos = std::cos(scene.environment.rotation);
    g.env_sin = std::sin(scene.environment.rotation);
    g.texel_split = flat.texel_split;
    pack_sobol_epochs(settings.spp, g);
    for (size_t i = 0; i < flat.guide_spheres.size() && i < gpu::GUIDE_TARGETS_MAX; ++i) {
        const gpu::Sphere& s = flat.spheres[flat.guide_spheres[i]];
        g.guide_spheres[i] = glm::vec4(s.center, s.radius);
    }
    return g;
}

std::unique_ptr<Renderer> make_renderer(vk::Context& ctx, const Scene& scene, const FlatScene& flat,
                                        const RenderSettings& settings) {
    return std::make_unique<Renderer>(ctx, flat, make_globals(scene, flat, settings), settings);
}

// The settings' region within the frame, or the whole frame.
static Region checked_region(const RenderSettings& s) {
    const Region r = resolve_region(s.region, s.width, s.height);
    if (r.x0 >= r.x1 || r.y0 >= r.y1 || r.x1 > s.width || r.y1 > s.height)
        throw Error("region " + r.str() + " is not a part of the " + std::to_string(s.width) +
                    " x " + std::to_string(s.height) +
                    " frame (X0 < X1 <= width, Y0 < Y1 <= "
                    "height)");
    return r;
}

Renderer::Renderer(vk::Context& ctx, const FlatScene& flat, const gpu::SceneGlobals& globals,
                   const RenderSettings& settings)
    : ctx_(ctx), globals_(globals), features_(scene_features(flat, globals)),
      sampler_(settings.sampler), spp_(settings.spp), first_sample_(settings.first_sample),
      region_(checked_region(settings)),
      film_rect_(settings.sampler == gpu::SAMPLER_ADAPTIVE
                     ? Region{0, 0, settings.width, settings.height}
                     : region_),
      buffers_(upload_scene(ctx, flat, globals, film_rect_.pixels())), timer_(ctx) {
    std::vector<uint32_t> spec = render_specialization(ctx, flat, features_, settings.sampler,
                                                       settings.light_samples, settings.spp);
    if (settings.sampler == gpu::SAMPLER_ADAPTIVE) {
        adaptive_ = std::make_unique<AdaptiveSampler>(ctx, buffers_, spec, globals.width,
                                                      globals.height, settings.adaptive);
    } else {
        pipeline_ = std::make_unique<vk::ComputePipeline>(
            ctx, std::span<const uint32_t>(render_spv, sizeof(render_spv) / sizeof(uint32_t)),
            render_bindings(), static_cast<uint32_t>(sizeof(gpu::DispatchParams)), spec);
        for (uint32_t i = 0; i < gpu::BINDING_COUNT; ++i) pipeline_->bind_buffer(i, buffers_[i]);
        compile_kernel();
    }
    reset();
}

// llvmpipe compiles a kernel at its first dispatch, not when the pipeline is made, unless Mesa's
// shader cache (~/.cache/mesa_shader_cache) has it. The kernel is specialised for the scene's
// features, the sampler and its epoch (the spp), so the first render at a new spp compiled in
// its first pass: 0.3 s of a 0.05 s render on tools/converge's edges scene, counted as render
// time. One workgroup whose pixels all lie right of the frame (render.comp returns at once)
// moves that into the set-up, outside the passes' timers.
void Renderer::compile_kernel() {
    VkCommandBuffer cmd = ctx_.begin_commands();
    const gpu::DispatchParams p{.tile_x = globals_.width, .tile_y = 0};
    pipeline_->dispatch(cmd, &p, 1, 1);
    ctx_.submit_and_wait(cmd);
}

Renderer::~Renderer() = default;

void Renderer::reset() {
    buffers_[gpu::BINDING_ACCUM].fill_zero();
    samples_done_ = first_sample_;
    primary_rays_ = 0;
    total_rays_ = 0;
    device_seconds_ = 0.0;
}

void Renderer::set_globals(const gpu::SceneGlobals& globals) {
    if (globals.width != globals_.width || globals.height != globals_.height)
        throw Error("Renderer::set_globals cannot change the image size; make a new Renderer");
    globals_ = globals;
    buffers_[gpu::BINDING_GLOBALS].upload(&globals_, sizeof(globals_));
    reset();
}

void Renderer::render_bands(uint32_t first_sample, uint32_t samples,
                            std::span<const uint32_t> band_starts, uint32_t band_rows) {
    if (region_ != Region{0, 0, globals_.width, globals_.height})
        throw Error("Renderer::render_bands renders the whole frame, not a region");
    if (band_rows == 0 || band_rows > TILE || band_rows % gpu::WORKGROUP_SIZE_Y != 0)
        throw Error("Renderer::render_bands: band_rows must be a multiple of 8 up to 256");
    if (adaptive_) {
        // Adaptive passes are whole-image (docs/adaptive.md): the call with row 0 adds them.
        if (std::find(band_starts.begin(), band_starts.end(), 0u) != band_starts.end())
            adaptive_passes(first_sample, samples);
        return;
    }
    if (!band_starts.empty()) pass(first_sample, samples, band_starts, band_rows);
}

void Renderer::count_cut(uint64_t cut) {
    if (cut > 0 && cut_samples_ == 0)
        std::fprintf(stderr,
                     "drt: warning: a sample needed more loop iterations than lavapipe runs in "
                     "one invocation (65535); its path was cut short (fewer --max-bounces "
                     "helps)\n");
    cut_samples_ += cut;
}

void Renderer::adaptive_passes(uint32_t first_pass, uint32_t passes) {
    for (uint32_t i = 0; i < passes; ++i) {
        AdaptiveStats st = adaptive_->pass(first_pass + i, globals_.seed, region_.y0, region_.y1);
        primary_rays_ += st.primary_rays;
        total_rays_ += st.total_rays;
        device_seconds_ += st.seconds;
        count_cut(st.cut_samples);
    }
}

void Renderer::pass(uint32_t first_sample, uint32_t samples, std::span<const uint32_t> band_starts,
                    uint32_t band_rows) {
    // Again until no pixel is behind (shaders/bindings.glsl, "lavapipe's loop limit"). A round
    // in which some pixel finished no sample is followed by one that keeps each pixel's first
    // sample even if the limit cuts it, so every round makes progress.
    bool keep_cut = false;
    for (;;) {
        Round r = dispatch_round(first_sample, samples, band_starts, band_rows, keep_cut);
        if (r.pixels_behind == 0) break;
        ++repeated_rounds_;
        keep_cut = r.pixels_stuck > 0;
    }
}

Renderer::Round Renderer::dispatch_round(uint32_t first_sample, uint32_t samples,
                                         std::span<const uint32_t> band_starts, uint32_t band_rows,
                                         bool keep_cut) {
    VkCommandBuffer cmd = ctx_.begin_commands();
    // The kernel counts rays in 32 bits; a pass stays far below 2^32, so counters restart every
    // pass and the host keeps the 64-bit totals.
    vkCmdFillBuffer(cmd, buffers_[gpu::BINDING_STATS].handle(), 0, VK_WHOLE_SIZE, 0);
    VkMemoryBarrier fill{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    fill.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    fill.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                         0, 1, &fill, 0, nullptr, 0, nullptr);
    timer_.begin(cmd);
    // One dispatch per tile; tiles touch disjoint pixels, so they need no barrier between them.
    // Tiles start at the region's corner; the kernel leaves pixels outside the film alone.
    const Region& f = film_rect_;
    auto rows = [&](uint32_t y, uint32_t tile_rows, uint32_t y_end) {
        for (uint32_t x = region_.x0; x < region_.x1; x += TILE) {
            const gpu::DispatchParams p{.tile_x = x,
                                        .tile_y = y,
                                        .sample_start = first_sample,
                                        .sample_count = samples,
                                        .keep_cut = keep_cut ? 1u : 0u,
                                        .count_base = first_sample_,
                                        .film_x = f.x0,
                                        .film_y = f.y0,
                                        .film_width = f.width(),
                                        .film_height = f.height()};
            uint32_t w = std::min(TILE, region_.x1 - x);
            uint32_t h = std::min(tile_rows, y_end - y);
            pipeline_->dispatch(cmd, &p, (w + gpu::WORKGROUP_SIZE_X - 1) / gpu::WORKGROUP_SIZE_X,
                                (h + gpu::WORKGROUP_SIZE_Y - 1) / gpu::WORKGROUP_SIZE_Y);
        }
    };
    if (band_starts.empty())
        for (uint32_t y = region_.y0; y < region_.y1; y += TILE)
            rows(y, TILE, region_.y1);
    for (uint32_t y : band_starts)
        if (y < globals_.height) rows(y, band_rows, globals_.height);
    vk::compute_barrier(cmd);
    timer_.end(cmd);
    device_seconds_ += timer_.submit_and_wait(cmd);
    uint32_t counts[gpu::STAT_COUNT];
    buffers_[gpu::BINDING_STATS].download(counts, sizeof(counts));
    primary_rays_ += counts[gpu::STAT_PRIMARY_RAYS];
    total_rays_ += counts[gpu::STAT_TOTAL_RAYS];
    count_cut(counts[gpu::STAT_SAMPLES_CUT]);
    return {counts[gpu::STAT_PIXELS_BEHIND], counts[gpu::STAT_PIXELS_STUCK]};
}

void Renderer::render(uint32_t samples, const std::function<void(const Progress&)>& progress,
                      const std::function<bool()>& stop, double pass_seconds) {
    uint32_t done = 0;
    uint32_t batch = 1;
    auto start = std::chrono::steady_clock::now();
    while (done < samples) {
        uint32_t k = std::min(batch, samples - done);
        auto t0 = std::chrono::steady_clock::now();
        if (adaptive_) {
            k = 1; // one adaptive pass at a time: each is many submits already
            adaptive_passes(samples_done_, 1);
        } else {
            pass(samples_done_, k);
        }
        double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        samples_done_ += k;
        done += k;
        // Grow or shrink the batch towards the target pass time, by up to 16x a step. A pass
        // costs more than its samples (on lavapipe at 512 x 512 about 0.03 s: the dispatches and
        // every pixel's read-modify-write of the film), and the first pass of one sample
        // overestimates a sample's cost by it, so the jump it suggests is safe; growing by
        // doubling (1 + 2 + 4 + 1 passes for 8 spp) cost a quarter of a short render's time.
        double per_sample = dt / k;
        uint32_t ideal =
            per_sample > 0.0
                ? static_cast<uint32_t>(std::clamp(pass_seconds / per_sample, 1.0, 4096.0))
                : 4096u;
        batch = std::clamp(ideal, 1u, std::max(1u, 16 * k));
        if (progress)
            progress(
                {done, samples,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
        if (stop && stop()) break;
    }
}

std::vector<FilmPixel> Renderer::film() {
    std::vector<FilmPixel> f(film_rect_.pixels());
    if (film_rect_ == region_) {
        buffers_[gpu::BINDING_ACCUM].download(f.data(), f.size() * sizeof(FilmPixel));
        return f;
    }
    // The adaptive sampler's film is the whole frame; the region is a part of its rows.
    const uint64_t row = film_rect_.width();
    std::vector<FilmPixel> rows(row * region_.height());
    buffers_[gpu::BINDING_ACCUM].download(rows.data(), rows.size() * sizeof(FilmPixel),
                                          region_.y0 * row * sizeof(FilmPixel));
    f.resize(region_.pixels());
    for (uint32_t y = 0; y < region_.height(); ++y)
        std::copy_n(rows.begin() + y * row + region_.x0, region_.width(),
                    f.begin() + uint64_t(y) * region_.width());
    return f;
}

void Renderer::load_film(const std::vector<FilmPixel>& film) {
    if (film.size() != region_.pixels())
        throw Error("a film of " + std::to_string(film.size()) +
                    " pixels cannot continue a "
                    "region of " +
                    std::to_string(region_.pixels()));
    uint32_t least = UINT32_MAX, most = 0;
    for (const FilmPixel& p : film) {
        least = std::min(least, p.count.x);
        most = std::max(most, p.count.x);
    }
    const uint32_t room = spp_ > first_sample_ ? spp_ - first_sample_ : 0;
    if (most > room)
        throw Error("the film holds " + std::to_string(most) +
                    " samples in a pixel, more than "
                    "the " +
                    std::to_string(room) + " it is for");
    // An adaptive pass adds one sample to every pixel: its films are always even.
    if (adaptive_ && least != most)
        throw Error("an adaptive film holds the same number of passes in every pixel");
    reset();
    if (film_rect_ == region_) {
        buffers_[gpu::BINDING_ACCUM].upload(film.data(), film.size() * sizeof(FilmPixel));
    } else {
        const uint64_t row = film_rect_.width();
        for (uint32_t y = 0; y < region_.height(); ++y)
            buffers_[gpu::BINDING_ACCUM].upload(
                film.data() + uint64_t(y) * region_.width(), region_.width() * sizeof(FilmPixel),
                ((region_.y0 + y) * row + region_.x0) * sizeof(FilmPixel));
    }
    samples_done_ = first_sample_ + least;
}

std::vector<float> Renderer::image() {
    return mean_image(film());
}

} // namespace drt
