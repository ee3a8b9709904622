// cli.cpp — what each command does, from options to files: load, flatten, render, write (a
// partial for a piece of a render, a checkpoint when interrupted); merge is app/merge.cpp.
#include "app/cli.h"

#include "app/identity.h"
#include "app/interrupt.h"
#include "app/merge.h"
#include "app/setup.h"
#include "app/stats.h"
#include "image/image_io.h"
#include "image/partial.h"
#include "render/features.h"
#include "render/renderer.h"
#include "viewer/viewer.h"
#include "vk/context.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>
#include <unistd.h>

namespace drt {

// Before anything is loaded or rendered: an output that cannot be written is refused at once.
static void check_writable(const std::string& path) {
    namespace fs = std::filesystem;
    fs::path dir = fs::path(path).parent_path();
    if (!dir.empty() && !fs::is_directory(dir))
        throw Error("cannot write " + path + ": no directory " + dir.string());
    if (fs::is_directory(path)) throw Error("cannot write " + path + ": it is a directory");
}

using Clock = std::chrono::steady_clock;
static double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// --resume: the partial must be a piece of this very render (same scene bytes, options,
// camera, range and region); its film becomes the accumulation.
static PartialInfo resume(const std::string& path, const PartialInfo& want, Renderer& renderer) {
    Partial p = read_partial(path);
    const auto have = render_fields(p.info), ours = render_fields(want);
    for (size_t k = 0; k < have.size(); ++k)
        if (have[k].second != ours[k].second)
            throw Error(path + " is a piece of another render: its " + have[k].first + " is '" +
                        have[k].second + "', this render's '" + ours[k].second +
                        "' (--resume continues a render with the options it was started with)");
    if (p.info.range != want.range || p.info.region != want.region)
        throw Error(path + " holds samples " + p.info.range.str() + " of region " +
                    p.info.region.str() + "; this render is for samples " + want.range.str() +
                    " of region " + want.region.str());
    if (p.info.device != want.device || p.info.version != want.version)
        std::fprintf(stderr,
                     "drt: warning: %s was rendered by drt %s on %s; continuing with drt %s on "
                     "%s, the result may differ from an uninterrupted render by rounding\n",
                     path.c_str(), p.info.version.c_str(), p.info.device.c_str(),
                     want.version.c_str(), want.device.c_str());
    renderer.load_film(p.film);
    // Said once, so a log (a Slurm task's) shows that the piece continued a checkpoint.
    std::fprintf(stderr, "drt: resuming %s: %u of %u samples per pixel done\n", path.c_str(),
                 renderer.samples_done() - p.info.range.begin, p.info.range.size());
    return p.info;
}

int run_render(const Options& o) {
    const auto t0 = Clock::now();
    catch_interrupts();
    check_writable(o.out);
    if (!o.png.empty()) check_writable(o.png);
    if (!o.stats.empty()) check_writable(o.stats);
    const bool piece = o.sample_range || o.region; // --out is a partial
    const std::string checkpoint = o.checkpoint ? checkpoint_path(o.out) : "";
    RenderStats st;

    auto t = Clock::now();
    Scene scene = load_scene(o);
    const bool identified = piece || o.checkpoint || !o.resume.empty();
    const std::string hash = identified ? content_hash(o) : "";
    st.seconds_load = since(t);
    const RenderSettings settings = render_settings(o, scene);
    t = Clock::now();
    vk::Context ctx(vk::ContextOptions{o.device, o.validate, {}, {}});
    st.seconds_device = since(t);
    t = Clock::now();
    FlatScene flat = flatten(scene);
    st.seconds_bvh = since(t);
    t = Clock::now();
    std::unique_ptr<Renderer> made = make_renderer(ctx, scene, flat, settings);
    Renderer& renderer = *made;
    st.seconds_pipelines = since(t);

    const uint32_t end = o.sample_range ? o.sample_range->end : o.spp;
    PartialInfo info = identify_render(o.scene, hash, o.camera, settings, renderer.globals(), end,
                                       device_description(ctx));
    // Work recorded by the partial resumed, so the pieces' totals stay whole.
    double seconds_before = 0.0;
    uint64_t primary_before = 0, rays_before = 0;
    if (!o.resume.empty()) {
        PartialInfo before = resume(o.resume, info, renderer);
        seconds_before = before.seconds_render;
        primary_before = before.primary_rays;
        rays_before = before.rays_total;
    }
    auto film_of = [&] {
        Partial p{info, renderer.film()};
        p.info.seconds_render = seconds_before + renderer.device_seconds();
        p.info.primary_rays = primary_before + renderer.primary_rays();
        p.info.rays_total = rays_before + renderer.total_rays();
        return p;
    };

    // Progress on stderr, once the render has run a second, where stderr is a terminal (a line
    // redrawn with \r means nothing in a log; scripts and tests read one line per message).
    const bool terminal = isatty(STDERR_FILENO);
    bool shown = false;
    auto last_checkpoint = Clock::now();
    t = Clock::now();
    if (!interrupted() && renderer.samples_done() < end)
        renderer.render(
            end - renderer.samples_done(),
            [&](const Progress& p) {
                if (!terminal || (p.seconds < 1.0 && !shown)) return;
                shown = true;
                double rate = p.samples_done / p.seconds;
                double eta = (p.samples_total - p.samples_done) / std::max(rate, 1e-9);
                std::fprintf(stderr, "\rdrt: %u/%u spp  %.2f spp/s  ETA %.0f s   ", p.samples_done,
                             p.samples_total, rate, eta);
            },
            [&] {
                if (interrupted()) return true;
                // Every --checkpoint seconds (0: on a signal only), between passes.
                if (o.checkpoint && *o.checkpoint > 0.0 &&
                    since(last_checkpoint) >= *o.checkpoint && renderer.samples_done() < end) {
                    write_partial(checkpoint, film_of());
                    last_checkpoint = Clock::now();
                }
                return false;
            },
            // Checkpoints fall between passes, so no pass runs much longer than their interval.
            o.checkpoint && *o.checkpoint > 0.0 ? std::min(PASS_TARGET_SECONDS, *o.checkpoint)
                                                : PASS_TARGET_SECONDS);
    st.seconds_passes = since(t);
    if (shown) std::fprintf(stderr, "\n");

    if (renderer.samples_done() < end) { // stopped by SIGINT or SIGTERM
        const int signal = interrupted();
        const uint32_t done = renderer.samples_done() - settings.first_sample;
        const uint32_t total = end - settings.first_sample;
        if (!checkpoint.empty()) {
            write_partial(checkpoint, film_of());
            std::fprintf(stderr,
                         "drt: interrupted by %s after %u of %u samples per pixel; the render so "
                         "far is in %s (continue it with --resume %s)\n",
                         signal_name(signal), done, total, checkpoint.c_str(), checkpoint.c_str());
        } else {
            std::fprintf(stderr,
                         "drt: interrupted by %s after %u of %u samples per pixel; nothing "
                         "written (--checkpoint SECONDS keeps the render so far)\n",
                         signal_name(signal), done, total);
        }
        return 128 + signal;
    }

    t = Clock::now();
    const Region& region = renderer.region();
    Partial result = film_of();
    Image image{region.width(), region.height(), mean_image(result.film)};
    if (piece)
        write_partial(o.out, result);
    else
        write_exr(o.out, image);
    if (!o.png.empty()) write_png(o.png, image, o.exposure);
    st.seconds_write = since(t);
    // The checkpoint is superseded by the finished output.
    if (!checkpoint.empty()) {
        std::error_code ec;
        std::filesystem::remove(checkpoint, ec);
    }
    if (!o.stats.empty()) {
        st.width = settings.width;
        st.height = settings.height;
        st.spp = renderer.samples_done();
        st.sampler = sampler_name(o.sampler);
        st.seconds_render = renderer.device_seconds();
        st.primary_rays = renderer.primary_rays();
        st.rays_total = renderer.total_rays();
        st.device = ctx.device_name();
        st.seconds_total = since(t0);
        write_stats(o.stats, st);
    }
    return 0;
}

// Each texture a material uses: its image's size and the materials' slots that use it; and,
// once, that occlusion textures are not used (the path tracer traces occlusion itself).
static void print_textures(const Scene& scene, const FlatScene& flat) {
    std::vector<std::string> users(scene.textures.size());
    for (const Material& m : scene.materials) {
        const std::string name = m.name.empty() ? "(unnamed)" : m.name;
        const std::pair<const TextureSlot*, const char*> slots[] = {
            {&m.base_color_texture, "baseColor"},
            {&m.metallic_roughness_texture, "metallicRoughness"},
            {&m.emissive_texture, "emissive"},
            {&m.normal_texture, "normal"}};
        for (const auto& [slot, what] : slots)
            if (slot->used()) users[slot->texture] += " " + name + "." + what;
    }
    size_t used = 0;
    for (const std::string& u : users) used += !u.empty();
    std::printf("textures     %zu used, %zu texels (%zu KiB)\n", used, flat.texels.size(),
                flat.texels.size() * 4 / 1024);
    for (size_t i = 0; i < scene.textures.size(); ++i) {
        if (users[i].empty()) continue;
        const Texture& t = scene.textures[i];
        const Image8& im = scene.images[t.image];
        auto wrap = [](int w) {
            return w == WRAP_CLAMP ? "clamp" : w == WRAP_MIRROR ? "mirror" : "repeat";
        };
        std::printf("  texture %zu  %s %u x %u, %s, wrap %s/%s, used by%s\n", i, im.name.c_str(),
                    im.width, im.height, t.nearest ? "nearest" : "bilinear", wrap(t.wrap_s),
                    wrap(t.wrap_t), users[i].c_str());
    }
    if (scene.occlusion_textures)
        std::printf("  occlusionTexture not used: the path tracer traces occlusion itself\n");
}

int run_info(const Options& o) {
    Scene scene = load_scene(o);
    FlatScene flat = flatten(scene);
    const RenderSettings settings = render_settings(o, scene);
    const uint32_t features = scene_features(flat, make_globals(scene, flat, settings));
    const Camera& c = scene.camera;
    std::printf("scene        %s\n", o.scene.c_str());
    // The size drt render would use with these options (tools/farm cuts rows from it).
    std::printf("image        %u x %u\n", settings.width, settings.height);
    std::printf("triangles    %zu\n", scene.triangles.size());
    std::printf("spheres      %zu\n", scene.spheres.size());
    std::printf("materials    %zu (including drt's default)\n", scene.materials.size());
    size_t quads = 0;
    for (const gpu::AreaLight& l : flat.lights) quads += l.kind == gpu::LIGHT_QUAD;
    std::printf("area lights  %zu", flat.lights.size());
    if (quads > 0) std::printf(" (quads: %zu, each two triangles sampled as one)", quads);
    std::printf("\n");
    std::printf("punctual     %zu\n", scene.punctual_lights.size());
    std::printf("cameras      %zu", scene.camera_names.size());
    for (const auto& n : scene.camera_names)
        std::printf(" [%s]", n.c_str());
    std::printf("\n");
    char projection[64];
    if (c.ymag > 0.0f)
        std::snprintf(projection, sizeof projection, "orthographic ymag %g", c.ymag);
    else
        std::snprintf(projection, sizeof projection, "yfov %g rad", c.yfov);
    std::printf("camera       %s at (%g, %g, %g) %s aspect %g aperture %g focus %g "
                "shutter [%g, %g]\n",
                scene.default_camera ? "default (frames the bounds)"
                                     : (c.node_name + "/" + c.camera_name).c_str(),
                c.position.x, c.position.y, c.position.z, projection, c.aspect,
                c.aperture_radius, c.focus_distance, c.shutter_open, c.shutter_close);
    std::printf("background   (%g, %g, %g)\n", scene.background.x, scene.background.y,
                scene.background.z);
    if (scene.environment.width > 0)
        std::printf("environment  %u x %u map, turned %g degrees about +Y\n",
                    scene.environment.width, scene.environment.height,
                    scene.environment.rotation * 180.0 / M_PI);
    std::printf("animations   %u moving %u nodes\n", scene.animation_count, scene.animated_nodes);
    std::printf("bounds       (%g, %g, %g) - (%g, %g, %g)\n", scene.bounds_lo.x,
                scene.bounds_lo.y, scene.bounds_lo.z, scene.bounds_hi.x, scene.bounds_hi.y,
                scene.bounds_hi.z);
    print_textures(scene, flat);
    std::printf("features     %s\n", feature_list(features).c_str());
    // The spheres diffuse bounces aim at (--guide; render/guiding.h), by their index among the
    // scene's spheres.
    std::printf("guided to    ");
    if (flat.guide_spheres.empty()) std::printf("none");
    for (size_t i = 0; i < flat.guide_spheres.size(); ++i)
        std::printf("%ssphere %u", i ? ", " : "", flat.guide_spheres[i]);
    std::printf("\n");
    std::printf("bvh          %zu nodes, depth %u, SAH cost %.3f, built in %.3f s\n",
                flat.nodes.size(), flat.bvh.depth, flat.bvh.sah_cost, flat.bvh.build_seconds);
    return 0;
}

// lavapipe runs LP_NUM_THREADS threads (one per core by default) and keeps only ~170% of two
// cores busy with them; three threads a core measured ~20% faster on this 2-core machine
// (1.45 against 1.85 Mrays/s primary on tools/bench's 128k scene). Set before any Vulkan
// driver loads; a user's own LP_NUM_THREADS wins.
static void default_lavapipe_threads() {
    if (std::getenv("LP_NUM_THREADS")) return;
    unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    setenv("LP_NUM_THREADS", std::to_string(std::min(3 * cores, 32u)).c_str(), 0);
}

int run_cli(int argc, char** argv) {
    default_lavapipe_threads();
    try {
        Options o = parse_options(argc, argv);
        if (o.command == "help") {
            std::printf("%s", usage().c_str());
            return 0;
        }
        int rc = 0;
        if (o.command == "render")
            rc = run_render(o);
        else if (o.command == "merge")
            rc = run_merge(o);
        else if (o.command == "info")
            rc = run_info(o);
        else
            rc = run_view(o);
        if (vk::Context::validation_messages() > 0) {
            std::fprintf(stderr, "drt: error: %d Vulkan validation message(s)\n",
                         vk::Context::validation_messages());
            return 3;
        }
        return rc;
    } catch (const Error& e) {
        std::fprintf(stderr, "drt: error: %s\n", e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "drt: error: out of memory (scene too large?)\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "drt: error: %s\n", e.what());
        return 1;
    }
}

} // namespace drt
