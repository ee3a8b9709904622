// features.cpp — scene_features(): a bit for each kind of thing the scene contains, judged from
// the flattened arrays themselves (what the kernel will actually read), and for the lens and
// the shutter from the per-render constants.
#include "render/features.h"

#include <cstdlib>

namespace drt {

// Bits 8 and 9 belong to the environment map (another branch); they are never set here.
const std::array<const char*, gpu::FEATURE_COUNT> FEATURE_NAMES = {
    "spheres", "area-lights", "punctual-lights", "metal",    "glass",       "thin-lens",
    "motion",  "shading-normals", "env-map",     "env-light", "textures",    "normal-maps",
    "alpha",   "sphere-lights", "rough-specular", "emission-only", "sphere-list", "spheres-only",
    "split-texels", "triangle-list", "quad-lights", "shadow-pairs", "orthographic"};

bool all_features_forced() {
    const char* all = std::getenv("DRT_ALL_FEATURES");
    return all && *all == '1';
}

uint32_t scene_features(const FlatScene& flat, const gpu::SceneGlobals& globals) {
    // Where the spheres and the images' texels are is the flattened scene's, and the camera's
    // projection is the camera's, whatever is forced.
    const uint32_t listed = (flat.spheres_listed ? gpu::FEATURE_SPHERE_LIST : 0u) |
                            (flat.texel_split > 0 ? gpu::FEATURE_SPLIT_TEXELS : 0u) |
                            (flat.triangles_listed ? gpu::FEATURE_TRIANGLE_LIST : 0u) |
                            (globals.orthographic ? gpu::FEATURE_ORTHOGRAPHIC : 0u);
    if (all_features_forced()) return ALL_FEATURES | listed;
    uint32_t f = 0;
    // Glass and metal only when a primitive uses them: an unused material costs nothing.
    auto uses = [&](uint32_t material) {
        const gpu::Material& m = flat.materials[material];
        if (m.transmission > 0.0f) f |= gpu::FEATURE_GLASS;
        if (m.transmission < 1.0f && m.metallic > 0.0f) f |= gpu::FEATURE_METAL;
        // The factor bounds the roughness a metallic-roughness texture can give (it multiplies).
        if ((m.transmission > 0.0f || m.metallic > 0.0f) && m.roughness > 0.0f)
            f |= gpu::FEATURE_ROUGH_SPECULAR;
    };
    // Textures, normal maps and alpha tests where a triangle's material has them (drt's spheres
    // have no texture coordinates: their textures are ignored; their alpha below).
    const bool attributes = !flat.uvs.empty() && !flat.material_textures.empty();
    for (size_t i = 0; i < flat.triangles.size(); ++i) {
        const uint32_t material = flat.triangles[i].material;
        uses(material);
        const gpu::Material& m = flat.materials[material];
        if (m.flags & (gpu::MATERIAL_ALPHA_MASK | gpu::MATERIAL_ALPHA_BLEND)) f |= gpu::FEATURE_ALPHA;
        if (!attributes) continue;
        const gpu::MaterialTextures& t = flat.material_textures[material];
        if (t.normal.texture != gpu::NONE) f |= gpu::FEATURE_NORMAL_MAPS;
        const gpu::TriangleCorners& c = flat.colors[i];
        const glm::vec4 white(1.0f);
        if (t.base_color.texture != gpu::NONE || t.metallic_roughness.texture != gpu::NONE ||
            t.emissive.texture != gpu::NONE || c.c0 != white || c.c1 != white || c.c2 != white)
            f |= gpu::FEATURE_TEXTURES;
    }
    for (const gpu::Sphere& s : flat.spheres) {
        uses(s.material);
        // A BLEND sphere's coin at each crossing (bvh.glsl); MASK spheres below their cutoff are
        // not loaded, and the rest are opaque.
        if (flat.materials[s.material].flags & gpu::MATERIAL_ALPHA_BLEND) f |= gpu::FEATURE_ALPHA;
    }
    if (!flat.spheres.empty()) f |= gpu::FEATURE_SPHERES;
    if (!flat.spheres.empty() && flat.triangles.empty()) f |= gpu::FEATURE_SPHERES_ONLY;
    if (!flat.lights.empty()) f |= gpu::FEATURE_AREA_LIGHTS;
    for (const gpu::AreaLight& l : flat.lights)
        f |= l.kind == gpu::LIGHT_SPHERE ? gpu::FEATURE_SPHERE_LIGHTS
             : l.kind == gpu::LIGHT_QUAD ? gpu::FEATURE_QUAD_LIGHTS
                                         : 0u;
    if (!flat.punctual.empty()) f |= gpu::FEATURE_PUNCTUAL_LIGHTS;
    if (!flat.normals.empty()) f |= gpu::FEATURE_SHADING_NORMALS;
    if (globals.aperture_radius > 0.0f) f |= gpu::FEATURE_THIN_LENS;
    if (globals.max_bounces == 0) f |= gpu::FEATURE_EMISSION_ONLY;
    if (!flat.tracks.empty() && globals.shutter_close > globals.shutter_open)
        f |= gpu::FEATURE_MOTION;
    // A map is a light (NEE + MIS). A uniform background is one where flatten() says so
    // (--sample-background; auto: where it is the scene's only light). The best density for it
    // at a diffuse vertex is cos / pi, which BSDF sampling already draws, so its light sample
    // duplicates the BSDF's: one more ray a vertex for less variance a sample (tools/race's
    // dof scene, lit by a sky alone: relMSE 0.70x for 1.65x the render time, 0.85x the
    // efficiency), which is what lowers the error at equal samples to below Mitsuba 3's, as it
    // samples a constant emitter the same way. Beside other lights, the sky is a small part
    // of the light and the extra ray a loss. Both are unbiased.
    if (!flat.env_texels.empty()) f |= gpu::FEATURE_ENV_MAP | gpu::FEATURE_ENV_LIGHT;
    if (flat.background_light) f |= gpu::FEATURE_ENV_LIGHT;
    // No tree, and one light to sample at a vertex (the area lights or the environment, no
    // punctual light): the shadow ray waits for the path's next ray, and the two read each
    // listed primitive once (shaders/integrate.glsl, PAIR_SHADOWS; the kernel also needs
    // --light-samples 1). DRT_SHADOW_PAIRS=0 traces each shadow ray at once instead, the same
    // image bit for bit (Validation.PairedShadowRaysRenderTheSameBits).
    const bool no_tree = flat.triangles_listed || (flat.spheres_listed && flat.triangles.empty());
    const bool area = (f & gpu::FEATURE_AREA_LIGHTS) != 0, sky = (f & gpu::FEATURE_ENV_LIGHT) != 0;
    const char* pairs = std::getenv("DRT_SHADOW_PAIRS");
    if (no_tree && area != sky && flat.punctual.empty() && !(pairs && *pairs == '0'))
        f |= gpu::FEATURE_SHADOW_PAIRS;
    return f | listed;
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
