// film.cpp — from exact sums to the image: each word of a 128-bit sum scaled by its power of
// two (units of 2^-ACCUM_FRACTION_BITS), added in double from the most significant, then
// divided by the count and rounded to float once. The host's exact addition of films (merge).
#include "render/film.h"

#include <cmath>

namespace drt {

std::string SampleRange::str() const {
    return std::to_string(begin) + ":" + std::to_string(end);
}

std::string Region::str() const {
    return std::to_string(x0) + "," + std::to_string(y0) + "," + std::to_string(x1) + "," +
           std::to_string(y1);
}

Region resolve_region(const Region& r, uint32_t width, uint32_t height) {
    return r.whole() ? Region{0, 0, width, height} : r;
}

double fixed_to_double(const glm::uvec4& v) {
    const int f = int(gpu::ACCUM_FRACTION_BITS);
    return std::ldexp(double(v.w), 96 - f) + std::ldexp(double(v.z), 64 - f) +
           std::ldexp(double(v.y), 32 - f) + std::ldexp(double(v.x), -f);
}

void add_fixed(glm::uvec4& a, const glm::uvec4& b) {
    uint64_t carry = 0;
    for (int i = 0; i < 4; ++i) {
        uint64_t s = uint64_t(a[i]) + b[i] + carry;
        a[i] = uint32_t(s);
        carry = s >> 32;
    }
}

void add_pixel(FilmPixel& a, const FilmPixel& b) {
    for (int c = 0; c < 3; ++c)
        add_fixed(a.sum[c], b.sum[c]);
    a.count.x += b.count.x;
}

std::vector<float> mean_image(const std::vector<FilmPixel>& film) {
    std::vector<float> rgba(film.size() * 4);
    for (size_t i = 0; i < film.size(); ++i) {
        const double n = film[i].count.x > 0 ? double(film[i].count.x) : 1.0;
        for (int c = 0; c < 3; ++c)
            rgba[4 * i + c] = float(fixed_to_double(film[i].sum[c]) / n);
        rgba[4 * i + 3] = 1.0f;
    }
    return rgba;
}

} // namespace drt
