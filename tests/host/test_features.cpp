// test_features.cpp — scene_features() (host/render/features.cpp), the one place the kernel's
// feature bits are decided: a plain diffuse triangle needs none, and each bit is set by
// exactly the scene content (or lens and shutter) it stands for. The case table must have
// one entry per bit (static_assert), so a new feature cannot be added without its case.
#include "render/features.h"
#include "render/renderer.h"

#include <gtest/gtest.h>
#include <bit>
#include <iterator>

namespace drt {
namespace {

Triangle triangle(uint32_t material) {
    Triangle t;
    t.p[0] = glm::vec3(0, 0, 0), t.p[1] = glm::vec3(1, 0, 0), t.p[2] = glm::vec3(0, 1, 0);
    t.n[0] = t.n[1] = t.n[2] = glm::vec3(0, 0, 1);
    t.material = material;
    return t;
}

// Diffuse triangles, materials [default, diffuse], seen by a pinhole with a closed shutter: one
// more than the list takes (TRIANGLE_LIST_MAX), so that they have a tree.
Scene plain() {
    Scene s;
    s.materials = {Material{}, Material{}};
    s.triangles.assign(gpu::TRIANGLE_LIST_MAX + 1, triangle(1));
    return s;
}

struct Case {
    uint32_t bit;
    void (*add)(Scene&);
};

const Case CASES[] = {
    // Up to SPHERE_LIST_MAX spheres stay out of the BVH (flatten.h); more go in.
    {gpu::FEATURE_SPHERES,
     [](Scene& s) { s.spheres.resize(gpu::SPHERE_LIST_MAX + 1); }},
    // A listed sphere beside more triangles than the list takes: they keep their tree.
    {gpu::FEATURE_SPHERES | gpu::FEATURE_SPHERE_LIST, [](Scene& s) { s.spheres.push_back({}); }},
    // At most TRIANGLE_LIST_MAX triangles and no sphere are listed: no tree (beside a listed
    // sphere too: TexturesOfUnusedMaterialsOrOfSpheresCostNothing).
    {gpu::FEATURE_TRIANGLE_LIST, [](Scene& s) { s.triangles.resize(gpu::TRIANGLE_LIST_MAX); }},
    // No tree and one light to sample: shadow rays go with the paths' rays. Not beside a
    // punctual light or a sky as well (TheShadowPairsNeedOneLightSampleAVertex).
    {gpu::FEATURE_TRIANGLE_LIST | gpu::FEATURE_AREA_LIGHTS | gpu::FEATURE_SHADOW_PAIRS,
     [](Scene& s) {
         s.triangles.resize(gpu::TRIANGLE_LIST_MAX);
         s.materials[1].emission = glm::vec3(1.0f);
     }},
    {gpu::FEATURE_SPHERES | gpu::FEATURE_SPHERE_LIST | gpu::FEATURE_SPHERES_ONLY,
     [](Scene& s) {
         s.triangles.clear();
         s.spheres.push_back(Sphere{});
     }},
    {gpu::FEATURE_AREA_LIGHTS, [](Scene& s) { s.materials[1].emission = glm::vec3(1.0f); }},
    // Two emitting triangles that share an edge, wound alike, of equal area: one quad light.
    {gpu::FEATURE_AREA_LIGHTS | gpu::FEATURE_QUAD_LIGHTS,
     [](Scene& s) {
         s.materials[1].emission = glm::vec3(1.0f);
         s.triangles[1].p[0] = glm::vec3(1, 1, 0);
         s.triangles[1].p[1] = glm::vec3(0, 1, 0);
         s.triangles[1].p[2] = glm::vec3(1, 0, 0);
     }},
    {gpu::FEATURE_PUNCTUAL_LIGHTS, [](Scene& s) { s.punctual_lights.push_back({}); }},
    // Metal and glass as perfect mirror and dielectric; with roughness they need fuzz() too.
    {gpu::FEATURE_METAL,
     [](Scene& s) { s.materials[1].metallic = 0.5f, s.materials[1].roughness = 0.0f; }},
    {gpu::FEATURE_GLASS,
     [](Scene& s) { s.materials[1].transmission = 1.0f, s.materials[1].roughness = 0.0f; }},
    {gpu::FEATURE_GLASS | gpu::FEATURE_ROUGH_SPECULAR,
     [](Scene& s) { s.materials[1].transmission = 1.0f, s.materials[1].roughness = 0.2f; }},
    {gpu::FEATURE_THIN_LENS, [](Scene& s) { s.camera.aperture_radius = 0.1f; }},
    {gpu::FEATURE_ORTHOGRAPHIC, [](Scene& s) { s.camera.ymag = 2.0f; }},
    {gpu::FEATURE_MOTION,
     [](Scene& s) {
         s.camera.shutter_close = 1.0f;
         s.motions.push_back({{0.0f, 1.0f}, {glm::mat4(1.0f), glm::mat4(1.0f)}});
         s.triangles[0].motion = 0;
     }},
    {gpu::FEATURE_SHADING_NORMALS, [](Scene& s) { s.triangles[0].has_normals = true; }},
    // A map is a light too: it sets both environment bits.
    {gpu::FEATURE_ENV_MAP | gpu::FEATURE_ENV_LIGHT,
     [](Scene& s) {
         s.environment.width = 2, s.environment.height = 1;
         s.environment.radiance = {glm::vec3(1.0f), glm::vec3(0.0f)};
     }},
    // A uniform background that is the only light (--sample-background auto, the default).
    {gpu::FEATURE_ENV_LIGHT, [](Scene& s) { s.background = glm::vec3(0.5f); }},
    {gpu::FEATURE_TEXTURES,
     [](Scene& s) { // vertex colours alone need the texture code (COLOR_0 x base colour)
         s.attributes.push_back({});
         s.attributes[0].color[1] = glm::vec4(0.5f);
         s.triangles[0].attributes = 0;
     }},
    {gpu::FEATURE_NORMAL_MAPS,
     [](Scene& s) {
         s.images.push_back({"normals", 1, 1, {128, 128, 255, 255}});
         s.textures.push_back({});
         s.materials[1].normal_texture.texture = 0;
         s.attributes.push_back({});
         s.triangles[0].attributes = 0;
     }},
    {gpu::FEATURE_ALPHA, [](Scene& s) { s.materials[1].alpha_mode = AlphaMode::Mask; }},
    {gpu::FEATURE_EMISSION_ONLY, nullptr}, // from the globals: TheBounceLimitIsJudgedFromTheGlobals
    // Images of more than 2^27 texels; tests/images/test_textures.cpp splits a small one.
    {gpu::FEATURE_SPLIT_TEXELS, nullptr},
    // An emissive sphere is a sphere and an area light as well.
    {gpu::FEATURE_SPHERES | gpu::FEATURE_SPHERE_LIST | gpu::FEATURE_AREA_LIGHTS |
         gpu::FEATURE_SPHERE_LIGHTS,
     [](Scene& s) {
         s.materials.push_back(Material{});
         s.materials[2].emission = glm::vec3(1.0f);
         s.spheres.push_back(Sphere{});
         s.spheres[0].material = 2;
     }},
};
static_assert(std::size(CASES) == gpu::FEATURE_COUNT, "one case per feature bit");
// (env-map's case sets env-light as well, and the spheres take four cases for their four
// bits; the count still matches one case per bit.)

uint32_t features_of(const Scene& s) {
    FlatScene flat = flatten(s);
    return scene_features(flat, make_globals(s, flat, RenderSettings{}));
}

TEST(Features, EachBitIsSetByWhatItStandsForAndNothingElse) {
    ASSERT_EQ(features_of(plain()), 0u);
    uint32_t seen = 0;
    for (const Case& c : CASES) {
        if (!c.add) {
            seen |= c.bit;
            continue;
        }
        Scene s = plain();
        c.add(s);
        EXPECT_EQ(features_of(s), c.bit) << FEATURE_NAMES[std::countr_zero(c.bit)];
        seen |= c.bit;
    }
    EXPECT_EQ(seen, (1u << gpu::FEATURE_COUNT) - 1u) << "every bit has its case";
}

TEST(Features, UnusedMaterialsAndAStillShutterCostNothing) {
    // A glass and a metal material no primitive uses, and an animation while the shutter is
    // closed (the scene is posed at shutterOpen), need no code in the kernel.
    Scene s = plain();
    Material glass, metal;
    glass.transmission = 1.0f;
    metal.metallic = 1.0f;
    s.materials.push_back(glass);
    s.materials.push_back(metal);
    s.motions.push_back({{0.0f, 1.0f}, {glm::mat4(1.0f), glm::mat4(1.0f)}});
    s.triangles[0].motion = 0;
    EXPECT_EQ(features_of(s), 0u);
}

TEST(Features, AUniformBackgroundIsALightWhereItIsTheOnlyOneOrWhenAskedFor) {
    // --sample-background auto: sampled as a light where nothing else is one; beside another
    // light BSDF sampling alone reaches it (features.cpp). on and off decide for every scene;
    // a black background is no light at all.
    Scene sky = plain();
    sky.background = glm::vec3(0.0f, 0.5f, 0.0f);
    Scene lit = sky;
    lit.punctual_lights.push_back(PunctualLight{});
    const uint32_t env = gpu::FEATURE_ENV_LIGHT, point = gpu::FEATURE_PUNCTUAL_LIGHTS;
    struct {
        BackgroundSampling mode;
        uint32_t alone, beside;
    } expect[] = {{BackgroundSampling::Auto, env, point},
                  {BackgroundSampling::On, env, point | env},
                  {BackgroundSampling::Off, 0u, point}};
    for (auto& e : expect) {
        sky.sample_background = lit.sample_background = e.mode;
        EXPECT_EQ(features_of(sky), e.alone) << int(e.mode);
        EXPECT_EQ(features_of(lit), e.beside) << int(e.mode);
    }
    Scene black = plain();
    black.sample_background = BackgroundSampling::On;
    EXPECT_EQ(features_of(black), 0u);
}

TEST(Features, TheShadowPairsNeedOneLightSampleAVertex) {
    // Listed primitives only, and exactly one kind of light to sample at a vertex: the area
    // lights or the sky (a sphere-only scene too). A punctual light beside them, both an area
    // light and a sampled sky, a tree, or DRT_SHADOW_PAIRS=0: each shadow ray at once.
    const uint32_t pairs = gpu::FEATURE_SHADOW_PAIRS;
    Scene lit = plain();
    lit.triangles.resize(gpu::TRIANGLE_LIST_MAX);
    lit.materials[1].emission = glm::vec3(1.0f);
    EXPECT_EQ(features_of(lit) & pairs, pairs);
    Scene sky = plain();
    sky.triangles.clear();
    sky.spheres.push_back(Sphere{});
    sky.background = glm::vec3(0.5f);
    EXPECT_EQ(features_of(sky) & (pairs | gpu::FEATURE_ENV_LIGHT), pairs | gpu::FEATURE_ENV_LIGHT);
    Scene point = lit;
    point.punctual_lights.push_back(PunctualLight{});
    EXPECT_EQ(features_of(point) & pairs, 0u);
    Scene both = lit;
    both.background = glm::vec3(0.5f);
    both.sample_background = BackgroundSampling::On;
    EXPECT_EQ(features_of(both) & (pairs | gpu::FEATURE_ENV_LIGHT), gpu::FEATURE_ENV_LIGHT);
    Scene tree = plain();
    tree.materials[1].emission = glm::vec3(1.0f);
    EXPECT_EQ(features_of(tree) & pairs, 0u);
    ::setenv("DRT_SHADOW_PAIRS", "0", 1);
    const uint32_t off = features_of(lit);
    ::unsetenv("DRT_SHADOW_PAIRS");
    EXPECT_EQ(off & pairs, 0u);
}

TEST(Features, TexturesOfUnusedMaterialsOrOfSpheresCostNothing) {
    // A textured, normal-mapped, alpha-masked material that only a sphere uses (spheres have
    // no texture coordinates), and white vertex colours (COLOR_0 = 1 changes nothing).
    Scene s = plain();
    s.images.push_back({"albedo", 1, 1, {200, 100, 50, 255}});
    s.textures.push_back({});
    Material m;
    m.base_color_texture.texture = 0;
    m.normal_texture.texture = 0;
    s.materials.push_back(m);
    Sphere sphere;
    sphere.material = 2;
    s.spheres.push_back(sphere);
    s.attributes.push_back({});
    s.triangles.resize(1); // one triangle beside the listed sphere: both listed
    s.triangles[0].attributes = 0;
    EXPECT_EQ(features_of(s),
              gpu::FEATURE_SPHERES | gpu::FEATURE_SPHERE_LIST | gpu::FEATURE_TRIANGLE_LIST);
}

TEST(Features, TheViewersLensAndMotionSwitchesAreJudgedFromTheGlobals) {
    Scene s = plain();
    s.camera.shutter_close = 1.0f;
    s.motions.push_back({{0.0f, 1.0f}, {glm::mat4(1.0f), glm::mat4(1.0f)}});
    s.triangles[0].motion = 0;
    FlatScene flat = flatten(s);
    gpu::SceneGlobals g = make_globals(s, flat, RenderSettings{});
    EXPECT_EQ(scene_features(flat, g), gpu::FEATURE_MOTION);
    g.shutter_close = g.shutter_open; // drt view's M: motion off
    g.aperture_radius = 0.2f;         // ] opens the lens
    EXPECT_EQ(scene_features(flat, g), gpu::FEATURE_THIN_LENS);
}

TEST(Features, TheBounceLimitIsJudgedFromTheGlobals) {
    // --max-bounces 0 compiles scattering out; any other count keeps it (the viewer's bounce
    // keys rebuild the renderer when the bit changes).
    Scene s = plain();
    FlatScene flat = flatten(s);
    RenderSettings settings;
    settings.max_bounces = 0;
    EXPECT_EQ(scene_features(flat, make_globals(s, flat, settings)), gpu::FEATURE_EMISSION_ONLY);
    settings.max_bounces = 1;
    EXPECT_EQ(scene_features(flat, make_globals(s, flat, settings)), 0u);
}

} // namespace
} // namespace drt
