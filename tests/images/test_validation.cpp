// test_validation.cpp — synchronization validation (the validation layer's check of every
// barrier between dispatches and copies) on representative renders: the render kernel's
// passes, the adaptive sampler's many dispatches a pass, and downloading the film between
// passes as the progressive viewer and checkpoints do. The other tests run with the core
// validation layer only (tests/shaders/harness.cpp); this one adds synchronization
// validation for these few renders, where a missing barrier would show as a hazard. (Checked:
// without the barrier after the counters' vkCmdFillBuffer in Renderer::pass this test fails
// with SYNC-HAZARD-READ-AFTER-WRITE on binding 10.)
#include "render/features.h"
#include "render/flatten.h"
#include "render/renderer.h"
#include "scene/gltf.h"
#include "images/helpers.h"
#include "shaders/harness.h"
#include "vk/context.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

namespace drt::test {
namespace {

TEST(Validation, SynchronizationValidationFindsNoHazardInARender) {
    vk::ContextOptions options;
    options.validation = true;
    options.synchronization_validation = true;
    vk::Context ctx(options);
    const int before = vk::Context::validation_messages();
    // The default scene: every effect (area light, spheres, metal, glass, thin lens, motion).
    Scene scene = load_gltf(std::string(DRT_SCENES) + "/default.gltf");
    FlatScene flat = flatten(scene);
    for (uint32_t sampler : {gpu::SAMPLER_JITTERED, gpu::SAMPLER_ADAPTIVE}) {
        RenderSettings rs;
        rs.width = 24;
        rs.height = 16;
        rs.spp = 4;
        rs.max_bounces = 3;
        rs.sampler = sampler;
        std::unique_ptr<Renderer> r = make_renderer(ctx, scene, flat, rs);
        r->render(2);
        EXPECT_FALSE(r->film().empty()); // a download between passes
        r->render(2);
        EXPECT_EQ(r->samples_done(), 4u);
        // The render is a picture of the lit room, not a validation run over nothing.
        double sum = 0.0;
        for (float v : r->image()) sum += v;
        EXPECT_TRUE(std::isfinite(sum) && sum > 0.0) << sum;
    }
    EXPECT_EQ(vk::Context::validation_messages() - before, 0);
}

} // namespace
} // namespace drt::test

namespace drt::test {
namespace {

// The image of `scene`, with the environment variable `hook` (one of drt's switches for a
// choice it makes on its own) set to 0 while the renderer is made, unless it is null; the
// feature bits the renderer chose go to `features`.
std::vector<float> image_unless(const Scene& scene, const FlatScene& flat,
                                const RenderSettings& rs, const char* hook,
                                uint32_t* features = nullptr) {
    if (hook) ::setenv(hook, "0", 1);
    std::unique_ptr<Renderer> r = make_renderer(context(), scene, flat, rs);
    if (hook) ::unsetenv(hook);
    if (features) *features = r->features();
    r->render(rs.spp);
    return r->image();
}

// The same bits, and a picture rather than two black images.
void expect_same_bits(const std::vector<float>& a, const std::vector<float>& b) {
    ASSERT_EQ(a.size(), b.size());
    double sum = 0.0;
    for (float v : a) sum += v;
    EXPECT_GT(sum, 0.0);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
}

// DRT_ALL_FEATURES=1 (tools/bench's "every feature compiled in" row) must render the scene,
// not a black image: with every bit forced, the texture code reads material slots and vertex
// attributes a scene without textures has none of, so flatten() packs neutral ones
// (all_features_forced). Once it did not, and the row timed a black render.
TEST(Validation, EveryFeatureForcedRendersTheSameScene) {
    Scene scene = load_gltf(std::string(DRT_SCENES) + "/default.gltf");
    RenderSettings rs;
    rs.width = 32;
    rs.height = 24;
    rs.spp = 16;
    rs.max_bounces = 3;
    auto mean = [&](bool forced) {
        if (forced) ::setenv("DRT_ALL_FEATURES", "1", 1);
        FlatScene flat = flatten(scene);
        std::unique_ptr<Renderer> r = make_renderer(context(), scene, flat, rs);
        // Every bit that adds code; where the scene keeps its spheres stays the scene's.
        const bool all = (r->features() & ALL_FEATURES) == ALL_FEATURES;
        ::unsetenv("DRT_ALL_FEATURES");
        EXPECT_EQ(all, forced);
        r->render(rs.spp);
        double sum = 0.0;
        for (float v : r->image()) sum += v;
        return sum;
    };
    const double specialised = mean(false), forced = mean(true);
    ASSERT_GT(specialised, 0.0);
    // The same estimators but for the order of a few branches: within a few per cent at 16
    // spp over 768 pixels (the scene's mean is dominated by its lit walls).
    EXPECT_NEAR(forced / specialised, 1.0, 0.05) << forced << " against " << specialised;
    EXPECT_EQ(vk::Context::validation_messages(), 0);
}

// Where a scene has no tree and one light to sample, a vertex's shadow ray waits and is traced
// with the path's next ray, or alone when the path ends there (integrate.glsl, PAIR_SHADOWS).
// Each ray's result is the one it has alone and the light is added in the same order, so the
// image must be the one DRT_SHADOW_PAIRS=0 gives (every shadow ray traced at once), bit for
// bit: a light sample lost where roulette or an absorbed bounce ends a path, or one counted
// twice, or its throughput taken after the bounce, would change it. Two listed-only scenes:
// a quad light over diffuse and rough-metal spheres on a floor (8 bounces, so roulette ends
// paths after their last light sample), and a diffuse sphere lit by its sky alone.
TEST(Validation, PairedShadowRaysRenderTheSameBits) {
    Scene room;
    room.materials = {diffuse(glm::vec3(0.7f)), emitter(glm::vec3(4.0f)), Material{}};
    room.materials[2].base_color = glm::vec3(0.9f, 0.8f, 0.6f);
    room.materials[2].metallic = 1.0f;
    room.materials[2].roughness = 0.3f;
    quad(room, glm::vec3(-2, 0, 1), glm::vec3(4, 0, 0), glm::vec3(0, 0, -4), 0); // floor, up
    quad(room, glm::vec3(-0.5f, 2, -1.5f), glm::vec3(1, 0, 0), glm::vec3(0, 0, 1), 1); // light, down
    room.spheres.push_back({glm::vec3(-0.5f, 0.5f, -1), 0.5f, 0, 0});
    room.spheres.push_back({glm::vec3(0.7f, 0.4f, -0.6f), 0.4f, 2, 0});
    room.camera = camera_at(glm::vec3(0, 0.8f, 2.5f), 0.8f);
    Scene sky;
    sky.materials = {diffuse(glm::vec3(0.8f))};
    sky.spheres.push_back({glm::vec3(0, 0, -3), 1.0f, 0, 0});
    sky.background = glm::vec3(1.0f, 0.9f, 0.7f);
    sky.camera = camera_at(glm::vec3(0), 0.9f);
    for (const Scene* scene : {&room, &sky}) {
        for (uint32_t sampler : {gpu::SAMPLER_JITTERED, gpu::SAMPLER_ADAPTIVE}) {
            SCOPED_TRACE(std::string(scene == &room ? "room" : "sky") + " sampler " +
                         std::to_string(sampler));
            RenderSettings rs;
            rs.width = 24;
            rs.height = 16;
            rs.spp = 16;
            rs.max_bounces = 8;
            rs.sampler = sampler;
            FlatScene flat = flatten(*scene);
            uint32_t on = 0, off = 0;
            const std::vector<float> paired = image_unless(*scene, flat, rs, nullptr, &on);
            const std::vector<float> alone =
                image_unless(*scene, flat, rs, "DRT_SHADOW_PAIRS", &off);
            EXPECT_NE(on & gpu::FEATURE_SHADOW_PAIRS, 0u);
            EXPECT_EQ(off & gpu::FEATURE_SHADOW_PAIRS, 0u);
            expect_same_bits(paired, alone);
        }
    }
    EXPECT_EQ(vk::Context::validation_messages(), 0);
}

// Pipelines freeze their specialisation constants into the SPIR-V (host/vk/specialize.h);
// the image must be the one Vulkan's own specialisation gives, bit for bit, for the render
// kernel with each sampler and for the adaptive sampler's kernels. The default scene has every
// effect; tests/data/textured adds textures, normal maps and alpha.
TEST(Validation, FrozenSpecialisationRendersTheBitsVulkansDoes) {
    for (const std::string& file : {std::string(DRT_SCENES) + "/default.gltf",
                                   std::string(DRT_TEST_DATA) + "/textured/textured.gltf"}) {
        Scene scene = load_gltf(file);
        FlatScene flat = flatten(scene);
        for (uint32_t sampler :
             {gpu::SAMPLER_JITTERED, gpu::SAMPLER_SOBOL, gpu::SAMPLER_ADAPTIVE}) {
            SCOPED_TRACE(file + " sampler " + std::to_string(sampler));
            RenderSettings rs;
            rs.width = 24;
            rs.height = 16;
            rs.spp = 4;
            rs.max_bounces = 4;
            rs.sampler = sampler;
            expect_same_bits(image_unless(scene, flat, rs, nullptr),
                             image_unless(scene, flat, rs, "DRT_FREEZE_SPECIALIZATION"));
        }
    }
    EXPECT_EQ(vk::Context::validation_messages(), 0);
}

} // namespace
} // namespace drt::test
