// test_quantization.cpp — KHR_mesh_quantization (host/scene/meshes.cpp): POSITION, NORMAL,
// TANGENT and TEXCOORD_0 as 8- and 16-bit integers load as the floats they stand for, and only
// in a file that declares the extension; a type the extension does not allow is refused.
#include "scene/gltf.h"
#include "textured_gltf.h"

#include <gtest/gtest.h>
#include <cstring>

namespace {

using drt::Scene;
using drt::test::json;

using drt::test::kPixels;

Scene load_doc(const json& doc) { return drt::test::load_json(doc, "quantized.gltf"); }

std::string refusal(const json& doc) {
    try {
        load_doc(doc);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

// The default quad of textured_gltf.h (corners (+-1, 0, +-1), normal +Y, UVs 0 and 1, tangent
// (1, 0, 0, 1)), textured and normal-mapped so that its UVs and tangents are kept.
json float_quad() {
    drt::test::Quad q;
    q.tangents = true;
    json doc = drt::test::quads_gltf({q});
    doc["images"] = {{{"uri", drt::test::png_data_uri(2, 2, kPixels)}}};
    doc["textures"] = {{{"source", 0}}};
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    doc["materials"][0]["normalTexture"] = {{"index", 0}};
    return doc;
}

// The same quad with its attributes as the extension's integers, in a second buffer: POSITION
// as bytes (the corners are whole numbers), NORMAL and TANGENT as normalized bytes (127 is 1),
// TEXCOORD_0 as normalized signed shorts (32767 is 1), none of them core glTF types.
json quantized_quad(bool declared) {
    json doc = float_quad();
    std::vector<uint8_t> bin;
    // Each vertex's bytes padded to 4, as the extension requires: byteStride 4 throughout.
    auto add = [&](const void* data, size_t bytes, int component, bool normalized,
                   const char* type, size_t count) {
        const size_t offset = bin.size();
        const auto* p = static_cast<const uint8_t*>(data);
        bin.insert(bin.end(), p, p + bytes);
        doc["bufferViews"].push_back(
            {{"buffer", 1}, {"byteOffset", offset}, {"byteLength", bytes}, {"byteStride", 4}});
        json a = {{"bufferView", doc["bufferViews"].size() - 1}, {"componentType", component},
                  {"count", count}, {"type", type}};
        if (normalized) a["normalized"] = true;
        doc["accessors"].push_back(a);
        return doc["accessors"].size() - 1;
    };
    // Corners: corner, +a, +a+b, +b of (-1, 0, 1) + s (2, 0, 0) + t (0, 0, -2), UVs (0,1) (1,1)
    // (1,0) (0,0).
    const int8_t pos[16] = {-1, 0, 1, 0, 1, 0, 1, 0, 1, 0, -1, 0, -1, 0, -1, 0};
    const int8_t nor[16] = {0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0, 0};
    const int8_t tan[16] = {127, 0, 0, 127, 127, 0, 0, 127, 127, 0, 0, 127, 127, 0, 0, 127};
    const int16_t uv[8] = {0, 32767, 32767, 32767, 32767, 0, 0, 0};
    json& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
    attributes["POSITION"] = add(pos, sizeof pos, 5120, false, "VEC3", 4);
    doc["accessors"].back()["min"] = {-1, 0, -1};
    doc["accessors"].back()["max"] = {1, 0, 1};
    attributes["NORMAL"] = add(nor, sizeof nor, 5120, true, "VEC3", 4);
    attributes["TANGENT"] = add(tan, sizeof tan, 5120, true, "VEC4", 4);
    attributes["TEXCOORD_0"] = add(uv, sizeof uv, 5122, true, "VEC2", 4);
    doc["buffers"].push_back({{"byteLength", bin.size()},
                              {"uri", "data:application/octet-stream;base64," +
                                          drt::test::base64(bin)}});
    if (declared) {
        doc["extensionsUsed"] = {"KHR_mesh_quantization"};
        doc["extensionsRequired"] = {"KHR_mesh_quantization"};
    }
    return doc;
}

TEST(GltfQuantization, IntegerAttributesLoadAsTheFloatsTheyStandFor) {
    const Scene f = load_doc(float_quad()), q = load_doc(quantized_quad(true));
    EXPECT_TRUE(q.warnings.empty()) << q.warnings[0];
    ASSERT_EQ(q.triangles.size(), f.triangles.size());
    ASSERT_EQ(q.attributes.size(), f.attributes.size());
    for (size_t t = 0; t < f.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(q.triangles[t].p[k], f.triangles[t].p[k]) << t << " " << k;
            EXPECT_EQ(q.triangles[t].n[k], f.triangles[t].n[k]) << t << " " << k;
            const drt::TriangleAttributes &qa = q.attributes[q.triangles[t].attributes],
                                          &fa = f.attributes[f.triangles[t].attributes];
            EXPECT_EQ(qa.uv[0][k], fa.uv[0][k]) << t << " " << k;
            EXPECT_EQ(qa.tangent[k], fa.tangent[k]) << t << " " << k;
        }
}

TEST(GltfQuantization, OnlyAFileThatDeclaresTheExtensionMayQuantize) {
    // Undeclared, the same bytes are a type error that names the extension (the first
    // attribute in name order is NORMAL).
    EXPECT_NE(refusal(quantized_quad(false)).find("NORMAL must be VEC3 FLOAT "
                                                  "(KHR_mesh_quantization allows more)"),
              std::string::npos)
        << refusal(quantized_quad(false));
    // Declared, normals must still be normalized: a plain byte normal is refused.
    json doc = quantized_quad(true);
    const size_t normal = doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"];
    doc["accessors"][normal].erase("normalized");
    EXPECT_NE(refusal(doc).find("NORMAL must be VEC3 FLOAT or normalized byte/short"),
              std::string::npos)
        << refusal(doc);
}

} // namespace
