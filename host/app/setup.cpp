// setup.cpp — options to scene and settings (app/setup.h).
#include "app/setup.h"

#include "error.h"
#include "image/image_io.h"
#include "scene/gltf.h"

#include <cmath>
#include <cstdio>

namespace drt {

// Map pixels drt accepts: 2^25, an "8K" map of 8192 x 4096 (512 MiB of texels on the device,
// about three times that on the host while the tables are built).
constexpr uint64_t MAX_ENV_PIXELS = uint64_t(1) << 25;

static bool ends_with(const std::string& s, const std::string& tail) {
    if (s.size() < tail.size()) return false;
    for (size_t i = 0; i < tail.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - tail.size() + i])) != tail[i])
            return false;
    return true;
}

// --env: an OpenEXR or Radiance .hdr equirectangular map, its rgb x intensity.
static EnvironmentMap load_environment_map(const Options& o) {
    Image im;
    if (ends_with(o.env, ".exr")) im = read_exr(o.env);
    else if (ends_with(o.env, ".hdr")) im = read_hdr(o.env);
    else throw Error("--env wants an OpenEXR (.exr) or Radiance (.hdr) file, got '" + o.env + "'");
    if (im.width == 0 || im.height == 0 || uint64_t(im.width) * im.height > MAX_ENV_PIXELS)
        throw Error("--env " + o.env + ": " + std::to_string(im.width) + " x " +
                    std::to_string(im.height) + " pixels, drt takes 1 to 2^25");
    EnvironmentMap map;
    map.width = im.width;
    map.height = im.height;
    map.rotation = o.env_rotate * float(M_PI / 180.0);
    map.radiance.resize(size_t(im.width) * im.height);
    for (size_t k = 0; k < map.radiance.size(); ++k) {
        glm::vec3 c(im.rgba[4 * k], im.rgba[4 * k + 1], im.rgba[4 * k + 2]);
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || c.x < 0.0f ||
            c.y < 0.0f || c.z < 0.0f)
            throw Error("--env " + o.env + ": pixel (" + std::to_string(k % im.width) + ", " +
                        std::to_string(k / im.width) + ") is negative or not finite");
        map.radiance[k] = c * o.env_intensity;
    }
    return map;
}

// Anything that emits: an emissive material on a primitive, a punctual light, a background
// brighter than black.
static bool has_light(const Scene& s) {
    for (const Triangle& t : s.triangles)
        if (s.materials[t.material].emits()) return true;
    for (const Sphere& sp : s.spheres)
        if (s.materials[sp.material].emits()) return true;
    const glm::vec3& b = s.background;
    return !s.punctual_lights.empty() || b.x > 0.0f || b.y > 0.0f || b.z > 0.0f;
}

// The environment options on a loaded scene (docs/conventions.md, "Background"). A scene with
// no light at all, no background of its own and no environment asked for gets a white one of
// radiance 1, so that any glTF asset shows (its authors meant it lit by whatever their viewer
// offers); one that says its background is black stays black, as DESIGN.md has it.
static void apply_environment(const Options& o, Scene& scene) {
    if (o.background) scene.background = glm::vec3((*o.background)[0], (*o.background)[1],
                                                   (*o.background)[2]);
    if (!o.env.empty()) {
        scene.environment = load_environment_map(o);
        scene.background = glm::vec3(0.0f); // the map replaces it
        return;
    }
    if (!o.background && !scene.background_given && !has_light(scene)) {
        scene.background = glm::vec3(1.0f);
        scene.warnings.push_back("the scene has no light: it is lit by a white environment of radiance 1 "
                 "(--background 0,0,0 keeps it black, --background R,G,B or --env MAP "
                 "chooses another)");
    }
    scene.background *= o.env_intensity;
    scene.sample_background = o.sample_background;
}

Scene load_scene(const Options& o) {
    Scene scene = load_gltf(o.scene, LoadOptions{o.camera});
    apply_environment(o, scene);
    scene.guiding = o.guiding;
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
