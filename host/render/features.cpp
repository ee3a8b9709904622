// features.cpp — scene_features(): a bit for each kind of thing the scene contains, judged from
// the flattened arrays themselves (what the kernel will actually read), and for the lens and
// the shutter from the per-render constants.
#include "render/features.h"

#include <cstdlib>

namespace drt {

// Bits 8 and 9 belong to the environment map (another branch); they are never set here.
const std::array<const char*, gpu::FEATURE_COUNT> FEATURE_NAMES = {
    "spheres", "area-lights", "punctual-lights", "metal",    "glass",       "thin-lens",
    "motion",  "shading-normals", "bit-8",       "bit-9",    "textures",    "normal-maps",
    "alpha"};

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
    for (const gpu::Triangle& t : flat.triangles) {
        uses(t.material);
        // Normal maps and alpha tests only where a triangle's material has them (spheres have
        // no texture coordinates: their textures are ignored).
        const gpu::Material& m = flat.materials[t.material];
        if (m.flags & (gpu::MATERIAL_ALPHA_MASK | gpu::MATERIAL_ALPHA_BLEND)) f |= gpu::FEATURE_ALPHA;
        if (!flat.material_textures.empty() && !flat.attributes.empty() &&
            flat.material_textures[t.material].normal.texture != gpu::NONE)
            f |= gpu::FEATURE_NORMAL_MAPS;
    }
    for (const gpu::Sphere& s : flat.spheres) uses(s.material);
    if (!flat.spheres.empty()) f |= gpu::FEATURE_SPHERES;
    if (!flat.lights.empty()) f |= gpu::FEATURE_AREA_LIGHTS;
    if (!flat.punctual.empty()) f |= gpu::FEATURE_PUNCTUAL_LIGHTS;
    if (!flat.normals.empty()) f |= gpu::FEATURE_SHADING_NORMALS;
    // UVs, vertex colours and the textures they reach: the attributes exist only for that.
    if (!flat.attributes.empty()) f |= gpu::FEATURE_TEXTURES;
    if (globals.aperture_radius > 0.0f) f |= gpu::FEATURE_THIN_LENS;
    if (!flat.tracks.empty() && globals.shutter_close > globals.shutter_open)
        f |= gpu::FEATURE_MOTION;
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
