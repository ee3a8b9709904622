// test_textures.cpp — the loader's textures (host/scene/textures.cpp, materials.cpp, meshes.cpp):
// images embedded as data URIs, in external files and in a GLB buffer view, PNG and JPEG,
// decoded to the exact (PNG) or nearly exact (JPEG) texels; samplers and KHR_texture_transform
// as the slot's matrix; a missing or broken image as one warning naming it, with the material
// on its factors; vertex attributes and generated tangents (a known quad's); the packed
// tables (host/render/textures.cpp).
#include "render/flatten.h"
#include "scene/gltf.h"
#include "temp_dir.h"
#include "textured_gltf.h"

#include <gtest/gtest.h>
#include <webp/encode.h>

#include <cmath>
#include <fstream>
#include <numbers>

namespace {

using drt::Scene;
using drt::test::json;
using drt::test::Quad;

using drt::test::kPixels; // 2 x 2: red, green / blue, white with alpha 128 (row 0 at the top)

Scene load_doc(const json& doc) { return drt::test::load_json(doc, "textured.gltf"); }

Scene load_file(const json& doc, const std::string& name) {
    const std::string path = drt::test::temp_path("textures", name);
    std::ofstream(path) << doc.dump();
    return drt::load_gltf(path);
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// One quad whose material 0 has a base colour texture of image 0.
json textured_quad(const json& image) {
    json doc = drt::test::quads_gltf({Quad{}});
    doc["images"] = {image};
    doc["textures"] = {{{"source", 0}}};
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    return doc;
}

// A lossless WebP of w x h RGBA texels as a data URI (libwebp's encoder, which keeps every
// byte of a texel whose alpha is not 0).
std::string webp_data_uri(int w, int h, const std::vector<uint8_t>& rgba) {
    uint8_t* out = nullptr;
    const size_t n = WebPEncodeLosslessRGBA(rgba.data(), w, h, w * 4, &out);
    std::vector<uint8_t> bytes(out, out + n);
    WebPFree(out);
    return "data:image/webp;base64," + drt::test::base64(bytes);
}

TEST(GltfTextures, AWebPImageOfEXTTextureWebpIsUsedBeforeTheCoreFallback) {
    // EXT_texture_webp: the texture's WebP (image 1) wins over its core PNG source (image 0,
    // other texels), the fallback for viewers without WebP.
    const std::vector<uint8_t> other(16, 99);
    json doc = textured_quad({{"uri", drt::test::png_data_uri(2, 2, other)}});
    doc["images"].push_back({{"uri", webp_data_uri(2, 2, kPixels)}, {"mimeType", "image/webp"}});
    doc["extensionsUsed"] = {"EXT_texture_webp"};
    doc["textures"][0]["extensions"] = {{"EXT_texture_webp", {{"source", 1}}}};
    const Scene s = load_doc(doc);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].image, 1u);
    EXPECT_EQ(s.images[1].width, 2u);
    EXPECT_EQ(s.images[1].rgba, kPixels);
    // WebP alone, the extension required: no core source at all.
    doc["textures"][0].erase("source");
    doc["extensionsRequired"] = {"EXT_texture_webp"};
    EXPECT_EQ(load_doc(doc).textures[0].image, 1u);
    // A damaged WebP is one warning, and the material keeps its factors.
    std::string uri = doc["images"][1]["uri"];
    uri.replace(uri.size() - 12, 8, "AAAAAAAA");
    doc["images"][1]["uri"] = uri;
    const Scene damaged = load_doc(doc);
    ASSERT_EQ(damaged.warnings.size(), 1u);
    EXPECT_NE(damaged.warnings[0].find("WebP"), std::string::npos) << damaged.warnings[0];
    EXPECT_FALSE(damaged.materials[1].base_color_texture.used());
    // The extension's source must be an image.
    doc["textures"][0]["extensions"]["EXT_texture_webp"]["source"] = 5;
    std::string message;
    try {
        load_doc(doc);
    } catch (const std::exception& e) {
        message = e.what();
    }
    EXPECT_NE(message.find("EXT_texture_webp.source"), std::string::npos) << message;
}

TEST(GltfTextures, EmbeddedPngDecodesToItsTexels) {
    const Scene s = load_doc(textured_quad({{"uri", drt::test::png_data_uri(2, 2, kPixels)}}));
    EXPECT_TRUE(s.warnings.empty());
    ASSERT_EQ(s.images.size(), 1u);
    EXPECT_EQ(s.images[0].width, 2u);
    EXPECT_EQ(s.images[0].height, 2u);
    EXPECT_EQ(s.images[0].rgba, kPixels);
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].wrap_s, drt::WRAP_REPEAT); // no sampler: repeat, bilinear
    EXPECT_FALSE(s.textures[0].nearest);
    const drt::Material& m = s.materials[1];
    EXPECT_TRUE(m.base_color_texture.used());
    EXPECT_EQ(m.base_color_texture.texture, 0u);
    // The quad's triangles carry their UVs.
    ASSERT_EQ(s.triangles.size(), 2u);
    ASSERT_NE(s.triangles[0].attributes, drt::NO_INDEX);
    const drt::TriangleAttributes& a = s.attributes[s.triangles[0].attributes];
    EXPECT_EQ(a.uv[0][0], glm::vec2(0, 1));
    EXPECT_EQ(a.uv[0][1], glm::vec2(1, 1));
    EXPECT_EQ(a.uv[0][2], glm::vec2(1, 0));
    EXPECT_EQ(a.color[0], glm::vec4(1.0f));
}

TEST(GltfTextures, ExternalPngAndJpegFilesDecode) {
    const std::string dir = drt::test::temp_dir("textures").string();
    write_bytes(dir + "/checker.png", drt::test::png(2, 2, kPixels));
    // A uniform JPEG decodes to its colour within the codec's rounding.
    std::vector<uint8_t> grey(8 * 8 * 4);
    for (size_t i = 0; i < grey.size(); i += 4) grey[i] = 200, grey[i + 1] = 100, grey[i + 2] = 50, grey[i + 3] = 255;
    write_bytes(dir + "/grey.jpg", drt::test::jpeg(8, 8, grey));
    json doc = textured_quad({{"uri", "checker.png"}});
    doc["images"].push_back({{"uri", "grey.jpg"}});
    doc["textures"].push_back({{"source", 1}});
    doc["materials"][0]["emissiveTexture"] = {{"index", 1}};
    const Scene s = load_file(doc, "external.gltf");
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    ASSERT_EQ(s.images.size(), 2u);
    EXPECT_EQ(s.images[0].rgba, kPixels);
    ASSERT_EQ(s.images[1].width, 8u);
    for (size_t i = 0; i < s.images[1].rgba.size(); ++i)
        EXPECT_NEAR(int(s.images[1].rgba[i]), int(grey[i]), 3) << i;
    EXPECT_TRUE(s.materials[1].emissive_texture.used());
}

TEST(GltfTextures, GlbBufferViewImageDecodes) {
    // A GLB whose binary chunk holds the mesh data and the PNG; the image names its view.
    json doc = textured_quad({{"bufferView", 0}, {"mimeType", "image/png"}});
    // Move the data URI buffer's bytes into the BIN chunk, after the PNG.
    const std::vector<uint8_t> image = drt::test::png(2, 2, kPixels);
    std::vector<uint8_t> bin = image;
    while (bin.size() % 4) bin.push_back(0);
    const size_t mesh_at = bin.size();
    std::string uri = doc["buffers"][0]["uri"];
    {
        // Decode the base64 the helper wrote (the mesh data).
        std::string b64 = uri.substr(uri.find(',') + 1);
        auto val = [](char c) -> int {
            if (c >= 'A' && c <= 'Z') return c - 'A';
            if (c >= 'a' && c <= 'z') return c - 'a' + 26;
            if (c >= '0' && c <= '9') return c - '0' + 52;
            return c == '+' ? 62 : c == '/' ? 63 : -1;
        };
        uint32_t acc = 0;
        int bits = 0;
        for (char c : b64) {
            int v = val(c);
            if (v < 0) break;
            acc = acc << 6 | uint32_t(v);
            bits += 6;
            if (bits >= 8) {
                bits -= 8;
                bin.push_back(uint8_t(acc >> bits));
            }
        }
    }
    for (auto& v : doc["bufferViews"]) v["byteOffset"] = v["byteOffset"].get<size_t>() + mesh_at;
    const json image_view = json::object({{"buffer", 0}, {"byteOffset", 0}, {"byteLength", image.size()}});
    doc["bufferViews"].insert(doc["bufferViews"].begin(), image_view);
    for (auto& a : doc["accessors"]) a["bufferView"] = a["bufferView"].get<int>() + 1;
    doc["buffers"] = {{{"byteLength", bin.size()}}};
    std::string text = doc.dump();
    while (text.size() % 4) text += ' ';
    while (bin.size() % 4) bin.push_back(0);
    std::vector<uint8_t> glb;
    auto u32 = [&](uint32_t v) {
        for (int i = 0; i < 4; ++i) glb.push_back(uint8_t(v >> (8 * i)));
    };
    u32(0x46546C67u);
    u32(2);
    u32(uint32_t(12 + 8 + text.size() + 8 + bin.size()));
    u32(uint32_t(text.size()));
    u32(0x4E4F534Au);
    glb.insert(glb.end(), text.begin(), text.end());
    u32(uint32_t(bin.size()));
    u32(0x004E4942u);
    glb.insert(glb.end(), bin.begin(), bin.end());
    const Scene s = drt::load_gltf_memory(glb, "textured.glb");
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    ASSERT_EQ(s.images.size(), 1u);
    EXPECT_EQ(s.images[0].rgba, kPixels);
    EXPECT_EQ(s.triangles.size(), 2u);
}

TEST(GltfTextures, MissingOrBrokenImageIsOneWarningAndTheFactorsStay) {
    json doc = textured_quad({{"uri", "missing.png"}, {"name", "albedo"}});
    doc["images"].push_back({{"uri", "data:image/png;base64,AAAA"}});
    doc["textures"].push_back({{"source", 1}});
    doc["materials"][0]["emissiveTexture"] = {{"index", 1}};
    doc["materials"][0]["emissiveFactor"] = {1.0, 1.0, 1.0};
    const Scene s = load_file(doc, "missing.gltf");
    ASSERT_EQ(s.warnings.size(), 2u) << s.warnings[0];
    EXPECT_EQ(s.warnings[0], "image 'albedo' cannot be read; its materials use their factors");
    EXPECT_EQ(s.warnings[1].rfind("image 1 cannot be decoded (", 0), 0u) << s.warnings[1];
    EXPECT_FALSE(s.materials[1].base_color_texture.used());
    EXPECT_FALSE(s.materials[1].emissive_texture.used());
    EXPECT_EQ(s.materials[1].emission, glm::vec3(1.0f));
    // Nothing textured is left: the packed scene has no texture tables at all.
    const drt::FlatScene flat = drt::flatten(s);
    EXPECT_TRUE(flat.texels.empty());
    EXPECT_TRUE(flat.material_textures.empty());
}

TEST(GltfTextures, SamplerAndTextureTransformBecomeTheSlot) {
    json doc = textured_quad({{"uri", drt::test::png_data_uri(2, 2, kPixels)}});
    doc["samplers"] = {{{"magFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33648}}};
    doc["textures"][0]["sampler"] = 0;
    doc["extensionsUsed"] = {"KHR_texture_transform"};
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
        {"KHR_texture_transform",
         {{"offset", {0.25, 0.5}}, {"rotation", std::numbers::pi / 2}, {"scale", {2.0, 3.0}},
          {"texCoord", 1}}}};
    const Scene s = load_doc(doc);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    EXPECT_EQ(s.textures[0].wrap_s, drt::WRAP_CLAMP);
    EXPECT_EQ(s.textures[0].wrap_t, drt::WRAP_MIRROR);
    EXPECT_TRUE(s.textures[0].nearest);
    const drt::TextureSlot& slot = s.materials[1].base_color_texture;
    EXPECT_EQ(slot.texcoord, 1u);
    // T R S at 90 degrees, R: (u, v) -> (v, -u): (u, v) -> (3 v + 0.25, -2 u + 0.5).
    const glm::vec2 uv(0.1f, 0.2f);
    const glm::vec2 got = slot.transform * glm::vec3(uv, 1.0f);
    EXPECT_NEAR(got.x, 3.0f * 0.2f + 0.25f, 1e-6f);
    EXPECT_NEAR(got.y, -2.0f * 0.1f + 0.5f, 1e-6f);
}

TEST(GltfTextures, TextureTransformFollowsTheExtensionsExample) {
    // KHR_texture_transform's README: offset [0, 1], rotation pi/2, scale [0.5, 0.5] "utilizes
    // only the lower left quadrant of the source image, rotated clockwise 90 degrees".
    json doc = textured_quad({{"uri", drt::test::png_data_uri(2, 2, kPixels)}});
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
        {"KHR_texture_transform",
         {{"offset", {0.0, 1.0}}, {"rotation", 1.57079632679}, {"scale", {0.5, 0.5}}}}};
    const glm::mat3x2 t = load_doc(doc).materials[1].base_color_texture.transform;
    auto at = [&](float u, float v) { return t * glm::vec3(u, v, 1.0f); };
    const glm::vec2 corners[4][2] = {{{0, 0}, {0, 1}}, {{1, 0}, {0, 0.5f}},
                                     {{0, 1}, {0.5f, 1}}, {{1, 1}, {0.5f, 0.5f}}};
    for (const auto& [from, to] : corners) {
        EXPECT_NEAR(at(from.x, from.y).x, to.x, 1e-6f) << from.x << "," << from.y;
        EXPECT_NEAR(at(from.x, from.y).y, to.y, 1e-6f) << from.x << "," << from.y;
    }
}

TEST(GltfTextures, GeneratedTangentOfAnUprightQuadIsAlongUWithHandednessOne) {
    // The default quad: y = 0 facing +Y, its image upright seen from above with -Z up, so u
    // runs along +X and the image's up (-v) along -Z = N x T: tangent (1, 0, 0, +1).
    json doc = textured_quad({{"uri", drt::test::png_data_uri(2, 2, kPixels)}});
    doc["materials"][0]["normalTexture"] = {{"index", 0}, {"scale", 0.5}};
    const Scene s = load_doc(doc);
    EXPECT_EQ(s.materials[1].normal_scale, 0.5f);
    ASSERT_EQ(s.attributes.size(), 2u);
    for (const drt::TriangleAttributes& a : s.attributes)
        for (const glm::vec4& t : a.tangent) {
            EXPECT_NEAR(t.x, 1.0f, 1e-6f);
            EXPECT_NEAR(t.y, 0.0f, 1e-6f);
            EXPECT_NEAR(t.z, 0.0f, 1e-6f);
            EXPECT_EQ(t.w, 1.0f);
        }
    // With a normal map the flattened scene has its tangent table, by triangle, as loaded.
    const drt::FlatScene flat = drt::flatten(s);
    ASSERT_EQ(flat.tangents.size(), s.triangles.size());
    EXPECT_EQ(flat.tangents[0].c1, s.attributes[s.triangles[0].attributes].tangent[1]);
    // Mirrored UVs (u running along -X) flip the handedness, not the normal.
    Quad mirrored;
    mirrored.uv[0] = {1, 1}, mirrored.uv[1] = {0, 1}, mirrored.uv[2] = {0, 0}, mirrored.uv[3] = {1, 0};
    json doc2 = drt::test::quads_gltf({mirrored});
    doc2["images"] = doc["images"];
    doc2["textures"] = doc["textures"];
    doc2["materials"][0]["normalTexture"] = {{"index", 0}};
    const Scene m = load_doc(doc2);
    ASSERT_EQ(m.attributes.size(), 2u);
    const glm::vec4 t = m.attributes[0].tangent[0];
    EXPECT_NEAR(t.x, -1.0f, 1e-6f);
    EXPECT_EQ(t.w, -1.0f);
}

TEST(GltfTextures, GeneratedTangentsTurnWithTheNormalTexturesTransform) {
    // The normal texture read through KHR_texture_transform rotated pi/2: u' = v, v' = -u (the
    // extension's R, as above), so u' runs along +Z on the default quad (v does) and the
    // image's up (-v' = +u) along +X = N x T: the tangent frame turns with the texture,
    // handedness one (a rotation keeps it). The base-colour texture's transform has no say.
    json doc = textured_quad({{"uri", drt::test::png_data_uri(2, 2, kPixels)}});
    doc["extensionsUsed"] = {"KHR_texture_transform"};
    doc["materials"][0]["normalTexture"] = {
        {"index", 0},
        {"extensions", {{"KHR_texture_transform", {{"rotation", std::numbers::pi / 2}}}}}};
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
        {"KHR_texture_transform", {{"rotation", std::numbers::pi}, {"scale", {-1.0, 2.0}}}}};
    const Scene s = load_doc(doc);
    ASSERT_EQ(s.attributes.size(), 2u);
    for (const drt::TriangleAttributes& a : s.attributes)
        for (const glm::vec4& t : a.tangent) {
            EXPECT_NEAR(t.x, 0.0f, 1e-6f);
            EXPECT_NEAR(t.y, 0.0f, 1e-6f);
            EXPECT_NEAR(t.z, 1.0f, 1e-6f);
            EXPECT_EQ(t.w, 1.0f);
        }
    // A flip (scale -1 in u') mirrors the frame: u' along -X, handedness -1.
    doc["materials"][0]["normalTexture"]["extensions"] = {
        {"KHR_texture_transform", {{"scale", {-1.0, 1.0}}}}};
    const glm::vec4 t = load_doc(doc).attributes[0].tangent[0];
    EXPECT_NEAR(t.x, -1.0f, 1e-6f);
    EXPECT_EQ(t.w, -1.0f);
}

TEST(GltfTextures, FileTangentsAndColoursAreKeptAndAMirrorFlipsHandedness) {
    Quad q;
    q.tangents = true;
    q.tangent = glm::vec4(0, 0, -1, -1);
    q.colors = true;
    q.color[2] = glm::vec4(0.5f, 0.25f, 1.0f, 0.75f);
    json doc = drt::test::quads_gltf({q});
    const Scene s = load_doc(doc);
    // COLOR_0 alone gives the triangles their attributes (tangents kept as the file has them).
    ASSERT_EQ(s.attributes.size(), 2u);
    EXPECT_EQ(s.attributes[0].tangent[0], glm::vec4(0, 0, -1, -1));
    EXPECT_EQ(s.attributes[0].color[2], glm::vec4(0.5f, 0.25f, 1.0f, 0.75f));
    // Under a node mirrored in x the tangent stays a unit vector and its handedness flips.
    doc["nodes"][0]["scale"] = {-1.0, 1.0, 1.0};
    const Scene m = load_doc(doc);
    EXPECT_EQ(m.attributes[0].tangent[0].w, 1.0f);
}

TEST(GltfTextures, PackedTexelsAndSlotsFollowTheScene) {
    json doc = textured_quad({{"uri", drt::test::png_data_uri(2, 2, kPixels)}});
    doc["samplers"] = {{{"magFilter", 9728}, {"wrapS", 33071}}};
    doc["textures"].push_back({{"source", 0}, {"sampler", 0}}); // the same image again
    doc["materials"][0]["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {{"index", 1}};
    const drt::FlatScene flat = drt::flatten(load_doc(doc));
    ASSERT_EQ(flat.textures.size(), 2u);
    ASSERT_EQ(flat.texels.size(), 4u); // one image, packed once
    EXPECT_EQ(flat.texels[0], 0xff0000ffu); // R in the low byte
    EXPECT_EQ(flat.texels[3], 0x80ffffffu);
    EXPECT_EQ(flat.textures[0].offset, flat.textures[1].offset);
    EXPECT_EQ(flat.textures[1].flags, drt::gpu::TEXTURE_WRAP_CLAMP | drt::gpu::TEXTURE_NEAREST);
    ASSERT_EQ(flat.material_textures.size(), 2u);
    EXPECT_EQ(flat.material_textures[0].base_color.texture, drt::gpu::NONE);
    EXPECT_EQ(flat.material_textures[1].base_color.texture, 0u);
    EXPECT_EQ(flat.material_textures[1].metallic_roughness.texture, 1u);
    // A table per attribute kind, by triangle; no tangents without a normal map.
    EXPECT_EQ(flat.uvs.size(), 2u);
    EXPECT_EQ(flat.colors.size(), 2u);
    EXPECT_EQ(flat.tangents.size(), 0u);
}

} // namespace

namespace {

TEST(GltfTextures, TheTexturedTestSceneLoadsEveryImageWithoutWarnings) {
    // tests/data/textured (make.py): external PNGs, generated tangents, KHR_texture_transform,
    // MASK, an emissive texture.
    const Scene s = drt::load_gltf(std::string(DRT_TEST_DATA) + "/textured/textured.gltf");
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    ASSERT_EQ(s.images.size(), 8u);
    for (const drt::Image8& im : s.images) EXPECT_TRUE(im.ok()) << im.name;
    // Every textured triangle has a unit tangent orthogonal to its normals (generated).
    size_t tangents = 0;
    for (const drt::Triangle& t : s.triangles) {
        if (t.attributes == drt::NO_INDEX || !s.materials[t.material].normal_texture.used()) continue;
        const drt::TriangleAttributes& a = s.attributes[t.attributes];
        for (int k = 0; k < 3; ++k) {
            if (a.tangent[k] == glm::vec4(0.0f)) continue; // a pole: no UV direction there
            EXPECT_NEAR(glm::length(glm::vec3(a.tangent[k])), 1.0f, 1e-5f);
            EXPECT_NEAR(glm::dot(glm::vec3(a.tangent[k]), t.n[k]), 0.0f, 1e-4f);
            ++tangents;
        }
    }
    EXPECT_GT(tangents, 1000u);
}

} // namespace
