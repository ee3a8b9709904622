// film.cpp — from exact sums to the image: each word of a 128-bit sum scaled by its power of
// two (units of 2^-ACCUM_FRACTION_BITS), added in double from the most significant, then
// divided by the count and rounded to float once.
#include "render/film.h"

#include <cmath>

namespace drt {

double fixed_to_double(const glm::uvec4& v) {
    const int f = int(gpu::ACCUM_FRACTION_BITS);
    return std::ldexp(double(v.w), 96 - f) + std::ldexp(double(v.z), 64 - f) +
           std::ldexp(double(v.y), 32 - f) + std::ldexp(double(v.x), -f);
}

std::vector<float> mean_image(const std::vector<FilmPixel>& film) {
    std::vector<float> rgba(film.size() * 4);
    for (size_t i = 0; i < film.size(); ++i) {
        const double n = film[i].count.x > 0 ? double(film[i].count.x) : 1.0;
        for (int c = 0; c < 3; ++c) rgba[4 * i + c] = float(fixed_to_double(film[i].sum[c]) / n);
        rgba[4 * i + 3] = 1.0f;
    }
    return rgba;
}

} // namespace drt
