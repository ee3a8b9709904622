// fuzz_partial.cpp — libFuzzer target for the partial render reader (host/image/partial.cpp),
// the file `drt merge` and `drt render --resume` read back from other machines: any bytes as
// an OpenEXR partial. A file the reader accepts must be one merge can use: a film of exactly
// the region's pixels, no pixel holding more samples than the range, a range inside the
// render's spp and a region inside its frame. Anything else must be one drt::Error line.
// With an argument `--write-seeds DIR` it writes valid partials to start the corpus from
// (tools/fuzz), through the same writer drt render uses.
#include "check_scene.h"
#include "image/partial.h"
#include "error.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

drt::Partial seed(uint32_t width, uint32_t height, drt::Region region, drt::SampleRange range) {
    drt::Partial p;
    drt::PartialInfo& i = p.info;
    i.scene_hash = "0123456789abcdef";
    i.width = width;
    i.height = height;
    i.spp = 16;
    i.sampler = "jittered";
    i.seed = 7;
    i.max_bounces = 8;
    i.light_samples = 1;
    i.camera_pose = "fedcba9876543210";
    i.range = range;
    i.region = region;
    i.scene = "seed.gltf";
    i.version = "seed";
    i.device = "none";
    p.film.resize(region.pixels());
    for (size_t k = 0; k < p.film.size(); ++k) {
        drt::FilmPixel& f = p.film[k];
        for (int c = 0; c < 3; ++c)
            f.sum[c] = glm::uvec4(uint32_t(k * 2654435761u + c), uint32_t(k + c), 0, 0);
        f.count = glm::uvec4(range.size(), 0, 0, 0);
    }
    return p;
}

void check(const drt::Partial& p) {
    using drt::fuzz::broken;
    const drt::PartialInfo& i = p.info;
    if (p.film.size() != i.region.pixels()) broken("film size is not the region's");
    if (i.region.x1 > i.width || i.region.y1 > i.height || i.region.x0 >= i.region.x1 ||
        i.region.y0 >= i.region.y1)
        broken("region outside the frame");
    if (i.range.begin >= i.range.end || i.range.end > i.spp) broken("range outside the spp");
    for (const drt::FilmPixel& f : p.film)
        if (f.count.x > i.range.size()) broken("a pixel holds more samples than its range");
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
    // --write-seeds DIR: write the seed partials and exit (libFuzzer never sees the flag).
    for (int k = 1; k + 1 < *argc; ++k) {
        if (std::strcmp((*argv)[k], "--write-seeds") != 0) continue;
        const std::string dir = (*argv)[k + 1];
        drt::write_partial(dir + "/whole.exr", seed(4, 3, {0, 0, 4, 3}, {0, 16}));
        drt::write_partial(dir + "/range.exr", seed(5, 5, {0, 0, 5, 5}, {4, 9}));
        drt::write_partial(dir + "/region.exr", seed(8, 6, {2, 1, 7, 4}, {0, 16}));
        std::exit(0);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        check(drt::read_partial_memory(data, size, "fuzz.exr"));
    } catch (const drt::Error& e) {
        drt::fuzz::check_error(e.what());
    }
    return 0;
}
