// The partial render file (image/partial.h) in process, no device: a round trip keeps every
// word and field, from a file and from memory; files that are not partials, or damaged ones
// (a channel of the wrong type or missing, windows that disagree with the attributes, bad
// attribute values, counts beyond the range, a region beyond the limits, bytes cut or
// flipped), are refused with one drt::Error naming the file, never a crash. Also the merge's
// coverage rule on pieces laid out by hand.
#include "app/merge.h"
#include "error.h"
#include "image/partial.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include "temp_dir.h"

#include <gtest/gtest.h>
#include <random>
#include <sstream>
#include <unistd.h>

namespace drt::test {
namespace {

namespace fs = std::filesystem;

std::string temp(const std::string& name) { return temp_path("partial", name); }

std::string bytes_of(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

Partial sample_partial() {
    Partial p;
    PartialInfo& i = p.info;
    i.scene_hash = "0123456789abcdef";
    i.width = 13;
    i.height = 9;
    i.spp = 40;
    i.sampler = "sobol";
    i.seed = 4000000000u;
    i.max_bounces = 5;
    i.light_samples = 2;
    i.camera = "Camera node";
    i.camera_pose = "fedcba9876543210";
    i.range = SampleRange{8, 24};
    i.region = Region{2, 1, 11, 8};
    i.scene = "scenes/x.gltf";
    i.version = "0.9.0+test";
    i.device = "test device [0000:0000] driver 1.2.3";
    i.seconds_render = 1.5;
    i.primary_rays = 12345678901ull;
    i.rays_total = 98765432109ull;
    std::mt19937 rng(7);
    p.film.resize(i.region.pixels());
    for (FilmPixel& px : p.film) {
        for (auto& s : px.sum)
            s = glm::uvec4(rng(), rng(), rng(), rng());
        px.count = glm::uvec4(rng() % 17, 0, 0, 0);
    }
    return p;
}

void expect_equal(const Partial& a, const Partial& b) {
    EXPECT_EQ(render_fields(a.info), render_fields(b.info));
    EXPECT_EQ(a.info.range, b.info.range);
    EXPECT_EQ(a.info.region, b.info.region);
    EXPECT_EQ(a.info.scene, b.info.scene);
    EXPECT_EQ(a.info.version, b.info.version);
    EXPECT_EQ(a.info.device, b.info.device);
    EXPECT_EQ(a.info.primary_rays, b.info.primary_rays);
    EXPECT_EQ(a.info.rays_total, b.info.rays_total);
    EXPECT_DOUBLE_EQ(a.info.seconds_render, b.info.seconds_render);
    ASSERT_EQ(a.film.size(), b.film.size());
    EXPECT_EQ(std::memcmp(a.film.data(), b.film.data(), a.film.size() * sizeof(FilmPixel)), 0);
}

// The one error reading `bytes` gives; "" if it reads.
std::string error_of(const std::string& bytes, const PartialLimits& limits = {}) {
    try {
        read_partial_memory(bytes.data(), bytes.size(), "damaged.exr", limits);
        return "";
    } catch (const Error& e) {
        return e.what();
    }
}

TEST(Partial, RoundTripKeepsEveryWordAndField) {
    const Partial p = sample_partial();
    const std::string path = temp("round.exr");
    write_partial(path, p);
    expect_equal(p, read_partial(path));
    const std::string bytes = bytes_of(path);
    expect_equal(p, read_partial_memory(bytes.data(), bytes.size()));
    PartialInfo header = read_partial_info(path);
    EXPECT_EQ(render_fields(header), render_fields(p.info));
    for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Partial, WriterRefusesAFilmThatIsNotItsRegionAndLeavesNothing) {
    Partial p = sample_partial();
    p.film.pop_back();
    const std::string path = temp("short.exr");
    EXPECT_THROW(write_partial(path, p), Error);
    EXPECT_FALSE(fs::exists(path));
    EXPECT_THROW(write_partial("/nonexistent/dir/x.exr", sample_partial()), Error);
}

// An EXR written by OpenEXR directly, with the sample partial's attributes as strings, its
// words in `channels` (name -> type), and a hook to change the header.
std::string handmade(const std::function<void(Imf::Header&)>& change,
                     const std::vector<std::pair<std::string, Imf::PixelType>>& channels) {
    const Partial p = sample_partial();
    Imf::Header header(Imath::Box2i({0, 0}, {12, 8}), Imath::Box2i({2, 1}, {10, 7}));
    const PartialInfo& i = p.info;
    auto put = [&](const char* k, const std::string& v) {
        header.insert(std::string("drt.") + k, Imf::StringAttribute(v));
    };
    put("format", "drt-partial 1");
    for (const auto& [k, v] : render_fields(i))
        put(k.c_str(), v);
    put("sample_range", i.range.str());
    put("region", i.region.str());
    put("scene", i.scene);
    put("version", i.version);
    put("device", i.device);
    put("seconds_render", "1.5");
    put("primary_rays", "1");
    put("rays_total", "2");
    put("film_hash", "0000000000000000");
    change(header);
    std::vector<uint32_t> zeros(63 * 4, 0);
    Imf::FrameBuffer fb;
    for (const auto& [name, type] : channels) {
        header.channels().insert(name, Imf::Channel(type));
        fb.insert(name, Imf::Slice::Make(type, zeros.data(), header.dataWindow(), 4, 4 * 9));
    }
    const std::string path = temp("handmade.exr");
    {
        Imf::OutputFile f(path.c_str(), header);
        f.setFrameBuffer(fb);
        f.writePixels(header.dataWindow().max.y - header.dataWindow().min.y + 1);
    }
    return bytes_of(path);
}

std::vector<std::pair<std::string, Imf::PixelType>> word_channels(Imf::PixelType r0 = Imf::UINT) {
    std::vector<std::pair<std::string, Imf::PixelType>> c;
    for (const char* ch : {"R", "G", "B"})
        for (int w = 0; w < 4; ++w)
            c.push_back({std::string("sum.") + ch + std::to_string(w), Imf::UINT});
    c[0].second = r0;
    c.push_back({"count", Imf::UINT});
    return c;
}

TEST(Partial, DamagedOrForeignFilesAreRefusedNamingTheProblem) {
    auto same = [](Imf::Header&) {};
    // All zero words: the handmade file's hash is the zeros' hash, so it fails there first.
    EXPECT_NE(error_of(handmade(same, word_channels())).find("drt.film_hash"), std::string::npos);
    EXPECT_NE(error_of(handmade(same, word_channels(Imf::FLOAT))).find("sum.R0 not as 32-bit UINT"),
              std::string::npos);
    auto missing = word_channels();
    missing.pop_back();
    EXPECT_NE(error_of(handmade(same, missing)).find("no channel count"), std::string::npos);
    struct Bad {
        const char* key;
        const char* value;
        const char* says;
    };
    for (const Bad& b :
         {Bad{"format", "drt-partial 9", "format 'drt-partial 9'"},
          Bad{"spp", "forty", "drt.spp 'forty'"}, Bad{"spp", "0", "drt.spp '0'"},
          Bad{"width", "99999", "drt.width"},
          Bad{"sample_range", "24:8", "drt.sample_range '24:8'"},
          Bad{"sample_range", "8:41", "drt.sample_range"}, Bad{"region", "2,1,11", "drt.region"},
          Bad{"sampler", "fancy", "drt.sampler 'fancy'"},
          Bad{"scene_hash", "xyz", "drt.scene_hash"},
          Bad{"camera", "tab\there", "unreadable drt.camera"},
          Bad{"seconds_render", "nan", "drt.seconds_render"},
          Bad{"primary_rays", "-1", "drt.primary_rays"}}) {
        std::string e = error_of(handmade(
            [&](Imf::Header& h) {
                h.insert(std::string("drt.") + b.key, Imf::StringAttribute(b.value));
            },
            word_channels()));
        EXPECT_NE(e.find(b.says), std::string::npos) << b.key << "=" << b.value << ": " << e;
        EXPECT_EQ(e.rfind("damaged.exr", 0), 0u) << e;
    }
    std::string e = error_of(
        handmade([](Imf::Header& h) { h.insert("drt.region", Imf::StringAttribute("0,0,13,9")); },
                 word_channels()));
    EXPECT_NE(e.find("data window that is not its region 0,0,13,9"), std::string::npos) << e;
    e = error_of(handmade([](Imf::Header& h) { h.erase("drt.seed"); }, word_channels()));
    EXPECT_NE(e.find("no string attribute drt.seed"), std::string::npos) << e;
    e = error_of(handmade([](Imf::Header& h) { h.erase("drt.format"); }, word_channels()));
    EXPECT_NE(e.find("not a drt partial"), std::string::npos) << e;

    // Counts beyond the range, with a hash that matches them: refused for the counts.
    Partial p = sample_partial();
    p.film[5].count.x = 17; // the range holds 16
    write_partial(temp("over.exr"), p);
    e = error_of(bytes_of(temp("over.exr")));
    EXPECT_NE(e.find("holding 17 samples, more than its range 8:24"), std::string::npos) << e;
    // A region beyond the reader's limits.
    write_partial(temp("big.exr"), sample_partial());
    e = error_of(bytes_of(temp("big.exr")), PartialLimits{10});
    EXPECT_NE(e.find("more than the 10 a partial may hold"), std::string::npos) << e;
    EXPECT_NE(error_of("").find("damaged.exr"), std::string::npos);
    EXPECT_NE(error_of("not an exr at all").find("damaged.exr"), std::string::npos);
    EXPECT_THROW(read_partial("/nonexistent.exr"), Error);
    EXPECT_THROW(read_partial(fs::temp_directory_path().string()), Error);
}

TEST(Partial, CutOrFlippedBytesNeverCrash) {
    write_partial(temp("fuzz.exr"), sample_partial());
    const std::string bytes = bytes_of(temp("fuzz.exr"));
    int read = 0;
    for (size_t n = 0; n < bytes.size(); n += 7)
        read += error_of(bytes.substr(0, n)).empty();
    EXPECT_EQ(read, 0) << "a cut file read";
    std::mt19937 rng(11);
    for (int k = 0; k < 400; ++k) {
        std::string b = bytes;
        for (int f = 0; f < 1 + k % 3; ++f)
            b[rng() % b.size()] ^= char(1 + rng() % 255);
        error_of(b); // an Error or a partial, never a crash
    }
}

// fuzz_partial's find (tests/data/partial/fuzz/): a channel whose name holds a newline and
// binary bytes, which OpenEXR quotes in its "pixel type ... is invalid" message. The refusal
// must still be one printable line.
TEST(Partial, FuzzerReproducersAreRefusedInOnePrintableLine) {
    for (const char* name : {"multiline_exr_error.exr"}) {
        const std::string err =
            error_of(bytes_of(std::string(DRT_TEST_DATA) + "/partial/fuzz/" + name));
        ASSERT_FALSE(err.empty()) << name << " was read";
        EXPECT_EQ(err.find('\n'), std::string::npos) << err;
        for (char c : err)
            EXPECT_TRUE(c >= 0x20 && c < 0x7f) << name << ": " << err;
        EXPECT_LE(err.size(), 400u) << err;
    }
}

TEST(Coverage, GapsAndOverlapsAreNamedWithTheirRegion) {
    const uint32_t W = 10, H = 6, N = 8;
    auto problems = [&](std::vector<Piece> pieces) { return coverage_problems(pieces, W, H, N); };
    EXPECT_TRUE(problems({{{0, 8}, {0, 0, 10, 6}, "a"}}).empty());
    EXPECT_TRUE(problems({{{0, 3}, {0, 0, 10, 6}, "a"}, {{3, 8}, {0, 0, 10, 6}, "b"}}).empty());
    EXPECT_TRUE(problems({{{0, 8}, {0, 0, 4, 6}, "a"},
                          {{0, 5}, {4, 0, 10, 6}, "b"},
                          {{5, 8}, {4, 0, 10, 6}, "c"}})
                    .empty());
    auto p = problems({{{0, 3}, {0, 0, 10, 6}, "a"}});
    ASSERT_EQ(p.size(), 1u);
    EXPECT_EQ(p[0], "samples 3:8 of region 0,0,10,6 are missing");
    p = problems({{{0, 8}, {0, 0, 10, 3}, "a"}, {{0, 8}, {0, 2, 10, 6}, "b"}});
    ASSERT_EQ(p.size(), 1u);
    EXPECT_EQ(p[0], "a and b both hold samples 0:8 of region 0,2,10,3");
    p = problems({{{0, 8}, {0, 0, 4, 6}, "a"}, {{2, 8}, {4, 0, 10, 6}, "b"}});
    ASSERT_EQ(p.size(), 1u);
    EXPECT_EQ(p[0], "samples 0:2 of region 4,0,10,6 are missing");
    p = problems({});
    ASSERT_EQ(p.size(), 1u);
    EXPECT_EQ(p[0], "samples 0:8 of region 0,0,10,6 are missing");
}

} // namespace
} // namespace drt::test
