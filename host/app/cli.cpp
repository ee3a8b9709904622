// cli.cpp — what each command does, from options to files: load, flatten, render, write.
#include "app/cli.h"

#include "app/setup.h"
#include "app/stats.h"
#include "image/image_io.h"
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

static void check_writable(const std::string& path) {
    namespace fs = std::filesystem;
    fs::path dir = fs::path(path).parent_path();
    if (!dir.empty() && !fs::is_directory(dir))
        throw Error("cannot write " + path + ": no directory " + dir.string());
}

int run_render(const Options& o) {
    auto t0 = std::chrono::steady_clock::now();
    check_writable(o.out);
    if (!o.png.empty()) check_writable(o.png);
    if (!o.stats.empty()) check_writable(o.stats);
    Scene scene = load_scene(o);
    const RenderSettings settings = render_settings(o, scene);
    vk::Context ctx(vk::ContextOptions{o.device, o.validate, {}, {}});
    FlatScene flat = flatten(scene);
    std::unique_ptr<Renderer> made = make_renderer(ctx, scene, flat, settings);
    Renderer& renderer = *made;

    // Progress on stderr, once the render has run a second, where stderr is a terminal (a line
    // redrawn with \r means nothing in a log; scripts and tests read one line per message).
    const bool terminal = isatty(STDERR_FILENO);
    bool shown = false;
    renderer.render(o.spp, [&](const Progress& p) {
        if (!terminal || (p.seconds < 1.0 && !shown)) return;
        shown = true;
        double rate = p.samples_done / p.seconds;
        double eta = (p.samples_total - p.samples_done) / std::max(rate, 1e-9);
        std::fprintf(stderr, "\rdrt: %u/%u spp  %.2f spp/s  ETA %.0f s   ", p.samples_done,
                     p.samples_total, rate, eta);
    });
    if (shown) std::fprintf(stderr, "\n");

    Image image{settings.width, settings.height, renderer.image()};
    write_exr(o.out, image);
    if (!o.png.empty()) write_png(o.png, image, o.exposure);
    if (!o.stats.empty()) {
        RenderStats s;
        s.width = settings.width;
        s.height = settings.height;
        s.spp = renderer.samples_done();
        s.sampler = sampler_name(o.sampler);
        s.seconds_render = renderer.device_seconds();
        s.seconds_total =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        s.primary_rays = renderer.primary_rays();
        s.rays_total = renderer.total_rays();
        s.device = ctx.device_name();
        write_stats(o.stats, s);
    }
    return 0;
}

int run_info(const Options& o) {
    Scene scene = load_scene(o);
    FlatScene flat = flatten(scene);
    const uint32_t features =
        scene_features(flat, make_globals(scene, flat, render_settings(o, scene)));
    const Camera& c = scene.camera;
    std::printf("scene        %s\n", o.scene.c_str());
    std::printf("triangles    %zu\n", scene.triangles.size());
    std::printf("spheres      %zu\n", scene.spheres.size());
    std::printf("materials    %zu (including drt's default)\n", scene.materials.size());
    std::printf("area lights  %zu\n", flat.lights.size());
    std::printf("punctual     %zu\n", scene.punctual_lights.size());
    std::printf("cameras      %zu", scene.camera_names.size());
    for (const auto& n : scene.camera_names) std::printf(" [%s]", n.c_str());
    std::printf("\n");
    std::printf("camera       %s at (%g, %g, %g) yfov %g rad aspect %g aperture %g focus %g "
                "shutter [%g, %g]\n",
                scene.default_camera ? "default (frames the bounds)"
                                     : (c.node_name + "/" + c.camera_name).c_str(),
                c.position.x, c.position.y, c.position.z, c.yfov, c.aspect, c.aperture_radius,
                c.focus_distance, c.shutter_open, c.shutter_close);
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
    std::printf("features     %s\n", feature_list(features).c_str());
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
        if (o.command == "render") rc = run_render(o);
        else if (o.command == "info") rc = run_info(o);
        else rc = run_view(o);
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
