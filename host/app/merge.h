// merge.h — `drt merge PART... --out IMAGE.exr`: joins the partials of one render (sample
// ranges, regions, or both) into the image the unsplit render writes, exactly: their films
// are added as integers in a fixed order. Refuses partials of different renders, incomplete
// ones, and any gap or overlap in their coverage, naming it. `--check` reports instead.
#pragma once

#include "app/options.h"
#include "render/film.h"

#include <string>
#include <vector>

namespace drt {

// One partial's place in the render.
struct Piece {
    SampleRange range;
    Region region;
    std::string name;
};

// What is wrong with the coverage of samples [0, spp) of a width x height frame by `pieces`:
// each gap and overlap as one phrase ("samples 16:32 of region 0,0,64,64 are missing",
// "a.exr and b.exr both hold samples 8:16 of region ..."), neighbouring cells joined. Empty
// when every pixel has every sample exactly once.
std::vector<std::string> coverage_problems(const std::vector<Piece>& pieces, uint32_t width,
                                           uint32_t height, uint32_t spp);

int run_merge(const Options& options);

} // namespace drt
