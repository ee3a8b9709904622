// setup.cpp — options to scene and settings (app/setup.h).
#include "app/setup.h"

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
    return s;
}

} // namespace drt
