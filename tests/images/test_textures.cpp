// test_textures.cpp — image tests of textures against closed forms, each scene a glTF file
// written by the test (tests/textured_gltf.h) and loaded by drt's loader, then lit and seen
// by a light and camera set in C++:
//  - an emissive-textured quad filling the view, nearest filtering, one texel a pixel: every
//    pixel is sRGB-decoded texel x emissiveFactor x emissiveStrength, and with alphaMode MASK
//    the holes show the background;
//  - a plane whose constant normal map tilts the shading normal, under a directional light:
//    Lambert's rho / pi E cos, with cos taken against the mapped normal in the frame of the
//    generated tangents (normal scale 1 and 0.5);
//  - a checkerboard MASK quad between a directional light and a floor: the shadow is the
//    checkerboard, texel for texel; a BLEND quad of alpha a lets 1 - a of the light through
//    (stochastic transparency is unbiased).
#include "helpers.h"
#include "scene/gltf.h"
#include "textured_gltf.h"

#include <cmath>
#include <cstdlib>

namespace drt::test {
namespace {

Scene load_doc(const json& doc) {
    const std::string text = doc.dump();
    return load_gltf_memory(
        std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(text.data()),
                                       text.size()),
        "textured.gltf");
}

float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

bool near_rel(float got, float want, float rel = 1e-4f) {
    return std::abs(got - want) <= rel * std::max(1.0f, std::abs(want));
}

// An 8 x 8 image of varied colours (a texel's bytes from its position), alpha from `alpha`.
std::vector<uint8_t> test_image(uint8_t (*alpha)(uint32_t x, uint32_t y)) {
    std::vector<uint8_t> px(8 * 8 * 4);
    for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 8; ++x) {
            uint8_t* p = &px[4 * (y * 8 + x)];
            p[0] = uint8_t(16 + 30 * x);
            p[1] = uint8_t(240 - 28 * y);
            p[2] = uint8_t((37 * (x + 3 * y)) % 256);
            p[3] = alpha(x, y);
        }
    return px;
}

uint8_t opaque(uint32_t, uint32_t) { return 255; }
uint8_t checker(uint32_t x, uint32_t y) { return (x + y) % 2 ? 255 : 0; }

// A quad in z = -1 filling a view of tan(yfov / 2) = 0.5 from the origin, its image upright,
// emissive through an 8 x 8 nearest-filtered texture.
json emissive_quad(const std::vector<uint8_t>& image, Quad q = {}) {
    q.corner = glm::vec3(-0.5f, -0.5f, -1.0f);
    q.a = glm::vec3(1, 0, 0);
    q.b = glm::vec3(0, 1, 0);
    json doc = quads_gltf({q});
    doc["images"] = {{{"uri", png_data_uri(8, 8, image)}}};
    doc["samplers"] = {{{"magFilter", 9728}}};
    doc["textures"] = {{{"source", 0}, {"sampler", 0}}};
    json& m = doc["materials"][0];
    m["pbrMetallicRoughness"]["baseColorFactor"] = {0.0, 0.0, 0.0, 1.0};
    m["emissiveTexture"] = {{"index", 0}};
    m["emissiveFactor"] = {0.5, 1.0, 0.25};
    m["extensions"] = {{"KHR_materials_emissive_strength", {{"emissiveStrength", 2.0}}}};
    doc["extensionsUsed"] = {"KHR_materials_emissive_strength"};
    return doc;
}

RenderSettings tiny(uint32_t size, uint32_t spp, uint32_t bounces) {
    RenderSettings rs;
    rs.width = rs.height = size;
    rs.spp = spp;
    rs.max_bounces = bounces;
    return rs;
}

TEST(TexturedImages, EmissiveTexturedQuadSeenDirectlyIsTheTextureTimesItsFactor) {
    const std::vector<uint8_t> image = test_image(opaque);
    Scene s = load_doc(emissive_quad(image));
    ASSERT_TRUE(s.warnings.empty()) << s.warnings[0];
    s.camera = camera_at(glm::vec3(0), 2.0f * std::atan(0.5f));
    const Image im = render(s, tiny(8, 4, 0));
    const glm::vec3 factor(1.0f, 2.0f, 0.5f); // emissiveFactor x emissiveStrength
    for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 8; ++x)
            for (int c = 0; c < 3; ++c) {
                const float want = srgb_to_linear(image[4 * (y * 8 + x) + size_t(c)] / 255.0f) * factor[c];
                EXPECT_TRUE(near_rel(pixel(im, x, y)[c], want, 1e-5f))
                    << x << "," << y << " channel " << c << ": " << pixel(im, x, y)[c] << " vs " << want;
            }
}

// Images of more texels than one binding takes go to two (FEATURE_SPLIT_TEXELS, from 2^27;
// DRT_TEXEL_SPLIT lowers the point): the texels are the same wherever they lie, so the image
// is the unsplit one bit for bit, with the split inside a row of the 8 x 8 texture.
TEST(TexturedImages, ImagesSplitAcrossTwoBindingsRenderTheSame) {
    Scene s = load_doc(emissive_quad(test_image(opaque)));
    s.camera = camera_at(glm::vec3(0), 2.0f * std::atan(0.5f));
    const RenderSettings rs = tiny(8, 4, 0);
    auto render_split = [&](const char* split) {
        if (split) ::setenv("DRT_TEXEL_SPLIT", split, 1);
        FlatScene flat = flatten(s);
        ::unsetenv("DRT_TEXEL_SPLIT");
        EXPECT_EQ(flat.texel_split, split ? uint32_t(std::atoi(split)) : 0u);
        std::unique_ptr<Renderer> r = make_renderer(context(), s, flat, rs);
        EXPECT_EQ((r->features() & gpu::FEATURE_SPLIT_TEXELS) != 0, split != nullptr);
        r->render(rs.spp);
        EXPECT_EQ(vk::Context::validation_messages(), 0);
        return r->image();
    };
    const std::vector<float> whole = render_split(nullptr), split = render_split("21");
    ASSERT_EQ(whole.size(), split.size());
    EXPECT_EQ(whole, split);
    // Not a trivial image: the texture's texels differ, so a misread one would show.
    EXPECT_NE(whole[0], whole[4 * 7]);
}

TEST(TexturedImages, TexCoord1ThroughATextureTransformPicksItsTexels) {
    // TEXCOORD_1 is TEXCOORD_0 mirrored in u; the slot reads it (the extension's texCoord
    // overriding the textureInfo's 0) through offset (0.5, 0), scale (0.5, 1): u' = 0.5 (1 - u)
    // + 0.5, so pixel x (u in [x, x + 1) / 8) shows texel 7 - x / 2 of its row, exactly.
    const std::vector<uint8_t> image = test_image(opaque);
    Quad q;
    q.uv1 = true;
    q.uv1_at[0] = {1, 1}, q.uv1_at[1] = {0, 1}, q.uv1_at[2] = {0, 0}, q.uv1_at[3] = {1, 0};
    json doc = emissive_quad(image, q);
    doc["extensionsUsed"].push_back("KHR_texture_transform");
    doc["materials"][0]["emissiveTexture"]["extensions"] = {
        {"KHR_texture_transform", {{"offset", {0.5, 0.0}}, {"scale", {0.5, 1.0}}, {"texCoord", 1}}}};
    Scene s = load_doc(doc);
    ASSERT_TRUE(s.warnings.empty()) << s.warnings[0];
    s.camera = camera_at(glm::vec3(0), 2.0f * std::atan(0.5f));
    const Image im = render(s, tiny(8, 4, 0));
    const glm::vec3 factor(1.0f, 2.0f, 0.5f);
    for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 8; ++x) {
            const uint32_t tx = 7 - x / 2;
            for (int c = 0; c < 3; ++c) {
                const float want = srgb_to_linear(image[4 * (y * 8 + tx) + size_t(c)] / 255.0f) * factor[c];
                EXPECT_TRUE(near_rel(pixel(im, x, y)[c], want, 1e-5f)) << x << "," << y;
            }
        }
}

TEST(TexturedImages, NextEventEstimationOfATexturedMaskedEmitterIsUnbiased) {
    // A floor lit by a large emitter above it whose emissive texture is far from uniform and
    // whose MASK alpha (the base colour texture's) cuts half of it away. BSDF sampling alone
    // (--light-samples 0) sees the emitter only where rays reach it; next-event estimation
    // picks points by the factor's power and must weigh each by the texture and the coverage
    // there. Both are unbiased, so the floor's means agree within their noise.
    const std::vector<uint8_t> image = test_image(checker);
    Quad floor;
    floor.corner = glm::vec3(-2, 0, 2);
    floor.a = glm::vec3(4, 0, 0);
    floor.b = glm::vec3(0, 0, -4);
    Quad light;
    light.corner = glm::vec3(-1, 1, -1); // facing down: a x b = -Y
    light.a = glm::vec3(2, 0, 0);
    light.b = glm::vec3(0, 0, 2);
    json doc = quads_gltf({floor, light});
    doc["images"] = {{{"uri", png_data_uri(8, 8, image)}}};
    doc["samplers"] = {{{"magFilter", 9728}}};
    doc["textures"] = {{{"source", 0}, {"sampler", 0}}};
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {0.5, 0.5, 0.5, 1.0};
    json& m = doc["materials"][1];
    m["pbrMetallicRoughness"]["baseColorFactor"] = {0.0, 0.0, 0.0, 1.0};
    m["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    m["emissiveTexture"] = {{"index", 0}};
    m["emissiveFactor"] = {1.0, 1.0, 1.0};
    m["alphaMode"] = "MASK";
    Scene s = load_doc(doc);
    s.camera = camera_down(glm::vec3(0, 0.9f, 0), 1.6f);
    // One quad light (render/lights.h): its texture and coverage are looked up on the triangle
    // and at the barycentrics its map of the unit square names (lights.glsl, quad_barycentrics).
    const FlatScene flat = flatten(s);
    ASSERT_EQ(flat.lights.size(), 1u);
    ASSERT_EQ(flat.lights[0].kind, gpu::LIGHT_QUAD);
    RenderSettings rs = tiny(24, 32, 1);
    double mean[2], se[2];
    for (uint32_t ls : {0u, 1u}) {
        rs.light_samples = ls;
        // The image mean and its standard error over 6 seeds.
        SeedStats st = seed_stats(s, rs, 6, 10);
        mean[ls] = st.image_mean;
        se[ls] = st.standard_error;
    }
    EXPECT_GT(mean[1], 0.01);
    EXPECT_NEAR(mean[0], mean[1], 4.0 * std::sqrt(se[0] * se[0] + se[1] * se[1]) + 1e-3 * mean[1])
        << "BSDF only " << mean[0] << " +- " << se[0] << ", NEE " << mean[1] << " +- " << se[1];
}

TEST(TexturedImages, MaskedEmissiveQuadShowsTheBackgroundThroughItsHoles) {
    // The base colour texture's alpha (the same image) is a checkerboard; MASK cuts the
    // quad where it is 0, so camera rays reach the background there.
    const std::vector<uint8_t> image = test_image(checker);
    json doc = emissive_quad(image);
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    doc["materials"][0]["alphaMode"] = "MASK";
    Scene s = load_doc(doc);
    s.camera = camera_at(glm::vec3(0), 2.0f * std::atan(0.5f));
    s.background = glm::vec3(0.1f, 0.2f, 0.3f);
    const Image im = render(s, tiny(8, 4, 0));
    const glm::vec3 factor(1.0f, 2.0f, 0.5f);
    for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 8; ++x)
            for (int c = 0; c < 3; ++c) {
                const float want = checker(x, y)
                                       ? srgb_to_linear(image[4 * (y * 8 + x) + size_t(c)] / 255.0f) * factor[c]
                                       : s.background[c];
                EXPECT_TRUE(near_rel(pixel(im, x, y)[c], want, 1e-5f)) << x << "," << y;
            }
}

TEST(TexturedImages, ConstantNormalMapTiltsLambertsCosine) {
    // The plane y = 0 (normal N = +Y), its UVs upright seen from above with -Z up, so the
    // generated tangent is T = +X with handedness +1 and B = N x T = -Z. A 1 x 1 normal map of
    // bytes (r, g, b) gives m = (r, g, b) / 255 x 2 - 1, its x and y times the scale, and the
    // shading normal n = normalize(m.x T + m.y B + m.z N) = normalize(m.x, m.z, -m.y). Under a
    // directional light of irradiance E from l, a Lambertian rho shows rho / pi E max(0, n.l)
    // (one bounce; no other geometry).
    const uint8_t texel[4] = {200, 90, 230, 255};
    const glm::vec3 l = glm::normalize(glm::vec3(0.3f, 1.0f, -0.5f));
    const float rho = 0.5f, E = 2.0f;
    for (float scale : {1.0f, 0.5f}) {
        json doc = quads_gltf({Quad{}});
        doc["images"] = {{{"uri", png_data_uri(1, 1, {texel[0], texel[1], texel[2], texel[3]})}}};
        doc["textures"] = {{{"source", 0}}};
        doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {rho, rho, rho, 1.0};
        doc["materials"][0]["normalTexture"] = {{"index", 0}, {"scale", scale}};
        Scene s = load_doc(doc);
        PunctualLight sun;
        sun.kind = PunctualKind::Directional;
        sun.direction = -l;
        sun.intensity = glm::vec3(E);
        s.punctual_lights.push_back(sun);
        s.camera = camera_down(glm::vec3(0, 2, 0), 0.5f);
        const Image im = render(s, tiny(4, 2, 1));
        glm::vec3 m = glm::vec3(texel[0], texel[1], texel[2]) / 255.0f * 2.0f - 1.0f;
        m.x *= scale;
        m.y *= scale;
        const glm::vec3 n = glm::normalize(glm::vec3(m.x, m.z, -m.y));
        const float want = rho / float(M_PI) * E * std::max(0.0f, glm::dot(n, l));
        // Without the map: rho / pi E l.y; the map must change it.
        ASSERT_GT(std::abs(want - rho / float(M_PI) * E * l.y), 0.01f);
        for (uint32_t y = 0; y < 4; ++y)
            for (uint32_t x = 0; x < 4; ++x)
                EXPECT_TRUE(near_rel(pixel(im, x, y).x, want, 1e-4f))
                    << "scale " << scale << " at " << x << "," << y << ": " << pixel(im, x, y).x
                    << " vs " << want;
    }
}

// A floor y = 0 (rho 0.5) under a directional light straight down, and a quad at y = 2 above
// it whose material the test sets: seen from (0, 1, 0) looking down with a 90-degree view,
// exactly the floor's [-1, 1]^2, the occluder above the camera never in view.
Scene shadow_scene(const json& occluder_material, const std::vector<uint8_t>& alpha_image) {
    Quad floor;
    Quad top;
    top.corner = glm::vec3(-1, 2, 1);
    json doc = quads_gltf({floor, top});
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {0.5, 0.5, 0.5, 1.0};
    doc["materials"][1] = occluder_material;
    if (!alpha_image.empty()) {
        doc["images"] = {{{"uri", png_data_uri(8, 8, alpha_image)}}};
        doc["samplers"] = {{{"magFilter", 9728}}};
        doc["textures"] = {{{"source", 0}, {"sampler", 0}}};
    }
    Scene s = load_doc(doc);
    PunctualLight sun;
    sun.kind = PunctualKind::Directional;
    sun.direction = glm::vec3(0, -1, 0);
    sun.intensity = glm::vec3(2.0f);
    s.punctual_lights.push_back(sun);
    s.camera = camera_down(glm::vec3(0, 1, 0), float(M_PI) / 2.0f);
    return s;
}

TEST(TexturedImages, CheckerboardMaskCastsACheckerboardShadow) {
    // Occluder texel (i, j) covers floor pixels (2i, 2j) to (2i + 1, 2j + 1) of a 16 x 16
    // image: lit (rho / pi E) under a hole, 0 under an opaque texel; half the floor in shadow.
    json m = {{"pbrMetallicRoughness",
               {{"baseColorFactor", {0.0, 0.0, 0.0, 1.0}}, {"baseColorTexture", {{"index", 0}}}}},
              {"alphaMode", "MASK"},
              {"alphaCutoff", 0.5}};
    Scene s = shadow_scene(m, test_image(checker));
    const Image im = render(s, tiny(16, 4, 1));
    const float lit = 0.5f / float(M_PI) * 2.0f;
    double sum = 0.0;
    for (uint32_t y = 0; y < 16; ++y)
        for (uint32_t x = 0; x < 16; ++x) {
            const float want = checker(x / 2, y / 2) ? 0.0f : lit;
            EXPECT_TRUE(near_rel(pixel(im, x, y).x, want, 1e-5f))
                << x << "," << y << ": " << pixel(im, x, y).x << " vs " << want;
            sum += pixel(im, x, y).x;
        }
    EXPECT_NEAR(sum / 256.0 / lit, 0.5, 1e-5); // the shadowed fraction
}

TEST(TexturedImages, BlendedQuadLetsOneMinusAlphaOfTheLightThrough) {
    // BLEND with alpha 0.25 (the factor's): each shadow ray passes with probability 0.75, a
    // coin per ray, so the floor's mean is 0.75 rho / pi E within its standard error
    // (sqrt(0.75 x 0.25 / rays) x rho / pi E, 4096 rays: 0.0068 of it).
    json m = {{"pbrMetallicRoughness", {{"baseColorFactor", {0.0, 0.0, 0.0, 0.25}}}},
              {"alphaMode", "BLEND"}};
    Scene s = shadow_scene(m, {});
    const Image im = render(s, tiny(16, 16, 1));
    const double lit = 0.5 / M_PI * 2.0;
    EXPECT_NEAR(mean_red(im, 0, 0, 16, 16) / lit, 0.75, 4 * 0.0068);
    // And deterministically so: the same render again is the same image.
    const Image again = render(s, tiny(16, 16, 1));
    EXPECT_EQ(im.rgba, again.rgba);
}

TEST(TexturedImages, ABlendedSpherePassesARayAtEachCrossingOnItsOwnCoin) {
    // A black BLEND sphere (alpha 0.3) filling the view in front of a background of radiance 1:
    // a camera ray crosses its surface twice and passes each crossing with probability 0.7 on
    // a coin of its own (textures.glsl, sphere_alpha_hole), so it reaches the background with
    // probability 0.7^2 = 0.49, and a hit on black returns nothing: the image's expectation is
    // 0.49 (one coin for both crossings would give 0.7, an opaque sphere 0). Standard error
    // sqrt(0.49 x 0.51 / 16384 samples) = 0.0039.
    Scene s;
    Material veil = diffuse(glm::vec3(0.0f));
    veil.alpha = 0.3f;
    veil.alpha_mode = AlphaMode::Blend;
    s.materials = {diffuse(glm::vec3(0.8f)), veil};
    s.spheres.push_back({glm::vec3(0.0f), 1.0f, 1, 0});
    s.background = glm::vec3(1.0f);
    s.camera = camera_at(glm::vec3(0, 0, 5), 0.1f); // the view is 0.5 wide at the sphere
    const Image im = render(s, tiny(16, 64, 1));
    EXPECT_NEAR(mean_red(im, 0, 0, 16, 16), 0.49, 4 * 0.0039);
}

} // namespace
} // namespace drt::test
