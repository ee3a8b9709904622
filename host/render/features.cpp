// features.cpp — scene_features(): a bit for each kind of thing the scene contains, judged from
// the flattened arrays themselves (what the kernel will actually read), and for the lens and
// the shutter from the per-render constants.
#include "render/features.h"

#include <cstdlib>

namespace drt {

const std::array<const char*, gpu::FEATURE_COUNT> FEATURE_NAMES = {
    "spheres", "area-lights", "punctual-lights", "metal",
    "glass",   "thin-lens",   "motion",          "shading-normals",
    "env-map", "env-light"};

uint32_t scene_features(const FlatScene& flat, const gpu::SceneGlobals& globals) {
    const char* all = std::getenv("DRT_ALL_FEATURES");
    if (all && *all == '1') return (1u << gpu::FEATURE_COUNT) - 1u;
    uint32_t f = 0;
    // Glass and metal only when a primitive uses them: an unused material costs nothing.
    auto uses = [&](uint32_t material) {
        const gpu::Material& m = flat.materials[material];
        if (m.transmission > 0.0f) f |= gpu::FEATURE_GLASS;
        if (m.transmission < 1.0f && m.metallic > 0.0f) f |= gpu::FEATURE_METAL;
    };
    for (const gpu::Triangle& t : flat.triangles) uses(t.material);
    for (const gpu::Sphere& s : flat.spheres) uses(s.material);
    if (!flat.spheres.empty()) f |= gpu::FEATURE_SPHERES;
    if (!flat.lights.empty()) f |= gpu::FEATURE_AREA_LIGHTS;
    if (!flat.punctual.empty()) f |= gpu::FEATURE_PUNCTUAL_LIGHTS;
    if (!flat.normals.empty()) f |= gpu::FEATURE_SHADING_NORMALS;
    if (globals.aperture_radius > 0.0f) f |= gpu::FEATURE_THIN_LENS;
    if (!flat.tracks.empty() && globals.shutter_close > globals.shutter_open)
        f |= gpu::FEATURE_MOTION;
    // The environment is a light (NEE + MIS) wherever it emits at all: a map, or a uniform
    // background that is not black. A black one keeps the miss branch of before.
    const glm::vec3 bg(globals.background);
    if (!flat.env_texels.empty()) f |= gpu::FEATURE_ENV_MAP | gpu::FEATURE_ENV_LIGHT;
    else if (bg.x > 0.0f || bg.y > 0.0f || bg.z > 0.0f) f |= gpu::FEATURE_ENV_LIGHT;
    return f;
}

std::string feature_list(uint32_t features) {
    std::string s;
    for (uint32_t i = 0; i < gpu::FEATURE_COUNT; ++i)
        if (features & (1u << i)) {
            if (!s.empty()) s += ' ';
            s += FEATURE_NAMES[i];
        }
    return s.empty() ? "none (diffuse triangles)" : s;
}

} // namespace drt
