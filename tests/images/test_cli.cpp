// CLI tests: build/drt as a user runs it. Every valid sample file renders (validation on, exit
// 0, an EXR of the right size); every invalid one, bad option and missing file is refused with
// exit code != 0, exactly one line on stderr, and no EXR left under the requested name.
#include "image/image_io.h"
#include "temp_dir.h"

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

struct CliRun {
    int code;
    std::string err;
};

// Inside the process's temporary directory, removed when the tests end (tests/temp_dir.h).
std::string scratch(const std::string& name) {
    return temp_path("cli", name);
}

CliRun drt(const std::string& args) {
    std::string err = scratch("stderr.txt");
    std::string cmd = std::string(DRT_BINARY) + " " + args + " 2>" + err + " >/dev/null";
    int status = std::system(cmd.c_str());
    std::ifstream f(err);
    std::stringstream ss;
    ss << f.rdbuf();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, ss.str()};
}

int lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

void expect_refused(const std::string& args, const std::string& out) {
    fs::remove(out);
    CliRun r = drt(args);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_NE(r.code, 128) << "crashed: " << args;
    EXPECT_EQ(lines(r.err), 1) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("drt: error: ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "partial output left by " << args;
}

const std::string data = std::string(DRT_TEST_DATA) + "/gltf/";

class ValidSample : public ::testing::TestWithParam<std::string> {};

TEST_P(ValidSample, Renders) {
    std::string out = scratch(fs::path(GetParam()).stem().string() + ".exr");
    fs::remove(out);
    CliRun r = drt("render " + data + "valid/" + GetParam() +
                " --validate --spp 2 --width 24 --height 16 --out " + out);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("validation"), std::string::npos) << r.err;
    ASSERT_TRUE(fs::exists(out));
    Image im = read_exr(out);
    EXPECT_EQ(im.width, 24u);
    EXPECT_EQ(im.height, 16u);
    for (float v : im.rgba) ASSERT_TRUE(std::isfinite(v));
    // None of these has a light: the white environment lights it (docs/conventions.md,
    // "Background"), so the image is not black, and the warning says so.
    double sum = 0;
    for (size_t i = 0; i < im.rgba.size(); i += 4) sum += im.rgba[i] + im.rgba[i + 1] + im.rgba[i + 2];
    EXPECT_GT(sum, 0.0) << "a black image";
    EXPECT_NE(r.err.find("no light"), std::string::npos) << r.err;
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
    std::string out = scratch("textured.exr");
    CliRun r = drt("render " + data + "valid/BoxTextured.gltf --spp 1 --width 8 --out " + out);
    EXPECT_EQ(r.code, 0);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("drt: warning:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("textur"), std::string::npos) << r.err;
}

class InvalidSample : public ::testing::TestWithParam<std::string> {};

TEST_P(InvalidSample, IsRefusedCleanly) {
    std::string out = scratch("invalid.exr");
    expect_refused("render " + data + "invalid/" + GetParam() + " --spp 1 --width 8 --out " + out,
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
    std::string out = scratch("bad.exr");
    std::string ok = data + "valid/Triangle.gltf";
    std::string tail = " --out " + out;
    expect_refused("render /nonexistent/scene.gltf" + tail, out);
    expect_refused("render " + std::string(DRT_TEST_DATA) + "/gltf/SOURCES.md" + tail, out);
    expect_refused("render " + data + "drt/malformed.gltf" + tail, out);
    expect_refused("render " + data + "drt/nan_position.gltf" + tail, out);
    expect_refused("render " + data + "drt/index_out_of_range.gltf" + tail, out);
    expect_refused("render " + ok + " --spp 0" + tail, out);
    expect_refused("render " + ok + " --spp many" + tail, out);
    expect_refused("render " + ok + " --spp -4" + tail, out);
    expect_refused("render " + ok + " --spp 2000000" + tail, out);
    expect_refused("render " + ok + " --width 0" + tail, out);
    expect_refused("render " + ok + " --height 99999" + tail, out);
    expect_refused("render " + ok + " --sampler fancy" + tail, out);
    // 16384^2 pixels need 8 GiB of accumulation: more than a storage buffer may hold. (A
    // black background: Triangle.gltf has no light, and its warning would be a second line.)
    expect_refused("render " + ok + " --background 0,0,0 --width 16384 --height 16384" + tail, out);
    expect_refused("render " + ok + " --sampler regular --spp 8" + tail, out);
    expect_refused("render " + ok + " --max-bounces 100000" + tail, out);
    expect_refused("render " + ok + " --camera nosuchcamera" + tail, out);
    expect_refused("render " + ok + " --background 0,0,0 --device nosuchdevice" + tail, out);
    // The environment's options (README, "Command line").
    expect_refused("render " + ok + " --env /nonexistent/sky.exr" + tail, out);
    expect_refused("render " + ok + " --env " + data + "valid/Box.gltf" + tail, out);
    for (float bad : {-1.0f, NAN, INFINITY}) { // a map's pixels: finite and non-negative
        Image map{2, 1, {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, bad, 1.0f, 1.0f}};
        std::string file = scratch("bad_pixel.exr");
        write_exr(file, map);
        expect_refused("render " + ok + " --env " + file + tail, out);
    }
    for (const char* name : {"fake.exr", "fake.hdr"}) {
        std::string fake = scratch(name);
        std::ofstream(fake) << "not an image\n";
        expect_refused("render " + ok + " --env " + fake + tail, out);
        expect_refused("render " + ok + " --env " + fake + " --background 1,1,1" + tail, out);
    }
    expect_refused("render " + ok + " --env-rotate north" + tail, out);
    expect_refused("render " + ok + " --env-rotate 1e9" + tail, out);
    expect_refused("render " + ok + " --env-intensity -1" + tail, out);
    expect_refused("render " + ok + " --env-intensity" + tail, out);
    expect_refused("render " + ok + " --background 1,2" + tail, out);
    expect_refused("render " + ok + " --background 1,2,3,4" + tail, out);
    expect_refused("render " + ok + " --background 1,x,3" + tail, out);
    expect_refused("render " + ok + " --background -1,0,0" + tail, out);
    expect_refused("render " + ok + " --background 1,,3" + tail, out);
    expect_refused("render " + ok + " --background nan,0,0" + tail, out);
    expect_refused("render " + ok + " --frobnicate" + tail, out);
    expect_refused("render " + ok, out); // no --out
    expect_refused("render " + ok + " --out /nonexistent/dir/x.exr", "/nonexistent/dir/x.exr");
    expect_refused("paint " + ok + tail, out);
    expect_refused("", out);
}

TEST(Cli, EnvironmentMapsFromExrAndHdrAgreeAndScaleWithTheIntensity) {
    // The same 4 x 2 map as OpenEXR and as Radiance RGBE (flat scanlines, values exact in
    // RGBE: m 2^(e - 136) with m = 128 gives 2^(e - 129)): the renders are the same bytes.
    // --env-intensity 2 doubles every sample exactly (powers of two), so the image doubles.
    const float values[8] = {1.0f, 2.0f, 0.5f, 4.0f, 0.25f, 0.5f, 1.0f, 0.125f};
    Image map{4, 2, std::vector<float>(32, 1.0f)};
    std::string hdr_bytes = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 4\n";
    for (int k = 0; k < 8; ++k) {
        int e = int(std::lround(std::log2(values[k]))) + 129;
        for (int c = 0; c < 3; ++c) map.rgba[4 * k + c] = values[k];
        hdr_bytes += std::string{char(128), char(128), char(128), char(e)};
    }
    std::string exr = scratch("map.exr"), hdr = scratch("map.hdr");
    write_exr(exr, map);
    std::ofstream(hdr, std::ios::binary) << hdr_bytes;
    std::string scene = data + "valid/Box.gltf --spp 4 --width 16 --height 12 --validate";
    std::string a = scratch("env_exr.exr"), b = scratch("env_hdr.exr"), c = scratch("env_x2.exr");
    ASSERT_EQ(drt("render " + scene + " --env " + exr + " --env-rotate 20 --out " + a).code, 0);
    CliRun r = drt("render " + scene + " --env " + hdr + " --env-rotate 20 --out " + b);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "") << "an environment is a light: no warning";
    ASSERT_EQ(drt("render " + scene + " --env " + hdr + " --env-rotate 20 --env-intensity 2 "
                  "--out " + c).code, 0);
    Image ia = read_exr(a), ib = read_exr(b), ic = read_exr(c);
    ASSERT_EQ(ia.rgba.size(), ib.rgba.size());
    double sum = 0;
    for (size_t i = 0; i < ia.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        EXPECT_EQ(ia.rgba[i], ib.rgba[i]) << i;
        EXPECT_NEAR(ic.rgba[i], 2.0f * ia.rgba[i], 1e-6f * ia.rgba[i]) << i;
        sum += ia.rgba[i];
    }
    EXPECT_GT(sum, 0.0);
}

TEST(Cli, StatsJsonHasTheContractFields) {
    std::string out = scratch("stats.exr"), stats = scratch("stats.json");
    CliRun r = drt("render " + data + "valid/Box.gltf --spp 4 --width 16 --height 8 --out " + out +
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
    CliRun r = drt("info " + data + "valid/Box.gltf");
    EXPECT_EQ(r.code, 0) << r.err;
}

} // namespace
} // namespace drt::test
