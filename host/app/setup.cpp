// setup.cpp — options to scene and settings (app/setup.h).
#include "app/setup.h"

#include "error.h"
#include "scene/gltf.h"

#include <cstdio>

namespace drt {

Scene load_scene(const Options& o) {
    Scene scene = load_gltf(o.scene, LoadOptions{o.camera});
    if (!scene.warnings.empty()) {
        std::string line;
        for (const auto& w : scene.warnings) {
            if (!line.empty()) line += "; ";
            line += w;
        }
        std::fprintf(stderr, "drt: warning: %s\n", line.c_str());
    }
    return scene;
}

RenderSettings render_settings(const Options& o, const Scene& scene) {
    RenderSettings s;
    resolve_size(o, scene.camera.aspect, s.width, s.height);
    s.spp = o.spp;
    s.sampler = o.sampler;
    s.max_bounces = o.max_bounces;
    s.seed = o.seed;
    s.light_samples = o.light_samples;
    s.adaptive = AdaptiveSettings{o.adaptive_threshold, o.adaptive_depth};
    if (o.sample_range) s.first_sample = o.sample_range->begin;
    if (o.region) {
        const Region& r = *o.region;
        if (r.x1 > s.width || r.y1 > s.height)
            throw Error("--region " + r.str() + " is not within the " + std::to_string(s.width) +
                        " x " + std::to_string(s.height) + " frame (X1 <= width, Y1 <= height)");
        s.region = r;
    }
    return s;
}

} // namespace drt
