// test_film.cpp — the film's exact sums (shaders/film.glsl) on the device against C++'s
// 128-bit integers: a sample becomes round(v x 2^64) (long double holds v x 2^64 exactly and
// adds the half exactly below 2^63, where rounding happens at all), clamped at 2^40; sums carry
// across all four words. And the host's reading of a sum back (render/film.cpp).
#include "harness.h"
#include "render/film.h"
#include "test_layout.h"

#include "film_spv.h"

#include <cmath>
#include <random>

namespace drt::test {
namespace {

using u128 = unsigned __int128;

u128 expected_fixed(float v) {
    long double x = std::ldexp((long double)std::min(v, gpu::ACCUM_MAX_SAMPLE), 64);
    if (x < std::ldexp(1.0L, 63)) return u128((unsigned long long)std::floor(x + 0.5L));
    return u128(x); // an integer already (v >= 2^-1 has no bits below 2^-64... nor at all here)
}

u128 words(const glm::uvec4& w) {
    return (u128(w.w) << 96) | (u128(w.z) << 64) | (u128(w.y) << 32) | u128(w.x);
}

TEST(Film, FixedPointConversionIsRoundedExactlyAndSumsCarry) {
    std::vector<gpu::FilmCase> cases;
    auto add = [&](float a, float b) { cases.push_back({a, b, 0, 0}); };
    // Zero, denormals, the smallest units and their halves, powers of two, the clamp.
    for (float v : {0.0f, 1e-45f, 1e-38f, std::ldexp(1.0f, -64), std::ldexp(1.0f, -65),
                    std::ldexp(1.5f, -65), std::ldexp(1.0f, -66), std::ldexp(3.0f, -66), 1e-25f,
                    1.0f, 0.1f, 0.5f, 3.0f, 1e6f, std::ldexp(1.0f, 40), 3e12f, 1e30f})
        add(v, v);
    // 24 one bits at every position that carries out of a word when doubled.
    for (int e : {-56, -24, 8, 16})
        add(std::ldexp(float((1 << 24) - 1), e), std::ldexp(float((1 << 24) - 1), e));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> mantissa(1.0f, 2.0f);
    std::uniform_int_distribution<int> exponent(-70, 42);
    for (int i = 0; i < 2000; ++i)
        add(std::ldexp(mantissa(rng), exponent(rng)), std::ldexp(mantissa(rng), exponent(rng)));
    auto res = run_cases<gpu::FilmResult>(DRT_SPIRV(film_spv), cases, cases.size());
    for (size_t i = 0; i < cases.size(); ++i) {
        const u128 a = expected_fixed(cases[i].a), b = expected_fixed(cases[i].b);
        ASSERT_TRUE(words(res[i].fixed_a) == a) << "to_fixed(" << cases[i].a << ")";
        ASSERT_TRUE(words(res[i].fixed_sum) == a + b)
            << "add_fixed of " << cases[i].a << " and " << cases[i].b;
    }
}

TEST(Film, TheHostReadsASumBackToDoublePrecision) {
    // 10^6 samples of 0.1f as the device would hold them: 10^6 x 13421773 x 2^37.
    const u128 sum = u128(1000000) * (u128(13421773) << 37);
    FilmPixel p{};
    for (int c = 0; c < 3; ++c)
        p.sum[c] = glm::uvec4(uint32_t(sum), uint32_t(sum >> 32), uint32_t(sum >> 64),
                              uint32_t(sum >> 96));
    p.count.x = 1000000;
    EXPECT_EQ(fixed_to_double(p.sum[0]), 1e6 * double(0.1f));
    std::vector<float> im = mean_image({p});
    EXPECT_EQ(im[0], 0.1f);
    EXPECT_EQ(im[3], 1.0f);
}

} // namespace
} // namespace drt::test
