// adaptive.cpp — adaptive supersampling (course notes, "Adaptive supersampling"; Whitted 1980;
// Shirley 10.11) as rounds of dispatches of shaders/adaptive.comp. A pass walks the lattice in
// horizontal bands of cell rows (bounded memory); each band traces its pixel corners, then per
// level decides which cells subdivide and traces the points they claimed, then adds its cells
// to the pixels they cover. The band's last lattice row is copied to the next band's first, so
// a point on a band boundary is traced once. docs/adaptive.md has the whole design.
#include "render/adaptive.h"

#include "adaptive_spv.h"
#include "error.h"
#include "render/bindings.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace drt {

// Lattice points of one band at most: 16 bytes each (colour, state) plus 6 on the lists, so a
// band stays under 92 MiB even where the device would allow more, and a level's claims fit
// one indirect dispatch of at most 65535 workgroups.
constexpr uint64_t MAX_BAND_POINTS = 65535ull * gpu::ADAPTIVE_WORKGROUP_SIZE;
// Workgroups of one dispatch along x (Vulkan guarantees 65535).
constexpr uint32_t MAX_GROUPS = 65535;

// Every transfer and shader write before it visible to every transfer, shader, host and
// indirect-argument read after it (the modes alternate with fills and copies of the same
// buffers).
static void barrier(VkCommandBuffer cmd) {
    VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                      VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT |
                      VK_ACCESS_HOST_READ_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                             VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                         0, 1, &b, 0, nullptr, 0, nullptr);
}

static std::string mib(uint64_t bytes) {
    return std::to_string((bytes + (1u << 20) - 1) >> 20);
}

AdaptiveSampler::AdaptiveSampler(vk::Context& ctx, std::vector<vk::Buffer>& render_buffers,
                                 std::vector<uint32_t> spec, uint32_t width, uint32_t height,
                                 const AdaptiveSettings& settings)
    : ctx_(ctx), render_(render_buffers), settings_(settings), width_(width), height_(height),
      timer_(ctx) {
    if (settings.depth > gpu::ADAPTIVE_MAX_DEPTH)
        throw Error("--adaptive-depth wants a whole number in [0, " +
                    std::to_string(gpu::ADAPTIVE_MAX_DEPTH) + "], got " +
                    std::to_string(settings.depth));
    const uint64_t limit = ctx.properties.limits.maxStorageBufferRange;
    const uint64_t S = 1u << settings.depth;
    // Shifted passes have a cell more per row and column than the image has pixels.
    const uint64_t row = S * (uint64_t(width) + 1) + 1;
    uint64_t points = std::min<uint64_t>(limit / 12, MAX_BAND_POINTS);
    if (settings.band_points > 0) points = std::min<uint64_t>(points, settings.band_points);
    uint64_t rows = points / row; // lattice rows of a band: S per cell row, plus one shared
    if (rows < S + 1)
        throw Error("--adaptive-depth " + std::to_string(settings.depth) + " at width " +
                    std::to_string(width) + " needs " + mib(row * (S + 1) * 16) +
                    " MiB for one row of pixels' lattice, more than a band may hold (" +
                    mib(points * 16) + " MiB on " + ctx.device_name() +
                    "); use a smaller --adaptive-depth or --width");
    band_rows_ = static_cast<uint32_t>(std::min<uint64_t>((rows - 1) / S, uint64_t(height) + 1));
    band_points_ = row * (uint64_t(band_rows_) * S + 1);
    const uint64_t pixels = uint64_t(width) * height;
    if (pixels * 16 > limit)
        throw Error("--sampler adaptive at " + std::to_string(width) + " x " +
                    std::to_string(height) + " needs " + mib(pixels * 16) +
                    " MiB for a pass's pixel estimates, more than " + ctx.device_name() +
                    " allows per storage buffer (" + mib(limit) + " MiB)");
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    color_ = vk::Buffer(ctx, band_points_ * 12, usage, "adaptive lattice colours");
    state_ = vk::Buffer(ctx, band_points_ * 4, usage, "adaptive lattice states");
    list_ = vk::Buffer(ctx, uint64_t(gpu::adaptive_list_length(uint32_t(band_points_))) * 4,
                       usage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, "adaptive trace list");
    scratch_ = vk::Buffer(ctx, pixels * 16, usage, "adaptive pixel estimates");
    scratch_.fill_zero();

    std::vector<VkDescriptorType> bindings = render_bindings();
    bindings.resize(gpu::ADAPTIVE_BINDING_COUNT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    // The lattice rays' other dimensions come from the random sampler (keyed per point), so
    // SAMPLER is RANDOM here whatever the Renderer's is.
    spec[gpu::SPEC_SAMPLER] = gpu::SAMPLER_RANDOM;
    spec.resize(gpu::SPEC_ADAPTIVE_KERNEL + 1);
    for (uint32_t mode = 0; mode < pipelines_.size(); ++mode) {
        if (mode == gpu::ADAPTIVE_TRACE_LIST) continue; // the trace pipeline runs it
        spec[gpu::SPEC_ADAPTIVE_KERNEL] = mode;
        auto& p = pipelines_[mode];
        p = std::make_unique<vk::ComputePipeline>(
            ctx, std::span<const uint32_t>(adaptive_spv, sizeof(adaptive_spv) / sizeof(uint32_t)),
            bindings, static_cast<uint32_t>(sizeof(gpu::AdaptiveParams)), spec);
        for (uint32_t i = 0; i < gpu::BINDING_COUNT; ++i)
            p->bind_buffer(i, render_[i]);
        p->bind_buffer(gpu::ADAPTIVE_BINDING_COLOR, color_);
        p->bind_buffer(gpu::ADAPTIVE_BINDING_STATE, state_);
        p->bind_buffer(gpu::ADAPTIVE_BINDING_LIST, list_);
        p->bind_buffer(gpu::ADAPTIVE_BINDING_SCRATCH, scratch_);
    }
}

vk::ComputePipeline& AdaptiveSampler::pipeline(uint32_t mode) {
    return *pipelines_.at(mode == gpu::ADAPTIVE_TRACE_LIST ? gpu::ADAPTIVE_TRACE_COARSE : mode);
}

AdaptiveSampler::~AdaptiveSampler() = default;

glm::vec2 AdaptiveSampler::shift(uint32_t pass, uint32_t seed) {
    if (pass == 0) return glm::vec2(0.0f);
    // splitmix64 of the seed: the rotation, so seeds see different shifts.
    uint64_t z = uint64_t(seed) + 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    const double rx = double(z >> 40) / double(1u << 24);
    const double ry = double((z >> 16) & 0xffffff) / double(1u << 24);
    // R2: the plastic number's powers, the 2D sequence with the most even prefixes.
    const double a1 = 0.7548776662466927, a2 = 0.5698402909980532;
    double x = std::fmod(rx + a1 * pass, 1.0), y = std::fmod(ry + a2 * pass, 1.0);
    // Kept below 1 after rounding to float, so the origin stays in [-1, 0).
    return glm::vec2(std::min(float(x), 0x1.fffffep-1f), std::min(float(y), 0x1.fffffep-1f));
}

void AdaptiveSampler::dispatch(VkCommandBuffer cmd, gpu::AdaptiveParams p, uint32_t count) {
    p.count = count;
    const uint32_t per = MAX_GROUPS * gpu::ADAPTIVE_WORKGROUP_SIZE;
    for (uint32_t first = 0; first < count;) {
        p.first = first;
        uint32_t n = std::min(per, count - first);
        pipeline(p.mode).dispatch(
            cmd, &p, (n + gpu::ADAPTIVE_WORKGROUP_SIZE - 1) / gpu::ADAPTIVE_WORKGROUP_SIZE, 1);
        first += n;
    }
}

AdaptiveStats AdaptiveSampler::pass(uint32_t pass, uint32_t seed, uint32_t row_lo,
                                    uint32_t row_hi) {
    AdaptiveStats st;
    const uint32_t S = 1u << settings_.depth;
    gpu::AdaptiveParams p{};
    p.pass = pass;
    p.depth = settings_.depth;
    p.threshold = settings_.threshold;
    p.capacity = static_cast<uint32_t>(band_points_);
    // Pass 0 is the lattice of the pixel corners; a shifted lattice starts a cell to the left
    // and above so that it still covers the image: origin = shift - 1 in [-1, 0).
    const glm::vec2 o = shift(pass, seed);
    p.cells_x = pass == 0 ? width_ : width_ + 1;
    p.cells_y = pass == 0 ? height_ : height_ + 1;
    p.origin_x = pass == 0 ? 0.0f : o.x - 1.0f;
    p.origin_y = pass == 0 ? 0.0f : o.y - 1.0f;
    const VkDeviceSize row = VkDeviceSize(S) * p.cells_x + 1;
    vk::Buffer& stats = render_[gpu::BINDING_STATS];
    // One submit a band, no round trip inside it: each level's trace is an indirect dispatch
    // sized by the level's decide. Bounded work per submit; counters restart every band (32
    // bits on the device) and the host keeps 64-bit totals.
    uint32_t previous_rows = 0;
    // The cell rows pixel rows [row_lo, row_hi) need (a shifted cell row r covers pixel rows r - 1
    // and r), in the bands the whole pass has: a region render starts at the band holding its first
    // cell row, traced afresh (points are pure functions of their lattice index, so a carried row
    // and a retraced one are the same bits), and ends with the band of its last.
    row_hi = std::min(row_hi, height_);
    const uint32_t c1 = std::min(p.cells_y, pass == 0 ? row_hi : row_hi + 1);
    const uint32_t first_band = std::min(row_lo, c1) / band_rows_ * band_rows_;
    for (uint32_t r0 = first_band; r0 < c1; r0 += band_rows_) {
        p.band_row0 = r0;
        p.band_rows = std::min(band_rows_, p.cells_y - r0);
        const VkDeviceSize lattice_rows = VkDeviceSize(S) * p.band_rows + 1;
        VkCommandBuffer cmd = ctx_.begin_commands();
        vkCmdFillBuffer(cmd, stats.handle(), 0, VK_WHOLE_SIZE, 0);
        timer_.begin(cmd);
        if (r0 == first_band) {
            vkCmdFillBuffer(cmd, state_.handle(), 0, 4 * row * lattice_rows, 0);
        } else {
            // The previous band's last lattice row is this band's first: carried, not retraced.
            const VkDeviceSize last = row * S * previous_rows;
            VkBufferCopy c{12 * last, 0, 12 * row};
            vkCmdCopyBuffer(cmd, color_.handle(), color_.handle(), 1, &c);
            VkBufferCopy s{4 * last, 0, 4 * row};
            vkCmdCopyBuffer(cmd, state_.handle(), state_.handle(), 1, &s);
            vkCmdFillBuffer(cmd, state_.handle(), 4 * row, 4 * row * (lattice_rows - 1), 0);
        }
        barrier(cmd);
        p.mode = gpu::ADAPTIVE_TRACE_COARSE;
        dispatch(cmd, p, (p.cells_x + 1) * (p.band_rows + 1));
        // Level by level: decide (level 0: every cell; then the children of the cells the
        // level above subdivided), which claims the next level's points; size the trace from
        // the claims and the next decide from the subdivided cells, on the device; trace.
        const uint32_t levels = settings_.threshold >= 3.0f ? 0 : settings_.depth;
        for (uint32_t level = 0; level < levels; ++level) {
            const uint32_t cells = gpu::adaptive_cells_count(level & 1); // this level's list
            barrier(cmd);
            vkCmdFillBuffer(cmd, list_.handle(), 0, 4, 0);
            vkCmdFillBuffer(cmd, list_.handle(), 4 * cells, 4, 0);
            barrier(cmd);
            p.mode = gpu::ADAPTIVE_DECIDE;
            p.level = level;
            if (level == 0) {
                dispatch(cmd, p, p.cells_x * p.band_rows);
            } else {
                p.first = 0;
                p.count = UINT32_MAX; // the kernel reads the count from the list
                pipeline(p.mode).dispatch_indirect(
                    cmd, &p, list_, 4 * (gpu::adaptive_cells_count((level - 1) & 1) + 1));
            }
            barrier(cmd);
            p.mode = gpu::ADAPTIVE_ARGS;
            dispatch(cmd, p, 1);
            barrier(cmd);
            p.mode = gpu::ADAPTIVE_TRACE_LIST;
            p.first = 0;
            p.count = UINT32_MAX;
            pipeline(p.mode).dispatch_indirect(cmd, &p, list_, 4);
        }
        // The pixel rows this band's cells reach: a shifted cell row r covers parts of pixel
        // rows r - 1 and r.
        barrier(cmd);
        p.mode = gpu::ADAPTIVE_RESOLVE;
        uint32_t y0 = r0 == 0 ? 0 : r0 - 1;
        uint32_t y1 = std::min(height_, r0 + p.band_rows);
        p.pixel_row0 = y0;
        if (y1 > y0) dispatch(cmd, p, width_ * (y1 - y0));
        if (r0 + p.band_rows >= c1) { // the last band: the pass is complete
            barrier(cmd);
            p.mode = gpu::ADAPTIVE_COMMIT;
            dispatch(cmd, p, width_ * height_);
        }
        barrier(cmd);
        timer_.end(cmd);
        st.seconds += timer_.submit_and_wait(cmd);
        uint32_t c[gpu::STAT_COUNT];
        stats.download(c, sizeof(c));
        st.primary_rays += c[gpu::STAT_PRIMARY_RAYS];
        st.total_rays += c[gpu::STAT_TOTAL_RAYS];
        st.cut_samples += c[gpu::STAT_SAMPLES_CUT];
        previous_rows = p.band_rows;
    }
    return st;
}

} // namespace drt
