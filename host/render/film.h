// film.h — the host's side of shaders/film.glsl: the accumulation buffer's exact per-pixel
// sums (128-bit fixed point, layout.h ACCUM_*) and counts, read back and turned into the
// image, sum / count; the region of the frame a film holds; and the exact addition of films,
// which is what makes pieces of a render merge to the unsplit render's bits.
#pragma once

#include "layout.h"

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace drt {

// One pixel of the accumulation buffer, as the kernels lay it out.
struct FilmPixel {
    glm::uvec4 sum[3]; // r, g, b: 128-bit fixed point, .x the least significant word
    glm::uvec4 count;  // .x: samples
};
static_assert(sizeof(FilmPixel) == 16 * gpu::ACCUM_UVEC4S_PER_PIXEL);

// Samples [begin, end) of every pixel.
struct SampleRange {
    uint32_t begin = 0, end = 0;
    uint32_t size() const { return end - begin; }
    bool operator==(const SampleRange&) const = default;
    std::string str() const; // "A:B", the --sample-range syntax
};

// Pixels [x0, x1) x [y0, y1) of the frame; all zero stands for the whole frame.
struct Region {
    uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool whole() const { return x0 == 0 && y0 == 0 && x1 == 0 && y1 == 0; }
    uint32_t width() const { return x1 - x0; }
    uint32_t height() const { return y1 - y0; }
    uint64_t pixels() const { return uint64_t(width()) * height(); }
    bool operator==(const Region&) const = default;
    // "x0,y0,x1,y1", the --region syntax.
    std::string str() const;
};

// The region itself, or the whole width x height frame for Region{}.
Region resolve_region(const Region& region, uint32_t width, uint32_t height);

// A fixed-point sum as a double (53 bits of its 128: far more than the float image keeps).
double fixed_to_double(const glm::uvec4& v);

// a += b modulo 2^128 (film.glsl's add_fixed), and a pixel's sums and count. Exact and
// associative, so any grouping of the same samples gives the same bits.
void add_fixed(glm::uvec4& a, const glm::uvec4& b);
void add_pixel(FilmPixel& a, const FilmPixel& b);

// Mean radiance of every pixel, RGBA float, A = 1 (0 where a pixel has no sample).
std::vector<float> mean_image(const std::vector<FilmPixel>& film);

} // namespace drt
