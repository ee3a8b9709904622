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

TEST(Cli, ABlackBackgroundTheSceneGivesIsNotTheWhiteEnvironment) {
    // DESIGN.md: a scene with "no emitter, no punctual light, no background and no --env" is
    // lit by a white environment of radiance 1, with one warning; a scene whose
    // extras.drt.background says black has a background, and stays black. Empty scenes, so
    // every pixel is the background: 1 without one, 0 with a black one, 0.25 with a grey one.
    const std::vector<std::pair<std::string, float>> cases = {
        {"", 1.0f}, {R"(,"extras":{"drt":{"background":[0,0,0]}})", 0.0f},
        {R"(,"extras":{"drt":{"background":[0.25,0.25,0.25]}})", 0.25f}};
    for (const auto& [extras, expected] : cases) {
        SCOPED_TRACE(extras.empty() ? "no background" : extras);
        std::string scene = cli_scratch("background.gltf"), out = cli_scratch("background.exr");
        std::ofstream(scene) << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[])"
                             << extras << "}]}\n";
        fs::remove(out);
        CliRun r = run_drt("render " + scene + " --spp 1 --width 4 --height 4 --out " + out);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(r.err.find("no light") != std::string::npos, expected == 1.0f) << r.err;
        Image im = read_exr(out);
        for (size_t i = 0; i < im.rgba.size(); i += 4)
            ASSERT_EQ(im.rgba[i], expected) << "pixel " << i / 4;
    }
}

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
    // 16384^2 pixels need 8 GiB of accumulation: more than a storage buffer may hold. (A
    // black background: Triangle.gltf has no light, and its warning would be a second line.)
    expect_refusal("render " + ok + " --background 0,0,0 --width 16384 --height 16384" + tail, out);
    expect_refusal("render " + ok + " --sampler regular --spp 8" + tail, out);
    expect_refusal("render " + ok + " --max-bounces 100000" + tail, out);
    expect_refusal("render " + ok + " --camera nosuchcamera" + tail, out);
    expect_refusal("render " + ok + " --background 0,0,0 --device nosuchdevice" + tail, out);
    // The environment's options (README, "Command line").
    expect_refusal("render " + ok + " --env /nonexistent/sky.exr" + tail, out);
    expect_refusal("render " + ok + " --env " + data + "valid/Box.gltf" + tail, out);
    for (float bad : {-1.0f, NAN, INFINITY}) { // a map's pixels: finite and non-negative
        Image map{2, 1, {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, bad, 1.0f, 1.0f}};
        std::string file = cli_scratch("bad_pixel.exr");
        write_exr(file, map);
        expect_refusal("render " + ok + " --env " + file + tail, out);
    }
    for (const char* name : {"fake.exr", "fake.hdr"}) {
        std::string fake = cli_scratch(name);
        std::ofstream(fake) << "not an image\n";
        expect_refusal("render " + ok + " --env " + fake + tail, out);
        expect_refusal("render " + ok + " --env " + fake + " --background 1,1,1" + tail, out);
    }
    expect_refusal("render " + ok + " --env-rotate north" + tail, out);
    expect_refusal("render " + ok + " --env-rotate 1e9" + tail, out);
    expect_refusal("render " + ok + " --env-rotate 30" + tail, out); // no --env to turn
    expect_refusal("render " + ok + " --env-intensity -1" + tail, out);
    expect_refusal("render " + ok + " --env-intensity" + tail, out);
    expect_refusal("render " + ok + " --background 1,2" + tail, out);
    expect_refusal("render " + ok + " --background 1,2,3,4" + tail, out);
    expect_refusal("render " + ok + " --background 1,x,3" + tail, out);
    expect_refusal("render " + ok + " --background -1,0,0" + tail, out);
    expect_refusal("render " + ok + " --background 1,,3" + tail, out);
    expect_refusal("render " + ok + " --background nan,0,0" + tail, out);
    expect_refusal("render " + ok + " --sample-background yes" + tail, out);
    expect_refusal("render " + ok + " --sample-background" + tail, out);
    expect_refusal("render " + ok + " --guide on" + tail, out);
    expect_refusal("render " + ok + " --guide" + tail, out);
    expect_refusal("render " + ok + " --frobnicate" + tail, out);
    expect_refusal("render " + ok, out); // no --out
    expect_refusal("render " + ok + " --out /nonexistent/dir/x.exr", "/nonexistent/dir/x.exr");
    expect_refusal("paint " + ok + tail, out);
    expect_refusal("", out);
}

TEST(Cli, AnOutputThatIsADirectoryIsRefusedBeforeRendering) {
    // Once found only when the finished image was renamed onto it, with the message of a later
    // call ("cannot write DIR: Success").
    const std::string dir = cli_scratch("out_dir");
    std::filesystem::create_directories(dir);
    const std::string ok = data + "valid/Triangle.gltf --background 0,0,0";
    for (const char* flag : {"--out ", "--png ", "--stats "}) {
        const std::string out = std::string(flag) == "--out " ? "" : " --out " + cli_scratch("d.exr");
        CliRun r = run_drt("render " + ok + out + " " + flag + dir);
        EXPECT_EQ(r.code, 1) << flag;
        EXPECT_EQ(r.err, "drt: error: cannot write " + dir + ": it is a directory\n") << flag;
        EXPECT_TRUE(std::filesystem::is_directory(dir));
        EXPECT_FALSE(std::filesystem::exists(cli_scratch("d.exr")));
    }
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
    std::string exr = cli_scratch("map.exr"), hdr = cli_scratch("map.hdr");
    write_exr(exr, map);
    std::ofstream(hdr, std::ios::binary) << hdr_bytes;
    std::string scene = data + "valid/Box.gltf --spp 4 --width 16 --height 12 --validate";
    std::string a = cli_scratch("env_exr.exr"), b = cli_scratch("env_hdr.exr"), c = cli_scratch("env_x2.exr");
    ASSERT_EQ(run_drt("render " + scene + " --env " + exr + " --env-rotate 20 --out " + a).code, 0);
    CliRun r = run_drt("render " + scene + " --env " + hdr + " --env-rotate 20 --out " + b);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "") << "an environment is a light: no warning";
    ASSERT_EQ(run_drt("render " + scene + " --env " + hdr + " --env-rotate 20 --env-intensity 2 "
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

TEST(Cli, InfoNamesTheSpheresBouncesAreGuidedToward) {
    // fuzzy_metal's smooth mirror ball (sphere 2, "metal 0") under its quad light is the one
    // target (render/guiding.h: its other metal balls are rough); --guide off leaves none.
    const std::string scene = std::string(DRT_SCENES) + "/fuzzy_metal.gltf";
    CliRun on = run_drt("info " + scene);
    EXPECT_EQ(on.code, 0) << on.err;
    EXPECT_NE(on.out.find("guided to    sphere 2\n"), std::string::npos) << on.out;
    CliRun off = run_drt("info " + scene + " --guide off");
    EXPECT_EQ(off.code, 0) << off.err;
    EXPECT_NE(off.out.find("guided to    none\n"), std::string::npos) << off.out;
}

TEST(Cli, InfoSaysWhichAreaLightsAreQuads) {
    // tools/make_scenes.py writes soft_shadows' light as one quad of two triangles (render/
    // lights.h, pack_area_lights).
    CliRun r = run_drt("info " + std::string(DRT_SCENES) + "/soft_shadows.gltf");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("area lights  1 (quads: 1, each two triangles sampled as one)\n"),
              std::string::npos)
        << r.out;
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
    // Not a warning (the one warning line is the missing light's: Box has none).
    EXPECT_EQ(r.err.find("occlusion"), std::string::npos) << r.err;
    EXPECT_LE(count_lines(r.err), 1) << r.err;
    const std::stringstream o(r.out);
    for (const char* want : {"textures     1 used", "211 x 211, bilinear", "used by",
                             ".baseColor", "occlusionTexture not used", "features"})
        EXPECT_NE(o.str().find(want), std::string::npos) << want << " missing in " << o.str();
}

} // namespace
} // namespace drt::test
