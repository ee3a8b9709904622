// test_meshopt.cpp — EXT_meshopt_compression (host/scene/meshopt.cpp), written from the
// extension's specification. tests/data/gltf/meshopt holds one animated scene as gltfpack
// compressed it (attributes, triangles, the octahedral, quaternion and exponential filters) and
// its twin, every view decoded by meshoptimizer's own decoder (its make.sh): drt must load the
// two as the same scene, bit for bit. The index codec, which gltfpack did not use here, is
// checked on a stream written by hand from the specification, and broken streams are errors.
#include "scene/gltf.h"
#include "textured_gltf.h"

#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

using drt::Scene;
using drt::test::json;

const std::string kDir = std::string(DRT_TEST_DATA) + "/gltf/meshopt/";

std::string error_of(const json& doc) {
    try {
        drt::test::load_json(doc, "meshopt.gltf");
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST(GltfMeshopt, ACompressedFileLoadsAsItsReferenceDecodedTwin) {
    const Scene packed = drt::load_gltf(kDir + "lit_sphere_meshopt.gltf");
    const Scene twin = drt::load_gltf(kDir + "lit_sphere_twin.gltf");
    EXPECT_TRUE(packed.warnings.empty()) << packed.warnings[0];
    ASSERT_EQ(packed.triangles.size(), twin.triangles.size());
    ASSERT_GT(packed.triangles.size(), 200u);
    for (size_t t = 0; t < twin.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            ASSERT_EQ(packed.triangles[t].p[k], twin.triangles[t].p[k]) << t; // positions, indices
            ASSERT_EQ(packed.triangles[t].n[k], twin.triangles[t].n[k]) << t; // octahedral
        }
    ASSERT_EQ(packed.attributes.size(), twin.attributes.size());
    for (size_t a = 0; a < twin.attributes.size(); ++a)
        for (int k = 0; k < 3; ++k) ASSERT_EQ(packed.attributes[a].uv[0][k], twin.attributes[a].uv[0][k]);
    // The ball's keys over the open shutter: quaternion (rotation) and exponential
    // (translation) filtered.
    ASSERT_EQ(packed.motions.size(), 1u);
    ASSERT_EQ(twin.motions.size(), 1u);
    EXPECT_EQ(packed.motions[0].times, twin.motions[0].times);
    ASSERT_EQ(packed.motions[0].relative.size(), twin.motions[0].relative.size());
    for (size_t k = 0; k < twin.motions[0].relative.size(); ++k)
        EXPECT_EQ(packed.motions[0].relative[k], twin.motions[0].relative[k]) << k;
}

// The default quad of textured_gltf.h, its six indices [0 1 2 0 2 3] as the index codec stores
// them (Appendix A, mode 2): header 0xd1, then a varint a delta, its low bit the baseline (0
// here) and above it the zigzag-encoded delta (0: 0, +1: 2, -2: 3, +2: 4), then 4 zero bytes.
json quad_with_compressed_indices(std::vector<uint8_t> stream) {
    json doc = drt::test::quads_gltf({drt::test::Quad{}});
    const size_t indices = doc["meshes"][0]["primitives"][0]["indices"];
    const size_t view = doc["accessors"][indices]["bufferView"];
    doc["buffers"].push_back({{"byteLength", stream.size()},
                              {"uri", "data:application/octet-stream;base64," +
                                          drt::test::base64(stream)}});
    // The view's own bytes in a placeholder buffer, which has no data (the extension's
    // "fallback"): only the stream can give the indices.
    doc["buffers"].push_back(
        {{"byteLength", 12}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    doc["bufferViews"][view]["buffer"] = 2;
    doc["bufferViews"][view]["byteOffset"] = 0;
    doc["bufferViews"][view]["extensions"] = {
        {"EXT_meshopt_compression",
         {{"buffer", 1}, {"byteLength", stream.size()}, {"byteStride", 2}, {"count", 6},
          {"mode", "INDICES"}}}};
    doc["extensionsUsed"] = {"EXT_meshopt_compression"};
    return doc;
}

const std::vector<uint8_t> kQuadIndices = {0xd1, 0 << 1, 2 << 1, 2 << 1, 3 << 1, 4 << 1, 2 << 1,
                                           0, 0, 0, 0};

TEST(GltfMeshopt, TheIndexCodecDecodesAStreamWrittenFromTheSpecification) {
    const Scene plain = drt::test::load_json(drt::test::quads_gltf({drt::test::Quad{}}));
    json doc = quad_with_compressed_indices(kQuadIndices);
    const Scene packed = drt::test::load_json(doc);
    ASSERT_EQ(packed.triangles.size(), 2u);
    for (size_t t = 0; t < 2; ++t)
        for (int k = 0; k < 3; ++k) EXPECT_EQ(packed.triangles[t].p[k], plain.triangles[t].p[k]);
}

TEST(GltfMeshopt, BrokenStreamsAndLayoutsAreOneError) {
    // A stream cut short, one with bytes left over, a wrong header, a mode the extension does
    // not have, a filter its mode does not take, and counts that disagree with the view.
    std::vector<uint8_t> short_stream(kQuadIndices.begin(), kQuadIndices.end() - 6);
    EXPECT_NE(error_of(quad_with_compressed_indices(short_stream)).find("ends early"),
              std::string::npos);
    std::vector<uint8_t> long_stream = kQuadIndices;
    long_stream.insert(long_stream.begin() + 7, 4);
    EXPECT_NE(error_of(quad_with_compressed_indices(long_stream)).find("longer than it says"),
              std::string::npos);
    std::vector<uint8_t> header = kQuadIndices;
    header[0] = 0xd0;
    EXPECT_NE(error_of(quad_with_compressed_indices(header)).find("(header)"), std::string::npos);
    auto edited = [&](const char* key, const json& value) {
        json doc = quad_with_compressed_indices(kQuadIndices);
        for (json& v : doc["bufferViews"])
            if (v.contains("extensions")) v["extensions"]["EXT_meshopt_compression"][key] = value;
        return error_of(doc);
    };
    EXPECT_NE(edited("mode", "STRIPS").find("is not ATTRIBUTES, TRIANGLES or INDICES"),
              std::string::npos);
    EXPECT_NE(edited("filter", "OCTAHEDRAL").find("does not apply"), std::string::npos);
    EXPECT_NE(edited("filter", "SPHERICAL").find("is not NONE, OCTAHEDRAL"), std::string::npos);
    EXPECT_NE(edited("count", 5).find("count x byteStride is not the view's byteLength"),
              std::string::npos);
    EXPECT_NE(edited("buffer", 7).find("buffer"), std::string::npos);
}

} // namespace
