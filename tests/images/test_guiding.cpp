// Guided diffuse bounces (shaders/guiding.glsl, host/render/guiding.cpp): which spheres are
// targets, that the mixture leaves the image's expectation alone, and that it lowers the noise
// of a mirror ball's caustic, the one thing it is for.
#include "images/helpers.h"
#include "render/guiding.h"

#include <gtest/gtest.h>

namespace drt::test {
namespace {

using glm::vec3;

Material glass() {
    Material m;
    m.base_color = vec3(1.0f);
    m.transmission = 1.0f;
    m.roughness = 0.0f;
    return m;
}

// A diffuse floor (y = 0) under a square light of side `side` at y = 2, facing down.
Scene floor_under_light(float side) {
    Scene s;
    s.materials = {diffuse(vec3(0.8f)), emitter(vec3(12.0f / (side * side)))};
    quad(s, vec3(-4, 0, 4), vec3(8, 0, 0), vec3(0, 0, -8), 0);
    quad(s, vec3(-0.5f * side, 2, -0.5f * side), vec3(side, 0, 0), vec3(0, 0, side), 1);
    return s;
}

void look(Scene& s, vec3 eye, vec3 at, float yfov) {
    s.camera = camera_at(eye, yfov);
    s.camera.forward = glm::normalize(at - eye);
    s.camera.up = glm::normalize(glm::cross(s.camera.right, s.camera.forward));
}

// The floor under a 1 x 1 light; a mirror ball beside the light's footprint, lit from above,
// which throws the light it reflects across the floor (a caustic); a glass ball, a rough metal
// ball and a diffuse ball that are not targets. The camera looks down at the floor beyond the
// mirror (and the diffuse ball), where the mirror looks small.
Scene caustic_scene() {
    Scene s = floor_under_light(1.0f);
    s.materials.push_back(glass());                      // 2
    s.materials.push_back(metal(vec3(0.9f), 0.0f));      // 3
    s.materials.push_back(metal(vec3(0.9f), 0.3f));      // 4
    s.materials.push_back(diffuse(vec3(0.5f, 0.2f, 0.2f))); // 5
    s.spheres.push_back({vec3(-1.0f, 0.4f, 0), 0.3f, 2, 0});
    s.spheres.push_back({vec3(0.9f, 0.8f, 0), 0.35f, 3, 0});
    s.spheres.push_back({vec3(-1.5f, 0.4f, -1.2f), 0.4f, 4, 0});
    s.spheres.push_back({vec3(1.4f, 0.3f, 1.0f), 0.3f, 5, 0});
    look(s, vec3(0, 2.5f, 3.5f), vec3(2.2f, 0, 0.6f), 0.35f);
    return s;
}

TEST(Guiding, TargetsAreTheMirrorBallsOfAnAreaLitScene) {
    Scene s = caustic_scene();
    EXPECT_EQ(flatten(s).guide_spheres, (std::vector<uint32_t>{1}));
    // --guide off, and a scene without an area light: none.
    s.guiding = Guiding::Off;
    EXPECT_TRUE(flatten(s).guide_spheres.empty());
    s.guiding = Guiding::Auto;
    s.materials[1] = diffuse(vec3(0.5f)); // the light goes out
    EXPECT_TRUE(flatten(s).guide_spheres.empty());
    // An emissive mirror is a light, not a target; of more than GUIDE_TARGETS_MAX, the largest.
    Scene many = caustic_scene();
    Material lit_mirror = metal(vec3(0.9f), 0.0f);
    lit_mirror.emission = vec3(1.0f);
    many.materials.push_back(lit_mirror);
    many.spheres[1].material = uint32_t(many.materials.size() - 1);
    for (uint32_t i = 0; i < 5; ++i)
        many.spheres.push_back({vec3(-3.0f + 0.8f * float(i), 0.3f, -2), 0.1f + 0.05f * float(i),
                                3u, 0});
    // The new mirrors 4 to 8 (radius 0.1 to 0.3): 5, 6, 7 and 8, in scene order.
    EXPECT_EQ(flatten(many).guide_spheres, (std::vector<uint32_t>{5, 6, 7, 8}));
    // Half a mirror is one; glass, or a mirror with some roughness, is not.
    Scene half = caustic_scene();
    half.materials[3].metallic = 0.5f;
    EXPECT_EQ(flatten(half).guide_spheres, (std::vector<uint32_t>{1}));
    half.materials[3].metallic = 0.4f;
    EXPECT_TRUE(flatten(half).guide_spheres.empty());
    half.materials[3].metallic = 1.0f;
    half.materials[3].roughness = 0.01f;
    EXPECT_TRUE(flatten(half).guide_spheres.empty());
}

// Guided and unguided renders of a scene: both are unbiased estimators of the same image, so
// their image means agree within their standard errors over independent seeds.
struct Pair {
    SeedStats guided, unguided;
};
Pair render_both(const Scene& scene, const RenderSettings& rs, int seeds) {
    Scene off = scene;
    off.guiding = Guiding::Off;
    Pair p{seed_stats(scene, rs, seeds, 100), seed_stats(off, rs, seeds, 100)};
    const double se = std::sqrt(p.guided.standard_error * p.guided.standard_error +
                                p.unguided.standard_error * p.unguided.standard_error);
    EXPECT_LT(std::abs(p.guided.image_mean - p.unguided.image_mean), 4.0 * se)
        << p.guided.image_mean << " +- " << p.guided.standard_error << " against "
        << p.unguided.image_mean << " +- " << p.unguided.standard_error;
    EXPECT_EQ(vk::Context::validation_messages(), 0);
    return p;
}

TEST(Guiding, NextEventEstimationWeighsByTheMixturesDensity) {
    // A mirror ball above a large light: from the floor, the ball's cone holds part of the
    // light, so light samples fall inside a target's cone. MIS then has to weigh them with the
    // mixture's density, as the bounce does; weighed with the cosine lobe's alone, the two
    // strategies' weights no longer sum to one there, and the floor came out 7 % too bright
    // (0.472 against 0.441, with a standard error of 0.00018 for the difference; measured with
    // a tenth of the bounces guided).
    Scene s = floor_under_light(2.0f);
    s.materials.push_back(metal(vec3(0.9f), 0.0f));
    s.spheres.push_back({vec3(0, 3.0f, 0), 0.6f, 2, 0});
    look(s, vec3(0, 1.0f, 2.5f), vec3(0, 0, 0), 0.4f);
    ASSERT_EQ(flatten(s).guide_spheres.size(), 1u);
    RenderSettings rs;
    rs.width = rs.height = 32;
    rs.spp = 16;
    rs.max_bounces = 3;
    render_both(s, rs, 8);
}

TEST(Guiding, TheMixtureLowersTheCausticsNoise) {
    // The floor lit by way of the mirror ball: where the ball looks small the cosine lobe
    // sends few bounces into its cone, the mixture an eighth of them, uniform in it, where the
    // reflected light comes from. The pixels' variance over seeds measured 0.28 of unguided
    // (0.35 with seeds 300 to 311: the caustic's fireflies make the variance itself noisy).
    RenderSettings rs;
    rs.width = rs.height = 32;
    rs.spp = 16;
    rs.max_bounces = 6;
    Pair p = render_both(caustic_scene(), rs, 12);
    EXPECT_LT(p.guided.mean_pixel_variance, 0.7 * p.unguided.mean_pixel_variance)
        << p.guided.mean_pixel_variance << " against " << p.unguided.mean_pixel_variance;
}

} // namespace
} // namespace drt::test
