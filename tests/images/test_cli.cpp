// CLI tests: build/drt as a user runs it. Every valid sample file renders (validation on, exit
// 0, an EXR of the right size); every invalid one, bad option and missing file is refused with
// exit code != 0, exactly one line on stderr, and no EXR left under the requested name.
#include "image/image_io.h"
#include "images/cli.h"

#include <cmath>
#include <cstdio>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>

namespace drt::test {
namespace {

namespace fs = std::filesystem;

const std::string data = std::string(DRT_TEST_DATA) + "/gltf/";

class ValidSample : public ::testing::TestWithParam<std::string> {};

TEST_P(ValidSample, Renders) {
    std::string out = cli_scratch(fs::path(GetParam()).stem().string() + ".exr");
    fs::remove(out);
    CliRun r = run_drt("render " + data + "valid/" + GetParam() +
                " --validate --spp 2 --width 24 --height 16 --out " + out);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("validation"), std::string::npos) << r.err;
    ASSERT_TRUE(fs::exists(out));
    Image im = read_exr(out);
    EXPECT_EQ(im.width, 24u);
    EXPECT_EQ(im.height, 16u);
    for (float v : im.rgba) ASSERT_TRUE(std::isfinite(v));
}

INSTANTIATE_TEST_SUITE_P(
    Khronos, ValidSample,
    ::testing::Values("Triangle.gltf", "TriangleWithoutIndices.gltf", "SimpleMeshes.gltf",
                      "Box.gltf", "BoxVertexColors.gltf", "AnimatedTriangle.gltf",
                      "BoxAnimated.gltf", "Cameras.gltf", "BoxTextured.gltf", "SimpleSkin.gltf",
                      "SimpleMorph.gltf", "SimpleSparseAccessor.gltf",
                      // The validator calls these two only warnings: they render.
                      "../invalid/accessor_unknown_type.gltf",
                      "../invalid/mesh_primitive_no_position.gltf"),
    [](const auto& info) {
        std::string n = fs::path(info.param).stem().string();
        for (char& c : n)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        return n;
    });

TEST(Cli, IgnoredFeaturesAreWarnedOnOneLine) {
    std::string out = cli_scratch("skinned.exr");
    CliRun r = run_drt("render " + data + "valid/SimpleSkin.gltf --spp 1 --width 8 --out " + out);
    EXPECT_EQ(r.code, 0);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("drt: warning:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("skin"), std::string::npos) << r.err;
}

class InvalidSample : public ::testing::TestWithParam<std::string> {};

TEST_P(InvalidSample, IsRefusedCleanly) {
    std::string out = cli_scratch("invalid.exr");
    expect_refusal("render " + data + "invalid/" + GetParam() + " --spp 1 --width 8 --out " + out,
                   out);
}

INSTANTIATE_TEST_SUITE_P(
    KhronosValidator, InvalidSample,
    ::testing::Values(
        "KHR_lights_punctual_light_spot_invalid_angles.gltf",
        "accessor_byteoffset_no_bufferview.gltf", "accessor_empty_object.gltf",
        "asset_1_0_version.gltf", "asset_empty.gltf", "asset_invalid_version.gltf",
        "buffer_empty_object.gltf", "buffer_invalid_object.gltf", "buffer_invalid_uri_data.gltf",
        "buffer_invalid_uri_data_bytelength.gltf", "buffer_invalid_uri_data_mime.gltf",
        "buffer_view_empty_object.gltf", "buffer_view_invalid_length.gltf",
        "buffer_view_invalid_stride_too_big.gltf", "buffer_view_invalid_stride_wrong_target.gltf",
        "buffer_view_unresolved_buffer.gltf", "buffer_zero_bytelength.gltf",
        "gltf_invalid_extensions_arrays.gltf", "gltf_undefined_used_extensions.gltf",
        "image_invalid_data_uri.gltf", "mesh_indices_invalid_format.gltf",
        "mesh_position_accessor_invalid_format.gltf", "mesh_unresolved_indices.gltf",
        "node_node_loop.gltf", "node_node_loop_scene.gltf", "node_node_parent_override.gltf",
        "node_unresolved_child_node.gltf", "node_unresolved_mesh.gltf"),
    [](const auto& info) {
        std::string n = fs::path(info.param).stem().string();
        for (char& c : n)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        return n;
    });

TEST(Cli, BadInputIsRefusedWithOneLine) {
    std::string out = cli_scratch("bad.exr");
    std::string ok = data + "valid/Triangle.gltf";
    std::string tail = " --out " + out;
    expect_refusal("render /nonexistent/scene.gltf" + tail, out);
    expect_refusal("render " + std::string(DRT_TEST_DATA) + "/gltf/SOURCES.md" + tail, out);
    expect_refusal("render " + data + "drt/malformed.gltf" + tail, out);
    expect_refusal("render " + data + "drt/nan_position.gltf" + tail, out);
    expect_refusal("render " + data + "drt/index_out_of_range.gltf" + tail, out);
    expect_refusal("render " + ok + " --spp 0" + tail, out);
    expect_refusal("render " + ok + " --spp many" + tail, out);
    expect_refusal("render " + ok + " --spp -4" + tail, out);
    expect_refusal("render " + ok + " --spp 2000000" + tail, out);
    expect_refusal("render " + ok + " --width 0" + tail, out);
    expect_refusal("render " + ok + " --height 99999" + tail, out);
    expect_refusal("render " + ok + " --sampler fancy" + tail, out);
    // 16384^2 pixels need 8 GiB of accumulation: more than a storage buffer may hold.
    expect_refusal("render " + ok + " --width 16384 --height 16384" + tail, out);
    expect_refusal("render " + ok + " --sampler regular --spp 8" + tail, out);
    expect_refusal("render " + ok + " --max-bounces 100000" + tail, out);
    expect_refusal("render " + ok + " --camera nosuchcamera" + tail, out);
    expect_refusal("render " + ok + " --device nosuchdevice" + tail, out);
    expect_refusal("render " + ok + " --frobnicate" + tail, out);
    expect_refusal("render " + ok, out); // no --out
    expect_refusal("render " + ok + " --out /nonexistent/dir/x.exr", "/nonexistent/dir/x.exr");
    expect_refusal("paint " + ok + tail, out);
    expect_refusal("", out);
}

TEST(Cli, StatsJsonHasTheContractFields) {
    std::string out = cli_scratch("stats.exr"), stats = cli_scratch("stats.json");
    CliRun r = run_drt("render " + data + "valid/Box.gltf --spp 4 --width 16 --height 8 --out " + out +
                " --stats " + stats);
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream f(stats);
    std::stringstream ss;
    ss << f.rdbuf();
    std::string j = ss.str();
    for (const char* key : {"\"width\": 16", "\"height\": 8", "\"spp\": 4", "\"sampler\": \"jittered\"",
                            "\"seconds_render\"", "\"seconds_total\"", "\"primary_rays\": 512",
                            "\"rays_total\"", "\"device\""})
        EXPECT_NE(j.find(key), std::string::npos) << key << " missing in " << j;
}

TEST(Cli, InfoDescribesTheScene) {
    CliRun r = run_drt("info " + data + "valid/Box.gltf");
    EXPECT_EQ(r.code, 0) << r.err;
}

TEST(Cli, InfoListsTexturesAndSaysOnceThatOcclusionIsNotUsed) {
    // BoxTextured (data URIs only) with an occlusionTexture added: no warning, and drt info
    // lists the texture, its size and user, and the occlusion note.
    std::ifstream in(data + "valid/BoxTextured.gltf");
    std::stringstream text;
    text << in.rdbuf();
    std::string gltf = text.str();
    const size_t at = gltf.find("\"pbrMetallicRoughness\"");
    ASSERT_NE(at, std::string::npos);
    gltf.insert(at, "\"occlusionTexture\": {\"index\": 0}, ");
    const std::string path = cli_scratch("occluded.gltf");
    std::ofstream(path) << gltf;
    CliRun r = run_drt("info " + path);
    EXPECT_EQ(r.code, 0);
    EXPECT_EQ(r.err, "");
    const std::stringstream o(r.out);
    for (const char* want : {"textures     1 used", "211 x 211, bilinear", "used by",
                             ".baseColor", "occlusionTexture not used", "features"})
        EXPECT_NE(o.str().find(want), std::string::npos) << want << " missing in " << o.str();
}

} // namespace
} // namespace drt::test
