// CLI tests of a render split into pieces (README "Rendering on a cluster"), build/drt as a
// farm runs it: merged sample ranges and regions equal the unsplit render bit for bit (the
// EXR's pixel data) for every sampler that splits that way; the partial holds the film's
// exact words; bad pieces and options are refused in one line with nothing left behind; a
// render stopped by SIGTERM keeps a checkpoint that --resume finishes to the same bits, and
// one stopped by SIGINT without --checkpoint leaves nothing; --stats has the start-up split.
#include "images/cli.h"

#include "image/image_io.h"
#include "image/partial.h"

#include <chrono>
#include <csignal>
#include <cstring>
#include <spawn.h>
#include <thread>

extern char** environ;

namespace drt::test {
namespace {

namespace fs = std::filesystem;

const std::string scene = std::string(DRT_SCENES) + "/default.gltf";
const std::string frame = " --width 29 --height 19 --max-bounces 2 --seed 3";

// The pixel data of two EXRs, bit for bit.
void expect_same_pixels(const std::string& a, const std::string& b) {
    Image x = read_exr(a), y = read_exr(b);
    ASSERT_EQ(x.width, y.width);
    ASSERT_EQ(x.height, y.height);
    ASSERT_EQ(x.rgba.size(), y.rgba.size());
    size_t differ = 0;
    for (size_t i = 0; i < x.rgba.size(); ++i)
        differ += std::memcmp(&x.rgba[i], &y.rgba[i], sizeof(float)) != 0;
    EXPECT_EQ(differ, 0u) << a << " and " << b << ": channel values that differ";
}

std::string render_args(const std::string& sampler, uint32_t spp) {
    return "render " + scene + frame + " --sampler " + sampler + " --spp " + std::to_string(spp);
}

void render_ok(const std::string& args) {
    CliRun r = run_drt(args);
    ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
    EXPECT_EQ(r.err, "") << args;
}

struct Split {
    const char* sampler;
    uint32_t spp;
};
std::string split_name(const ::testing::TestParamInfo<Split>& i) {
    return i.param.sampler;
}

class MergeRanges : public ::testing::TestWithParam<Split> {};
class MergeRegions : public ::testing::TestWithParam<Split> {};

TEST_P(MergeRanges, EqualTheUnsplitRenderBitForBit) {
    const Split s = GetParam();
    const std::string base = render_args(s.sampler, s.spp), name = std::string(s.sampler);
    const std::string full = cli_scratch(name + "_full.exr"), merged = cli_scratch(name + "_m.exr");
    render_ok(base + " --out " + full);
    const uint32_t cuts[] = {0, 2, 5, s.spp};
    std::string parts;
    for (int k = 2; k >= 0; --k) { // listed last piece first: the order must not matter
        const std::string part = cli_scratch(name + "_r" + std::to_string(k) + ".exr");
        render_ok(base + " --sample-range " + std::to_string(cuts[k]) + ":" +
                  std::to_string(cuts[k + 1]) + " --out " + part);
        parts += " " + part;
    }
    render_ok("merge" + parts + " --out " + merged);
    expect_same_pixels(full, merged);
}

TEST_P(MergeRegions, EqualTheUnsplitRenderBitForBit) {
    const Split s = GetParam();
    const std::string base = render_args(s.sampler, s.spp), name = std::string(s.sampler);
    const std::string full = cli_scratch(name + "_gfull.exr"),
                      merged = cli_scratch(name + "_gm.exr");
    render_ok(base + " --out " + full);
    std::string parts;
    int k = 0;
    for (const char* region : {"11,7,29,19", "0,0,29,7", "0,7,11,19"}) {
        const std::string part = cli_scratch(name + "_g" + std::to_string(k++) + ".exr");
        render_ok(base + " --region " + region + " --out " + part);
        parts += " " + part;
    }
    render_ok("merge" + parts + " --out " + merged);
    expect_same_pixels(full, merged);
}

INSTANTIATE_TEST_SUITE_P(Samplers, MergeRanges,
                         ::testing::Values(Split{"random", 7}, Split{"regular", 9},
                                           Split{"jittered", 8}, Split{"sobol", 8}),
                         split_name);
// The adaptive sampler's regions: word for word in process (test_pieces.cpp), and through
// build/drt in tools/farm's scripts (Farm.DryRunScriptsRenderThePieces).
INSTANTIATE_TEST_SUITE_P(Samplers, MergeRegions,
                         ::testing::Values(Split{"random", 7}, Split{"regular", 9},
                                           Split{"jittered", 8}, Split{"sobol", 8}),
                         split_name);

TEST(MergeCli, RangesOfRegionsMixAndThePartialHoldsTheExactWords) {
    const std::string base = render_args("jittered", 6);
    const std::string whole = cli_scratch("mix_whole.exr"), full = cli_scratch("mix_full.exr");
    const std::string a = cli_scratch("mix_a.exr"), b = cli_scratch("mix_b.exr"),
                      c = cli_scratch("mix_c.exr"), merged = cli_scratch("mix_merged.exr");
    render_ok(base + " --out " + full);
    render_ok(base + " --sample-range 0:6 --out " + whole); // a partial of everything
    render_ok(base + " --region 0,0,29,10 --sample-range 0:4 --out " + a);
    render_ok(base + " --region 0,0,29,10 --sample-range 4:6 --out " + b);
    render_ok(base + " --region 0,10,29,19 --out " + c);
    render_ok("merge " + a + " " + b + " " + c + " --out " + merged);
    expect_same_pixels(full, merged);

    // The words: a's plus b's are whole's, pixel by pixel; the mean layer is the image.
    Partial pa = read_partial(a), pb = read_partial(b), pw = read_partial(whole);
    ASSERT_EQ(pw.film.size(), 29u * 19u);
    ASSERT_EQ(pa.film.size(), 29u * 10u);
    size_t differ = 0;
    for (size_t i = 0; i < pa.film.size(); ++i) {
        FilmPixel sum = pa.film[i];
        add_pixel(sum, pb.film[i]);
        differ += std::memcmp(&sum, &pw.film[i], sizeof(FilmPixel)) != 0;
    }
    EXPECT_EQ(differ, 0u);
    EXPECT_EQ(pw.info.range, (SampleRange{0, 6}));
    EXPECT_EQ(pa.info.region, (Region{0, 0, 29, 10}));
    EXPECT_EQ(pa.info.scene_hash, pw.info.scene_hash);
    EXPECT_EQ(pa.info.scene_hash.size(), 16u);
    EXPECT_NE(pa.info.device.find(" driver "), std::string::npos) << pa.info.device;
    EXPECT_EQ(pa.info.version.rfind("0.9.0+", 0), 0u) << pa.info.version;
    expect_same_pixels(full, whole); // read_exr reads the FLOAT mean layer
}

TEST(MergeCli, CheckReportsEachPartialAndTheCoverage) {
    const std::string base = render_args("sobol", 4);
    const std::string a = cli_scratch("chk_a.exr"), b = cli_scratch("chk_b.exr");
    render_ok(base + " --sample-range 0:1 --out " + a);
    render_ok(base + " --sample-range 1:4 --region 0,0,29,5 --out " + b);
    CliRun r = run_drt("merge " + a + " " + b + " --check");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("ok 0:1 0,0,29,19 " + a + "\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("ok 1:4 0,0,29,5 " + b + "\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("problem samples 1:4 of region 0,5,29,19 are missing"), std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.substr(r.out.size() - 11), "incomplete\n") << r.out;
    render_ok(base + " --sample-range 1:4 --region 0,5,29,19 --out " + cli_scratch("chk_c.exr"));
    r = run_drt("merge " + a + " " + b + " " + cli_scratch("chk_c.exr") + " --check");
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(r.out.substr(r.out.size() - 9), "complete\n") << r.out;
}

TEST(MergeCli, BadPiecesAreRefusedInOneLine) {
    const std::string base = render_args("jittered", 8);
    const std::string p0 = cli_scratch("bad_p0.exr"), p1 = cli_scratch("bad_p1.exr"),
                      p2 = cli_scratch("bad_p2.exr"), seed = cli_scratch("bad_seed.exr"),
                      spp = cli_scratch("bad_spp.exr"), other = cli_scratch("bad_scene.exr"),
                      image = cli_scratch("bad_image.exr"), out = cli_scratch("bad_out.exr");
    render_ok(base + " --sample-range 0:3 --out " + p0);
    render_ok(base + " --sample-range 3:8 --out " + p1);
    render_ok(base + " --sample-range 2:5 --out " + p2);
    render_ok(base + " --sample-range 3:8 --seed 4 --out " + seed);
    render_ok(render_args("jittered", 16) + " --sample-range 3:8 --out " + spp);
    render_ok("render " + std::string(DRT_SCENES) + "/glass.gltf" + frame +
              " --spp 8 --sample-range 3:8 --out " + other);
    render_ok(base + " --out " + image);

    expect_refusal("merge " + p0 + " --out " + out, out,
                   "samples 3:8 of region 0,0,29,19 are missing");
    expect_refusal("merge " + p0 + " " + p1 + " " + p2 + " --out " + out, out, "both hold samples");
    expect_refusal("merge " + p0 + " " + p0 + " " + p1 + " --out " + out, out,
                   "both hold samples 0:3");
    expect_refusal("merge " + p0 + " " + seed + " --out " + out, out, "seed '4', not '3'");
    expect_refusal("merge " + p0 + " " + spp + " --out " + out, out, "spp '16', not '8'");
    expect_refusal("merge " + p0 + " " + other + " --out " + out, out, "scene_hash");
    expect_refusal("merge " + p0 + " " + image + " --out " + out, out, "not a drt partial");
    expect_refusal("merge " + p0 + " /nonexistent.exr --out " + out, out, "cannot read");
    expect_refusal("merge " + p0 + " " + p1 + " --out /nonexistent/dir/x.exr",
                   "/nonexistent/dir/x.exr");
    expect_refusal("merge " + p0 + " " + p1, out, "--out");
    expect_refusal("merge --out " + out, out, "partials");
    expect_refusal("merge " + p0 + " " + p1 + " --spp 4 --out " + out, out, "merge takes");

    // Damaged files: cut short at many lengths, and one byte flipped at many places.
    const std::string bytes = slurp(p1);
    const std::string cut = cli_scratch("bad_cut.exr");
    for (size_t n : {size_t(0), size_t(3), bytes.size() / 7, bytes.size() / 2, bytes.size() - 1}) {
        std::ofstream(cut, std::ios::binary) << bytes.substr(0, n);
        expect_refusal("merge " + p0 + " " + cut + " --out " + out, out, cut);
    }
    // A damaged byte is refused, or harmless (the mean layer, a provenance attribute): a
    // merge that goes through gives the good merge's image.
    const std::string good = cli_scratch("bad_good.exr");
    render_ok("merge " + p0 + " " + p1 + " --out " + good);
    int refused = 0, flips = 0;
    for (size_t at = 0; at < bytes.size(); at += bytes.size() / 41 + 1, ++flips) {
        std::string flipped = bytes;
        flipped[at] = char(flipped[at] ^ 0x5a);
        std::ofstream(cut, std::ios::binary) << flipped;
        CliRun r = run_drt("merge " + p0 + " " + cut + " --out " + out);
        EXPECT_LT(r.code, 128) << "crashed on a byte flipped at " << at;
        if (r.code != 0) {
            ++refused;
            EXPECT_EQ(count_lines(r.err), 1) << r.err;
            EXPECT_EQ(r.err.rfind("drt: error: ", 0), 0u) << r.err;
            EXPECT_FALSE(fs::exists(out));
        } else {
            expect_same_pixels(good, out);
        }
        fs::remove(out);
    }
    EXPECT_GT(refused, flips / 2) << "of " << flips;

    // Pieces asked for that cannot be.
    const std::string tail = " --out " + out;
    expect_refusal(base + " --sample-range 5:3" + tail, out, "A < B <= --spp 8");
    expect_refusal(base + " --sample-range 0:9" + tail, out, "A < B <= --spp 8");
    expect_refusal(base + " --sample-range 1:2:3" + tail, out, "--sample-range wants A:B");
    expect_refusal(base + " --sample-range -1:2" + tail, out, "--sample-range wants A:B");
    expect_refusal(base + " --sample-range a:b" + tail, out, "--sample-range wants A:B");
    expect_refusal(base + " --region 0,0,30,19" + tail, out, "not within the 29 x 19 frame");
    expect_refusal(base + " --region 5,5,5,9" + tail, out, "empty");
    expect_refusal(base + " --region 1,2,3" + tail, out, "X0,Y0,X1,Y1");
    expect_refusal(render_args("adaptive", 2) + " --sample-range 0:1" + tail, out,
                   "splits by --region only");
    expect_refusal(base + " --checkpoint -1" + tail, out, "--checkpoint");
    expect_refusal(base + " --resume " + p1 + tail, out, "holds samples 3:8");
    expect_refusal(base + " --sample-range 3:8 --seed 5 --resume " + p1 + tail, out,
                   "its seed is '3', this render's '5'");
    expect_refusal(base + " --resume " + image + tail, out, "not a drt partial");
    expect_refusal("info " + scene + " --sample-range 0:1", out, "for drt render");
}

// Starts build/drt with stderr to `err`; returns its pid.
pid_t spawn_drt(const std::string& args, const std::string& err) {
    const std::string cmd = "exec " + std::string(DRT_BINARY) + " " + args + " 2>" + err;
    const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
    pid_t pid = 0;
    EXPECT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
    return pid;
}

int wait_status(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// SIGTERM once the periodic checkpoint exists (so the render is under way and not done),
// then --resume: the output equals `reference`'s. `partial`: the output is a piece.
void interrupt_and_resume(const std::string& args, const std::string& name, bool partial) {
    const std::string ref = cli_scratch(name + "_ref.exr"), out = cli_scratch(name + ".exr");
    const std::string ckpt = cli_scratch(name + ".partial.exr"), err = cli_scratch(name + ".err");
    render_ok(args + " --out " + ref);
    fs::remove(out), fs::remove(ckpt);
    pid_t pid = spawn_drt(args + " --out " + out + " --checkpoint 0.2", err);
    auto t0 = std::chrono::steady_clock::now();
    while (!fs::exists(ckpt) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(fs::exists(ckpt)) << slurp(err);
    kill(pid, SIGTERM);
    EXPECT_EQ(wait_status(pid), 128 + SIGTERM) << slurp(err);
    const std::string said = slurp(err);
    EXPECT_EQ(count_lines(said), 1) << said;
    EXPECT_EQ(said.rfind("drt: interrupted by SIGTERM after ", 0), 0u) << said;
    EXPECT_NE(said.find("--resume " + ckpt), std::string::npos) << said;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(fs::path(out).parent_path()))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
    Partial c = read_partial(ckpt);
    ASSERT_FALSE(c.film.empty());
    EXPECT_LT(c.film[0].count.x, c.info.range.size()) << "the render had finished";

    CliRun r = run_drt(args + " --out " + out + " --checkpoint 0.2 --resume " + ckpt);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.rfind("drt: resuming " + ckpt + ": ", 0), 0u) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(ckpt)) << "the finished render keeps its checkpoint";
    if (!partial) {
        expect_same_pixels(ref, out);
        return;
    }
    Partial a = read_partial(ref), b = read_partial(out);
    ASSERT_EQ(a.film.size(), b.film.size());
    EXPECT_EQ(std::memcmp(a.film.data(), b.film.data(), a.film.size() * sizeof(FilmPixel)), 0);
}

// The renders are several passes long (with --checkpoint 0.2 passes aim at 0.2 s), so the
// SIGTERM sent once the first checkpoint appears (at 0.2 s) lands before the last pass has
// begun, even on a loaded machine: about 2 s of rendering each on the 2-core machine, stock
// lavapipe or Mesa 25. (At a quarter of these counts the piece, 0.3 s of rendering on Mesa 25
// once the kernel got faster, finished before the signal came.)
TEST(Checkpoint, SigtermKeepsARenderThatResumesToTheSameBits) {
    interrupt_and_resume("render " + scene + " --width 64 --height 48 --spp 1024 --max-bounces 3",
                         "ckpt_full", false);
}

TEST(Checkpoint, SigtermKeepsAPieceThatResumesToTheSameWords) {
    interrupt_and_resume("render " + scene +
                             " --width 64 --height 48 --spp 1280 --max-bounces 3 --sampler sobol "
                             "--sample-range 5:1280 --region 7,3,60,45",
                         "ckpt_piece", true);
}

TEST(Checkpoint, SigintWithoutCheckpointLeavesNothing) {
    const std::string out = cli_scratch("sigint.exr"), err = cli_scratch("sigint.err");
    fs::remove(out);
    // Far longer than the wait: the signal comes while it loads or renders.
    pid_t pid =
        spawn_drt("render " + scene + " --width 64 --height 48 --spp 4096 --out " + out, err);
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    kill(pid, SIGINT);
    EXPECT_EQ(wait_status(pid), 128 + SIGINT) << slurp(err);
    const std::string said = slurp(err);
    EXPECT_EQ(count_lines(said), 1) << said;
    EXPECT_EQ(said.rfind("drt: interrupted by SIGINT after ", 0), 0u) << said;
    EXPECT_NE(said.find("nothing written"), std::string::npos) << said;
    for (const auto& e : fs::directory_iterator(fs::path(out).parent_path())) {
        const std::string f = e.path().filename().string();
        if (f.rfind("sigint.", 0) == 0) {
            EXPECT_EQ(f, "sigint.err") << "left behind";
        }
    }
}

TEST(StatsCli, StartUpSplit) {
    const std::string out = cli_scratch("split.exr"), stats = cli_scratch("split.json");
    render_ok(render_args("jittered", 2) + " --region 0,0,10,10 --out " + out + " --stats " +
              stats);
    const std::string j = slurp(stats);
    for (const char* key :
         {"\"seconds_load\"", "\"seconds_device\"", "\"seconds_bvh\"", "\"seconds_pipelines\"",
          "\"seconds_passes\"", "\"seconds_write\"", "\"seconds_render\"", "\"seconds_total\"",
          "\"spp\": 2", "\"primary_rays\": 200"})
        EXPECT_NE(j.find(key), std::string::npos) << key << " missing in " << j;
}

} // namespace
} // namespace drt::test
