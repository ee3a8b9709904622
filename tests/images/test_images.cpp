// Image tests: whole renders of small analytic scenes, in process on the Vulkan device, each
// compared with a value derived by hand (the derivation is in the comment above it).
#include "images/helpers.h"
#include "scene/gltf.h"

namespace drt::test {
namespace {

TEST(Images, WhiteFurnaceDiffuseSphereShowsItsAlbedo) {
    // A convex diffuse sphere of albedo a under uniform background radiance 1: every path
    // leaves after its first bounce and each cosine-sampled sample carries exactly a * 1, so
    // the pixels the sphere covers are a (pbrt's furnace argument), to float rounding, and the
    // background pixels are 1.
    Scene s;
    Material m;
    m.base_color = glm::vec3(0.5f, 0.7f, 0.9f);
    s.materials.push_back(m);
    s.spheres.push_back({glm::vec3(0, 0, -3), 1.0f, 0, 0});
    s.background = glm::vec3(1.0f);
    s.camera = camera_at(glm::vec3(0), 0.9f);
    RenderSettings rs;
    rs.width = rs.height = 32;
    rs.spp = 16;
    Image im = render(s, rs);
    expect_finite(im);
    glm::vec3 centre = pixel(im, 16, 16);
    EXPECT_NEAR(centre.x, 0.5f, 1e-5f);
    EXPECT_NEAR(centre.y, 0.7f, 1e-5f);
    EXPECT_NEAR(centre.z, 0.9f, 1e-5f);
    glm::vec3 corner = pixel(im, 0, 0);
    EXPECT_NEAR(corner.x, 1.0f, 1e-6f);
    // Every pixel lies between the albedo and the background.
    for (uint32_t y = 0; y < 32; ++y)
        for (uint32_t x = 0; x < 32; ++x) {
            glm::vec3 p = pixel(im, x, y);
            EXPECT_GE(p.x, 0.5f - 1e-5f);
            EXPECT_LE(p.x, 1.0f + 1e-5f);
        }
}

TEST(Images, EmitterSeenDirectlyShowsItsRadiance) {
    // A black emissive quad filling the view: each camera ray sees Le, and the quad's black
    // albedo scatters nothing, so every pixel is Le exactly.
    Scene s;
    Material m;
    m.base_color = glm::vec3(0.0f);
    m.emission = glm::vec3(2.0f, 3.0f, 4.0f);
    s.materials.push_back(m);
    quad(s, glm::vec3(-10, -10, -2), glm::vec3(20, 0, 0), glm::vec3(0, 20, 0), 0);
    s.camera = camera_at(glm::vec3(0), 0.8f);
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 4;
    for (uint32_t bounces : {0u, 1u, 8u}) {
        rs.max_bounces = bounces;
        Image im = render(s, rs);
        for (uint32_t y = 0; y < 16; ++y)
            for (uint32_t x = 0; x < 16; ++x) EXPECT_EQ(pixel(im, x, y), m.emission);
    }
}

TEST(Images, BackFaceOfASingleSidedEmitterIsDark) {
    // The same quad turned away (its counter-clockwise front faces -Z, away from the camera):
    // a triangle emits from its front only, so the pixels are 0; double-sided, they are Le.
    Scene s;
    Material m;
    m.base_color = glm::vec3(0.0f);
    m.emission = glm::vec3(1.0f);
    s.materials.push_back(m);
    quad(s, glm::vec3(-10, -10, -2), glm::vec3(0, 20, 0), glm::vec3(20, 0, 0), 0);
    s.camera = camera_at(glm::vec3(0), 0.8f);
    RenderSettings rs;
    rs.width = rs.height = 8;
    rs.spp = 1;
    EXPECT_EQ(pixel(render(s, rs), 4, 4), glm::vec3(0.0f));
    s.materials[0].double_sided = true;
    EXPECT_EQ(pixel(render(s, rs), 4, 4), glm::vec3(1.0f));
}

TEST(Images, PointLightOnADiffusePlaneFollowsTheInverseSquareLaw) {
    // A point light of intensity I at height h above a Lambertian plane of albedo a: directly
    // below it the irradiance is E = I / h^2 and the radiance L = a / pi * E (docs/conventions.md:
    // intensity is radiant intensity, W/sr). The camera looks straight down at that point;
    // with max_bounces 1 nothing else contributes, and there is no noise (one light, no area).
    Scene s;
    Material m;
    m.base_color = glm::vec3(0.6f);
    s.materials.push_back(m);
    quad(s, glm::vec3(-50, 0, 50), glm::vec3(100, 0, 0), glm::vec3(0, 0, -100), 0);
    PunctualLight l;
    l.kind = PunctualKind::Point;
    l.position = glm::vec3(0, 2, 0);
    l.intensity = glm::vec3(10.0f);
    s.punctual_lights.push_back(l);
    s.camera = camera_at(glm::vec3(0, 5, 0), 0.05f);
    s.camera.forward = glm::vec3(0, -1, 0);
    s.camera.up = glm::vec3(0, 0, -1);
    s.camera.right = glm::vec3(1, 0, 0);
    RenderSettings rs;
    rs.width = rs.height = 9;
    rs.spp = 4;
    rs.max_bounces = 1;
    Image im = render(s, rs);
    float expected = 0.6f / glm::pi<float>() * 10.0f / 4.0f;
    EXPECT_NEAR(pixel(im, 4, 4).x, expected, 1e-3f * expected);
}

TEST(Images, FrameSplitDoesNotChangeTheImage) {
    // Sample s of pixel p is a pure function of (p, s, seed): 16 spp in one pass or in 16
    // frames of one differ only by float summation order.
    Scene s;
    Material wall, light;
    wall.base_color = glm::vec3(0.7f, 0.5f, 0.3f);
    light.emission = glm::vec3(4.0f);
    s.materials = {wall, light};
    quad(s, glm::vec3(-2, -1, 2), glm::vec3(4, 0, 0), glm::vec3(0, 0, -6), 0);
    quad(s, glm::vec3(-0.5f, 1.5f, -2.5f), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), 1);
    s.spheres.push_back({glm::vec3(0, -0.3f, -3), 0.7f, 0, 0});
    s.camera = camera_at(glm::vec3(0, 0, 1), 0.9f);
    RenderSettings rs;
    rs.width = rs.height = 24;
    rs.spp = 16;
    for (uint32_t sampler : {gpu::SAMPLER_JITTERED, gpu::SAMPLER_RANDOM, gpu::SAMPLER_SOBOL}) {
        rs.sampler = sampler;
        Image one = render(s, rs, 1);
        Image many = render(s, rs, 16);
        expect_finite(one);
        double max_diff = 0, total = 0;
        for (size_t i = 0; i < one.rgba.size(); ++i) {
            max_diff = std::max(max_diff, double(std::abs(one.rgba[i] - many.rgba[i])) /
                                              (std::abs(one.rgba[i]) + 1e-3));
            total += one.rgba[i];
        }
        EXPECT_LT(max_diff, 1e-5) << "sampler " << sampler;
        EXPECT_GT(total, 0.0);
    }
}

// Compressed and quantised meshes end to end: tests/data/gltf/draco's scene rendered from its
// plain file and as two encoders wrote it, Draco's transcoder (KHR_draco_mesh_compression,
// host/scene/draco.cpp; tests/host/test_draco.cpp checks the triangles) and gltfpack
// (KHR_mesh_quantization: integer attributes dequantised by node scales and the texture's
// transform; tests/data/gltf/quantized). Quantised geometry moves hit points by ~1e-5, which
// decorrelates some paths from their plain twins: an image may differ from the plain one by up
// to the noise of two seeds, never by more (a bias would add to it), and the means agree.
TEST(Images, CompressedAndQuantisedScenesRenderAsTheirPlainOne) {
    const std::string data = std::string(DRT_TEST_DATA) + "/gltf/";
    RenderSettings rs;
    rs.width = rs.height = 64;
    rs.spp = 64;
    const Image plain = render(load_gltf(data + "draco/lit_sphere.gltf"), rs);
    auto rel_mse = [](const Image& x, const Image& ref) {
        double e = 0, sx = 0, sr = 0;
        for (size_t i = 0; i < x.rgba.size(); i += 4)
            for (int k = 0; k < 3; ++k) {
                const double d = x.rgba[i + k] - ref.rgba[i + k];
                e += d * d / (double(ref.rgba[i + k]) * ref.rgba[i + k] + 0.01);
                sx += x.rgba[i + k], sr += ref.rgba[i + k];
            }
        return std::make_pair(e / double(x.rgba.size() / 4 * 3), sx / sr);
    };
    RenderSettings other = rs;
    other.seed = 1;
    const auto [seed_error, seed_ratio] =
        rel_mse(render(load_gltf(data + "draco/lit_sphere.gltf"), other), plain);
    EXPECT_GT(seed_error, 0.0);
    EXPECT_NEAR(seed_ratio, 1.0, 0.01);
    for (const char* file : {"draco/lit_sphere_draco.gltf", "quantized/lit_sphere_gltfpack.gltf"}) {
        SCOPED_TRACE(file);
        const Scene packed = load_gltf(data + file);
        EXPECT_TRUE(packed.warnings.empty()) << packed.warnings[0];
        const auto [error, ratio] = rel_mse(render(packed, rs), plain);
        EXPECT_LT(error, 1.3 * seed_error) << error << " against " << seed_error;
        EXPECT_NEAR(ratio, 1.0, 0.01);
    }
}

} // namespace
} // namespace drt::test
