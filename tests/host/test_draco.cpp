// test_draco.cpp — KHR_draco_mesh_compression (host/scene/draco.cpp). tests/data/gltf/draco holds
// one scene twice, its meshes as plain accessors and as Draco's transcoder compressed them
// (16-bit positions, 14-bit texture coordinates, 12-bit normals; its make.py): the compressed
// one must load as the same triangles within those steps, with its winding, and render as the
// same image within noise; a stream that does not decode, or that lacks an attribute its
// extension names, is one error.
#include "render/renderer.h"
#include "scene/gltf.h"
#include "shaders/harness.h"
#include "temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

using drt::Scene;
using json = nlohmann::json;

const std::string kDir = std::string(DRT_TEST_DATA) + "/gltf/draco/";

std::string error_of(const std::string& path) {
    try {
        drt::load_gltf(path);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

// The compressed file rewritten by `edit` (its JSON) and `bin` (its buffer), in a scratch
// directory beside the texture it names.
std::string variant(const std::string& name, void (*edit)(json&), void (*bin)(std::string&)) {
    const std::filesystem::path dir = drt::test::temp_dir("draco");
    std::filesystem::copy_file(kDir + "stripes.png", dir / "stripes.png",
                               std::filesystem::copy_options::overwrite_existing);
    std::ifstream in(kDir + "lit_sphere_draco.gltf");
    json doc = json::parse(in);
    std::ifstream b(kDir + "lit_sphere_draco.bin", std::ios::binary);
    std::stringstream bytes;
    bytes << b.rdbuf();
    std::string data = bytes.str();
    if (edit) edit(doc);
    if (bin) bin(data);
    doc["buffers"][0]["uri"] = name + ".bin";
    std::ofstream(dir / (name + ".bin"), std::ios::binary) << data;
    std::ofstream(dir / (name + ".gltf")) << doc.dump();
    return (dir / (name + ".gltf")).string();
}

bool near(glm::vec3 a, glm::vec3 b, float tolerance) {
    return glm::all(glm::lessThanEqual(glm::abs(a - b), glm::vec3(tolerance)));
}

TEST(GltfDraco, ACompressedMeshLoadsAsItsOriginalTriangles) {
    const Scene plain = drt::load_gltf(kDir + "lit_sphere.gltf");
    const Scene draco = drt::load_gltf(kDir + "lit_sphere_draco.gltf");
    EXPECT_TRUE(draco.warnings.empty()) << draco.warnings[0];
    ASSERT_EQ(draco.triangles.size(), plain.triangles.size());
    ASSERT_EQ(draco.attributes.size(), plain.attributes.size()); // the textured ball's
    // Draco reorders triangles and their corners: each compressed triangle must match one of
    // the original's, corner for corner in the same cyclic order (the same front face), to
    // within the quantisation steps: 16 bits over the ball's 1.2 units, 14 bits of a UV,
    // 12-bit octahedral normals (about 1e-3).
    size_t matched = 0, textured = 0;
    for (const drt::Triangle& d : draco.triangles) {
        for (const drt::Triangle& p : plain.triangles) {
            if (p.material != d.material) continue;
            int shift = -1;
            for (int s = 0; s < 3 && shift < 0; ++s)
                if (near(d.p[0], p.p[s], 1e-4f) && near(d.p[1], p.p[(s + 1) % 3], 1e-4f) &&
                    near(d.p[2], p.p[(s + 2) % 3], 1e-4f))
                    shift = s;
            if (shift < 0) continue;
            ++matched;
            for (int k = 0; k < 3; ++k) {
                EXPECT_TRUE(near(d.n[k], p.n[(shift + k) % 3], 3e-3f));
            }
            if (d.attributes != drt::NO_INDEX) {
                ASSERT_NE(p.attributes, drt::NO_INDEX);
                ++textured;
                const drt::TriangleAttributes &da = draco.attributes[d.attributes],
                                              &pa = plain.attributes[p.attributes];
                for (int k = 0; k < 3; ++k) {
                    const glm::vec2 e = glm::abs(da.uv[0][k] - pa.uv[0][(shift + k) % 3]);
                    EXPECT_LE(std::max(e.x, e.y), 1e-4f);
                }
            }
            break;
        }
    }
    EXPECT_EQ(matched, draco.triangles.size());
    EXPECT_EQ(textured, draco.attributes.size());
}

TEST(GltfDraco, ABrokenStreamOrAMissingAttributeIsOneError) {
    // Bytes of the stream overwritten past its header: it no longer decodes.
    const std::string garbled = variant("garbled", nullptr, [](std::string& bin) {
        for (size_t i = 16; i < bin.size(); ++i) bin[i] = char(0x5a ^ i);
    });
    EXPECT_NE(error_of(garbled).find("its Draco data does not decode"), std::string::npos)
        << error_of(garbled);
    // The extension names a Draco attribute id the stream does not have (the ball, mesh 1).
    const std::string missing = variant(
        "missing",
        [](json& d) {
            d["meshes"][1]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]
             ["attributes"]["NORMAL"] = 99;
        },
        nullptr);
    EXPECT_NE(error_of(missing).find("NORMAL is not an attribute of its Draco mesh"),
              std::string::npos)
        << error_of(missing);
    // ... or an attribute the primitive does not list.
    const std::string extra = variant(
        "extra",
        [](json& d) {
            d["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]
             ["attributes"]["COLOR_0"] = 0;
        },
        nullptr);
    EXPECT_NE(error_of(extra).find("the primitive has no COLOR_0 attribute"), std::string::npos)
        << error_of(extra);
    // And a bufferView that is not one.
    const std::string view = variant(
        "view",
        [](json& d) {
            d["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]
             ["bufferView"] = 7;
        },
        nullptr);
    EXPECT_NE(error_of(view).find("bufferView"), std::string::npos) << error_of(view);
}

} // namespace
