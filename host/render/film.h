// film.h — the host's side of shaders/film.glsl: the accumulation buffer's exact per-pixel
// sums (128-bit fixed point, layout.h ACCUM_*) and counts, read back and turned into the
// image, sum / count.
#pragma once

#include "layout.h"

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace drt {

// One pixel of the accumulation buffer, as the kernels lay it out.
struct FilmPixel {
    glm::uvec4 sum[3]; // r, g, b: 128-bit fixed point, .x the least significant word
    glm::uvec4 count;  // .x: samples
};
static_assert(sizeof(FilmPixel) == 16 * gpu::ACCUM_UVEC4S_PER_PIXEL);

// A fixed-point sum as a double (53 bits of its 128: far more than the float image keeps).
double fixed_to_double(const glm::uvec4& v);

// Mean radiance of every pixel, RGBA float, A = 1 (0 where a pixel has no sample).
std::vector<float> mean_image(const std::vector<FilmPixel>& film);

} // namespace drt
