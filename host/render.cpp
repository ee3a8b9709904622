// render.cpp — flattening the scene for the GPU, the light table, and the render loop:
// a pass adds k samples per pixel as one dispatch per tile, all in one submit; k adapts so a
// pass takes about PASS_TARGET_SECONDS, bounding the work of every submit (a GPU watchdog
// never sees a long one) while keeping lavapipe's threads busy.
#include "render.h"

#include "render_spv.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>

namespace drt {

// Tile of one dispatch: 256 x 256 pixels = 1024 workgroups of 8 x 8, enough to fill a GPU's
// or lavapipe's threads, small enough that a dispatch of a few samples stays short.
constexpr uint32_t TILE = 256;
// Wall time a pass aims at: short enough for progress reports and watchdogs.
constexpr double PASS_TARGET_SECONDS = 0.5;
// Mesa's llvmpipe (lavapipe) ends every loop of a shader invocation once all its loops
// together have run LP_MAX_TGSI_LOOP_ITERATIONS = 65535 times (gallivm/lp_bld_limits.h:
// "shared between every loop"), so a kernel looping over many samples would silently drop the
// later ones. The kernel therefore counts its loop iterations, stops before the budget runs
// out and reports the pixels it left behind (STAT_PIXELS_BEHIND); the pass then dispatches
// again, and each pixel resumes at its own sample count. The largest count seen is kept, so a
// single over-long path is noticed too (STAT_LOOP_ITERATIONS).
constexpr uint32_t LAVAPIPE_LOOP_LIMIT = 65535;

static float luminance(const glm::vec3& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

FlatScene flatten(const Scene& scene, const BvhOptions& bvh_options) {
    FlatScene f;
    const uint32_t nt = static_cast<uint32_t>(scene.triangles.size());

    f.materials.reserve(scene.materials.size());
    for (const Material& m : scene.materials) {
        gpu::Material g{};
        g.base_color = glm::vec4(m.base_color, 1.0f);
        g.emission = glm::vec4(m.emission, 0.0f);
        g.metallic = m.metallic;
        g.roughness = m.roughness;
        g.transmission = m.transmission;
        g.ior = m.ior;
        g.flags = m.double_sided ? gpu::MATERIAL_DOUBLE_SIDED : 0u;
        f.materials.push_back(g);
    }

    // Motion: each track's keys, as rows of the relative matrices.
    const bool moving_shutter = scene.camera.shutter_close > scene.camera.shutter_open;
    for (const MotionTrack& t : scene.motions) {
        f.tracks.push_back({static_cast<uint32_t>(f.keys.size()),
                            static_cast<uint32_t>(t.times.size()), 0, 0});
        for (size_t k = 0; k < t.times.size(); ++k) {
            const glm::mat4& m = t.relative[k];
            gpu::MotionKey key{};
            key.row0 = glm::vec4(m[0][0], m[1][0], m[2][0], m[3][0]);
            key.row1 = glm::vec4(m[0][1], m[1][1], m[2][1], m[3][1]);
            key.row2 = glm::vec4(m[0][2], m[1][2], m[2][2], m[3][2]);
            key.time = t.times[k];
            f.keys.push_back(key);
        }
    }
    if (moving_shutter && !scene.motions.empty()) f.features |= gpu::FEATURE_MOTION;
    auto track = [&](uint32_t motion) {
        return (f.features & gpu::FEATURE_MOTION) && motion != STATIC ? motion : gpu::NONE;
    };

    // Bounds of every primitive, triangles first then spheres: primitive id order. A moving
    // primitive's box encloses its whole motion: between keys each point moves on a straight
    // line (the matrices are interpolated linearly), so the keys' boxes bound it exactly.
    std::vector<Aabb> bounds(nt + scene.spheres.size());
    for (uint32_t i = 0; i < nt; ++i) {
        const Triangle& t = scene.triangles[i];
        if (track(t.motion) == gpu::NONE) {
            for (const auto& p : t.p) bounds[i].grow(p);
            continue;
        }
        for (const glm::mat4& m : scene.motions[t.motion].relative)
            for (const auto& p : t.p) bounds[i].grow(glm::vec3(m * glm::vec4(p, 1.0f)));
    }
    for (size_t i = 0; i < scene.spheres.size(); ++i) {
        const Sphere& s = scene.spheres[i];
        if (track(s.motion) == gpu::NONE) {
            bounds[nt + i].grow(s.center - glm::vec3(s.radius));
            bounds[nt + i].grow(s.center + glm::vec3(s.radius));
            continue;
        }
        // The radius grows at most by the matrix's largest singular value, which its Frobenius
        // norm bounds (loosely, by sqrt(3) for a uniform scale: safe, and only moving spheres).
        for (const glm::mat4& m : scene.motions[s.motion].relative) {
            glm::mat3 a(m);
            float scale = std::sqrt(glm::dot(a[0], a[0]) + glm::dot(a[1], a[1]) +
                                    glm::dot(a[2], a[2]));
            glm::vec3 c(m * glm::vec4(s.center, 1.0f));
            bounds[nt + i].grow(c - glm::vec3(s.radius * scale));
            bounds[nt + i].grow(c + glm::vec3(s.radius * scale));
        }
    }
    f.bvh = build_bvh(bounds, bvh_options);
    // Traversal packs a node's first child or primitive into 32 - NODE_REF_COUNT_BITS bits.
    if (f.bvh.nodes.size() >= (size_t(1) << (32 - gpu::NODE_REF_COUNT_BITS)))
        throw Error("too large: " + std::to_string(f.bvh.nodes.size()) +
                    " BVH nodes, drt's traversal addresses 2^27");
    f.nodes = std::move(f.bvh.nodes);
    f.prim_index = std::move(f.bvh.prim_index);

    // Emitters and their power, which decides how often next-event estimation picks them.
    std::vector<float> power;
    auto used = [&](uint32_t material) {
        const Material& m = scene.materials[material];
        if (m.transmission > 0.0f) f.features |= gpu::FEATURE_GLASS;
        if (m.transmission < 1.0f && m.metallic > 0.0f) f.features |= gpu::FEATURE_METAL;
    };
    f.triangles.resize(nt);
    f.normals.resize(nt);
    for (uint32_t i = 0; i < nt; ++i) {
        const Triangle& t = scene.triangles[i];
        gpu::Triangle& g = f.triangles[i];
        g.p0 = t.p[0];
        g.p1 = t.p[1];
        g.p2 = t.p[2];
        g.material = t.material;
        g.light = gpu::NONE;
        g.motion = track(t.motion);
        for (int k = 0; k < 3; ++k) (&f.normals[i].n0)[k] = glm::vec4(t.n[k], 0.0f);
        if (t.has_normals) f.features |= gpu::FEATURE_SHADING_NORMALS;
        used(t.material);
        const Material& m = scene.materials[t.material];
        float area = 0.5f * glm::length(glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]));
        float p = luminance(m.emission) * area * float(M_PI) * (m.double_sided ? 2.0f : 1.0f);
        if (m.emits() && p > 0.0f && std::isfinite(p)) {
            g.light = static_cast<uint32_t>(f.lights.size());
            f.lights.push_back({gpu::LIGHT_TRIANGLE, i, 0.0f, 0.0f});
            power.push_back(p);
        }
    }
    for (uint32_t i = 0; i < scene.spheres.size(); ++i) {
        const Sphere& s = scene.spheres[i];
        gpu::Sphere g{};
        g.center = s.center;
        g.radius = s.radius;
        g.material = s.material;
        g.light = gpu::NONE;
        g.motion = track(s.motion);
        used(s.material);
        const Material& m = scene.materials[s.material];
        float p = luminance(m.emission) * 4.0f * float(M_PI) * s.radius * s.radius * float(M_PI);
        if (m.emits() && p > 0.0f && std::isfinite(p)) {
            g.light = static_cast<uint32_t>(f.lights.size());
            f.lights.push_back({gpu::LIGHT_SPHERE, i, 0.0f, 0.0f});
            power.push_back(p);
        }
        f.spheres.push_back(g);
    }
    if (!f.spheres.empty()) f.features |= gpu::FEATURE_SPHERES;
    if (!f.lights.empty()) {
        f.features |= gpu::FEATURE_AREA_LIGHTS;
        double total = std::accumulate(power.begin(), power.end(), 0.0);
        double cdf = 0.0;
        for (size_t i = 0; i < f.lights.size(); ++i) {
            f.lights[i].pick_probability = static_cast<float>(power[i] / total);
            cdf += power[i] / total;
            f.lights[i].cdf = static_cast<float>(cdf);
        }
        f.lights.back().cdf = 1.0f; // u < 1 always lands on a light
    }

    for (const PunctualLight& l : scene.punctual_lights) {
        gpu::PunctualLight g{};
        g.position = l.position;
        g.direction = l.direction;
        g.intensity = l.intensity;
        g.kind = l.kind == PunctualKind::Point  ? gpu::PUNCTUAL_POINT
                 : l.kind == PunctualKind::Spot ? gpu::PUNCTUAL_SPOT
                                                : gpu::PUNCTUAL_DIRECTIONAL;
        g.cos_inner = std::cos(l.inner_cone);
        g.cos_outer = std::cos(l.outer_cone);
        g.motion = track(l.motion);
        f.punctual.push_back(g);
    }
    if (!f.punctual.empty()) f.features |= gpu::FEATURE_PUNCTUAL_LIGHTS;
    if (scene.camera.aperture_radius > 0.0f) f.features |= gpu::FEATURE_THIN_LENS;
    return f;
}

void strata_grid(uint32_t spp, uint32_t& strata_x, uint32_t& strata_y) {
    uint32_t x = static_cast<uint32_t>(std::sqrt(static_cast<double>(spp)));
    while (x > 1 && spp % x != 0) --x;
    strata_x = std::max(1u, x);
    strata_y = std::max(1u, spp / strata_x);
}

gpu::SceneGlobals make_globals(const Scene& scene, const FlatScene& flat,
                               const RenderSettings& settings) {
    gpu::SceneGlobals g{};
    const Camera& c = scene.camera;
    g.camera_position = glm::vec4(c.position, 1.0f);
    g.camera_right = glm::vec4(c.right, 0.0f);
    g.camera_up = glm::vec4(c.up, 0.0f);
    g.camera_forward = glm::vec4(c.forward, 0.0f);
    g.background = glm::vec4(scene.background, 0.0f);
    g.tan_half_fov_y = std::tan(0.5f * c.yfov);
    g.aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
    g.aperture_radius = c.aperture_radius;
    g.focus_distance = c.focus_distance;
    g.shutter_open = c.shutter_open;
    g.shutter_close = c.shutter_close;
    g.width = settings.width;
    g.height = settings.height;
    g.num_triangles = static_cast<uint32_t>(flat.triangles.size());
    g.num_spheres = static_cast<uint32_t>(flat.spheres.size());
    g.num_lights = static_cast<uint32_t>(flat.lights.size());
    g.num_punctual = static_cast<uint32_t>(flat.punctual.size());
    g.max_bounces = settings.max_bounces;
    g.strata = std::max(1u, settings.spp);
    strata_grid(g.strata, g.strata_x, g.strata_y);
    g.seed = settings.seed;
    g.camera_motion = (flat.features & gpu::FEATURE_MOTION) && c.motion != STATIC ? c.motion
                                                                                : gpu::NONE;
    return g;
}

std::vector<uint32_t> render_specialization(const vk::Context& ctx, uint32_t features,
                                            uint32_t sampler, uint32_t light_samples) {
    std::vector<uint32_t> spec(4);
    spec[gpu::SPEC_FEATURES] = features;
    spec[gpu::SPEC_SAMPLER] = sampler;
    spec[gpu::SPEC_LIGHT_SAMPLES] = light_samples;
    spec[gpu::SPEC_LOOP_BUDGETED] = ctx.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
    return spec;
}

std::vector<VkDescriptorType> render_bindings() {
    std::vector<VkDescriptorType> b(gpu::BINDING_COUNT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    b[gpu::BINDING_GLOBALS] = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    b[gpu::BINDING_NODES] = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    b[gpu::BINDING_TRIANGLES] = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    b[gpu::BINDING_SPHERES] = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    b[gpu::BINDING_NORMALS] = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    b[gpu::BINDING_MATERIALS] = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    b[gpu::BINDING_LIGHTS] = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    b[gpu::BINDING_PUNCTUAL] = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    b[gpu::BINDING_MOTION_TRACKS] = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    b[gpu::BINDING_MOTION_KEYS] = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    return b;
}

template <typename T>
static vk::Buffer upload(vk::Context& ctx, const std::vector<T>& data, const char* what,
                         VkBufferUsageFlags usage) {
    vk::Buffer b(ctx, data.size() * sizeof(T), usage, what);
    b.upload(data.data(), data.size() * sizeof(T));
    return b;
}

template <typename T>
static vk::Buffer storage(vk::Context& ctx, const std::vector<T>& data, const char* what) {
    return upload(ctx, data, what, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

// The read-only scene data, as texel buffers of 16-byte texels (layout.h's bindings).
template <typename T>
static vk::Buffer texels(vk::Context& ctx, const std::vector<T>& data, const char* what) {
    static_assert(sizeof(T) % 16 == 0, "a texel buffer holds whole 16-byte texels");
    return upload(ctx, data, what, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
}

std::vector<vk::Buffer> upload_scene(vk::Context& ctx, const FlatScene& flat,
                                     const gpu::SceneGlobals& globals) {
    std::vector<vk::Buffer> b(gpu::BINDING_COUNT);
    b[gpu::BINDING_GLOBALS] = vk::Buffer(ctx, sizeof(globals), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                         "globals");
    b[gpu::BINDING_GLOBALS].upload(&globals, sizeof(globals));
    b[gpu::BINDING_NODES] = texels(ctx, flat.nodes, "BVH nodes");
    b[gpu::BINDING_PRIM_INDEX] = storage(ctx, flat.prim_index, "BVH primitive index");
    b[gpu::BINDING_TRIANGLES] = texels(ctx, flat.triangles, "triangles");
    b[gpu::BINDING_NORMALS] = texels(ctx, flat.normals, "normals");
    b[gpu::BINDING_SPHERES] = texels(ctx, flat.spheres, "spheres");
    b[gpu::BINDING_MATERIALS] = texels(ctx, flat.materials, "materials");
    b[gpu::BINDING_LIGHTS] = texels(ctx, flat.lights, "lights");
    b[gpu::BINDING_PUNCTUAL] = texels(ctx, flat.punctual, "punctual lights");
    b[gpu::BINDING_MOTION_TRACKS] = texels(ctx, flat.tracks, "motion tracks");
    b[gpu::BINDING_MOTION_KEYS] = texels(ctx, flat.keys, "motion keys");
    uint64_t pixels = uint64_t(globals.width) * globals.height;
    b[gpu::BINDING_ACCUM] = vk::Buffer(ctx, pixels * 2 * sizeof(glm::vec4),
                                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "accumulation");
    b[gpu::BINDING_STATS] = vk::Buffer(ctx, gpu::STAT_COUNT * sizeof(uint32_t) * 2,
                                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "statistics");
    return b;
}

Renderer::Renderer(vk::Context& ctx, const FlatScene& flat, const gpu::SceneGlobals& globals,
                   uint32_t sampler, uint32_t light_samples, const AdaptiveSettings& adaptive)
    : ctx_(ctx), globals_(globals), buffers_(upload_scene(ctx, flat, globals)) {
    // DRT_ALL_FEATURES=1 compiles every feature in whatever the scene uses: tools/bench measures
    // what specialising the kernel saves (the code paths stay correct, only slower).
    const char* all = std::getenv("DRT_ALL_FEATURES");
    const uint32_t features = all && *all == '1' ? 0xffu : flat.features;
    if (sampler == gpu::SAMPLER_ADAPTIVE)
        adaptive_ = std::make_unique<AdaptiveSampler>(ctx, buffers_, features, light_samples,
                                                      globals.width, globals.height, adaptive);
    else
        pipeline_ = std::make_unique<vk::ComputePipeline>(
            ctx, std::span<const uint32_t>(render_spv, sizeof(render_spv) / sizeof(uint32_t)),
            render_bindings(), static_cast<uint32_t>(sizeof(gpu::DispatchParams)),
            render_specialization(ctx, features, sampler, light_samples));
    for (uint32_t i = 0; pipeline_ && i < gpu::BINDING_COUNT; ++i)
        pipeline_->bind_buffer(i, buffers_[i]);
    if (ctx.timestamp_period_ns() > 0.0) {
        VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qi.queryCount = 2;
        vk::check(vkCreateQueryPool(ctx.device, &qi, nullptr, &queries_), "vkCreateQueryPool");
    }
    reset();
}

Renderer::~Renderer() {
    if (queries_) vkDestroyQueryPool(ctx_.device, queries_, nullptr);
}

void Renderer::reset() {
    buffers_[gpu::BINDING_ACCUM].fill_zero();
    samples_done_ = 0;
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

void Renderer::adaptive_passes(uint32_t first_pass, uint32_t passes) {
    for (uint32_t i = 0; i < passes; ++i) {
        AdaptiveStats st = adaptive_->pass(first_pass + i, globals_.seed);
        primary_rays_ += st.primary_rays;
        total_rays_ += st.total_rays;
        max_loop_iterations_ = std::max(max_loop_iterations_, st.max_loop_iterations);
        device_seconds_ += st.seconds;
    }
}

void Renderer::pass(uint32_t first_sample, uint32_t samples,
                    std::span<const uint32_t> band_starts, uint32_t band_rows) {
    // Again until no pixel is behind (see LAVAPIPE_LOOP_LIMIT); each round makes progress,
    // since an invocation always finishes at least one sample.
    while (dispatch_round(first_sample, samples, band_starts, band_rows) > 0) {
    }
}

uint32_t Renderer::dispatch_round(uint32_t first_sample, uint32_t samples,
                                  std::span<const uint32_t> band_starts, uint32_t band_rows) {
    VkCommandBuffer cmd = ctx_.begin_commands();
    // The kernel counts rays in 32 bits; a pass stays far below 2^32, so counters restart every
    // pass and the host keeps the 64-bit totals.
    vkCmdFillBuffer(cmd, buffers_[gpu::BINDING_STATS].handle(), 0, VK_WHOLE_SIZE, 0);
    VkMemoryBarrier fill{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    fill.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    fill.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                         0, 1, &fill, 0, nullptr, 0, nullptr);
    if (queries_) {
        vkCmdResetQueryPool(cmd, queries_, 0, 2);
        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 0);
    }
    // One dispatch per tile; tiles touch disjoint pixels, so they need no barrier between them.
    auto rows = [&](uint32_t y, uint32_t tile_rows) {
        for (uint32_t x = 0; x < globals_.width; x += TILE) {
            gpu::DispatchParams p{x, y, first_sample, samples};
            uint32_t w = std::min(TILE, globals_.width - x);
            uint32_t h = std::min(tile_rows, globals_.height - y);
            pipeline_->dispatch(cmd, &p, (w + gpu::WORKGROUP_SIZE_X - 1) / gpu::WORKGROUP_SIZE_X,
                                (h + gpu::WORKGROUP_SIZE_Y - 1) / gpu::WORKGROUP_SIZE_Y);
        }
    };
    if (band_starts.empty())
        for (uint32_t y = 0; y < globals_.height; y += TILE) rows(y, TILE);
    for (uint32_t y : band_starts)
        if (y < globals_.height) rows(y, band_rows);
    vk::compute_barrier(cmd);
    if (queries_) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, 1);
    auto t0 = std::chrono::steady_clock::now();
    ctx_.submit_and_wait(cmd);
    double host = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (queries_) {
        uint64_t ts[2];
        vk::check(vkGetQueryPoolResults(ctx_.device, queries_, 0, 2, sizeof(ts), ts,
                                        sizeof(uint64_t), VK_QUERY_RESULT_64_BIT |
                                                              VK_QUERY_RESULT_WAIT_BIT),
                  "vkGetQueryPoolResults");
        device_seconds_ += double(ts[1] - ts[0]) * ctx_.timestamp_period_ns() * 1e-9;
    } else {
        device_seconds_ += host;
    }
    uint32_t counts[gpu::STAT_COUNT];
    buffers_[gpu::BINDING_STATS].download(counts, sizeof(counts));
    primary_rays_ += counts[gpu::STAT_PRIMARY_RAYS];
    total_rays_ += counts[gpu::STAT_TOTAL_RAYS];
    max_loop_iterations_ = std::max(max_loop_iterations_, counts[gpu::STAT_LOOP_ITERATIONS]);
    if (!loop_warning_ && max_loop_iterations_ >= gpu::LOOP_BUDGET &&
        ctx_.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) {
        loop_warning_ = true;
        std::fprintf(stderr,
                     "drt: warning: one sample ran %u loop iterations, near lavapipe's limit of "
                     "%u per invocation; its paths may be cut short (fewer --max-bounces "
                     "helps)\n",
                     max_loop_iterations_, LAVAPIPE_LOOP_LIMIT);
    }
    return counts[gpu::STAT_PIXELS_BEHIND];
}

void Renderer::render(uint32_t samples, const std::function<void(const Progress&)>& progress) {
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
        // Grow or shrink the batch towards the target pass time (at most doubling a step).
        double per_sample = dt / k;
        uint32_t ideal = per_sample > 0.0
                             ? static_cast<uint32_t>(std::clamp(PASS_TARGET_SECONDS / per_sample,
                                                                1.0, 4096.0))
                             : 4096u;
        batch = std::clamp(ideal, 1u, std::max(1u, 2 * k));
        if (progress)
            progress({done, samples,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                          .count()});
    }
}

std::vector<float> Renderer::image() {
    uint64_t pixels = uint64_t(globals_.width) * globals_.height;
    std::vector<glm::vec4> acc(pixels * 2);
    buffers_[gpu::BINDING_ACCUM].download(acc.data(), acc.size() * sizeof(glm::vec4));
    std::vector<float> rgba(pixels * 4);
    for (uint64_t i = 0; i < pixels; ++i) {
        glm::vec4 s = acc[2 * i];
        float n = s.w > 0.0f ? s.w : 1.0f;
        rgba[4 * i + 0] = s.x / n;
        rgba[4 * i + 1] = s.y / n;
        rgba[4 * i + 2] = s.z / n;
        rgba[4 * i + 3] = 1.0f;
    }
    return rgba;
}


} // namespace drt
