// Shader unit tests of shaders/rng.glsl and shaders/sampling.glsl: uniformity (chi-square),
// independence between dimensions, jittered stratification (exactly one sample per stratum,
// also over several epochs and in every dimension), the regular grid, and the Sobol points:
// (0,2)-nets in every epoch and over epochs, correlated like Kensler's within an epoch, and
// better than jittered on an edge.
#include "harness.h"
#include "render/sampler.h"
#include "test_layout.h"

#include "sampling_spv.h"

#include <cmath>
#include <cstring>
#include <set>

namespace drt::test {
namespace {

struct Samples {
    std::vector<glm::vec2> v;
};

// Runs cases with the given sampler and strata (spp).
std::vector<glm::vec2> sample(uint32_t sampler, uint32_t spp, const std::vector<gpu::SampleCase>& cases,
                              uint32_t seed = 0) {
    gpu::SceneGlobals g{};
    g.seed = seed;
    std::vector<uint32_t> spec(gpu::SPEC_RENDER_COUNT);
    spec[gpu::SPEC_SAMPLER] = sampler;
    strata_grid(spp, spec[gpu::SPEC_STRATA_X], spec[gpu::SPEC_STRATA_Y]);
    pack_sobol_epochs(spp, g);
    FlatScene empty = flatten(Scene{});
    auto res = run_cases<gpu::SampleResult>(DRT_SPIRV(sampling_spv), cases, cases.size(), &empty, g,
                                            spec);
    std::vector<glm::vec2> out;
    for (auto& r : res) out.push_back(glm::vec2(r.value));
    return out;
}

// Chi-square statistic of counts against a uniform expectation.
double chi_square(const std::vector<int>& counts, double expected) {
    double x = 0;
    for (int c : counts) x += (c - expected) * (c - expected) / expected;
    return x;
}

TEST(ShaderSampling, RandomIsUniform) {
    // 100,000 values in 100 bins: chi-square with 99 degrees of freedom has mean 99 and standard
    // deviation 14; 148 is its 99.99th percentile (Wilson-Hilferty). The hash is fixed, so this
    // is deterministic: it fails only if the generator is biased.
    std::vector<gpu::SampleCase> cases;
    for (uint32_t i = 0; i < 100000; ++i) cases.push_back({i / 100, i % 100, 7, 3});
    auto v = sample(gpu::SAMPLER_RANDOM, 1, cases);
    std::vector<int> bx(100), by(100);
    for (auto& p : v) {
        ASSERT_GE(p.x, 0.0f);
        ASSERT_LT(p.x, 1.0f);
        bx[int(p.x * 100)]++;
        by[int(p.y * 100)]++;
    }
    EXPECT_LT(chi_square(bx, 1000.0), 148.0);
    EXPECT_LT(chi_square(by, 1000.0), 148.0);
}

TEST(ShaderSampling, DimensionsAreIndependent) {
    // The same (pixel, sample) in dimensions d and d + 1: the joint 10 x 10 histogram must be
    // uniform (chi-square, 99 dof, 99.99th percentile 148) and the correlation near zero
    // (n = 100,000: the standard deviation of r is 1/sqrt(n) = 0.003; 0.015 is 5 sigma).
    const int n = 100000;
    std::vector<gpu::SampleCase> cases;
    for (int i = 0; i < n; ++i) {
        cases.push_back({uint32_t(i / 64), uint32_t(i % 64), 2, 3});
        cases.push_back({uint32_t(i / 64), uint32_t(i % 64), 3, 3});
    }
    auto v = sample(gpu::SAMPLER_RANDOM, 1, cases);
    std::vector<int> joint(100);
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (int i = 0; i < n; ++i) {
        double x = v[2 * i].x, y = v[2 * i + 1].x;
        joint[int(x * 10) * 10 + int(y * 10)]++;
        sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
    }
    double cov = sxy / n - sx / n * sy / n;
    double r = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    EXPECT_LT(chi_square(joint, n / 100.0), 148.0);
    EXPECT_LT(std::abs(r), 0.015);
}

TEST(ShaderSampling, JitteredPutsOneSampleInEachStratumEveryEpoch) {
    const uint32_t spp = 16; // 4 x 4 strata
    for (uint32_t dim : {0u, 1u, 5u}) {
        std::vector<gpu::SampleCase> cases;
        for (uint32_t pixel = 0; pixel < 20; ++pixel)
            for (uint32_t s = 0; s < 3 * spp; ++s) cases.push_back({pixel, s, dim, 1});
        auto v = sample(gpu::SAMPLER_JITTERED, spp, cases);
        for (uint32_t pixel = 0; pixel < 20; ++pixel)
            for (uint32_t epoch = 0; epoch < 3; ++epoch) {
                std::set<int> cells;
                for (uint32_t s = 0; s < spp; ++s) {
                    glm::vec2 p = v[pixel * 3 * spp + epoch * spp + s];
                    cells.insert(int(p.x * 4) + 4 * int(p.y * 4));
                }
                EXPECT_EQ(cells.size(), spp) << "pixel " << pixel << " epoch " << epoch;
            }
    }
}

TEST(ShaderSampling, JitteredShufflesStrataBetweenDimensions) {
    // The notes' warning: the top-left pixel sample must not always pair with the top-left
    // light sample. Count samples whose stratum is the same in dimensions 0 and 1: a random
    // pairing matches 1/16 of the time, an unshuffled one always.
    const uint32_t spp = 16;
    std::vector<gpu::SampleCase> cases;
    for (uint32_t pixel = 0; pixel < 64; ++pixel)
        for (uint32_t s = 0; s < spp; ++s) {
            cases.push_back({pixel, s, 0, 1});
            cases.push_back({pixel, s, 1, 1});
        }
    auto v = sample(gpu::SAMPLER_JITTERED, spp, cases);
    int same = 0;
    for (size_t i = 0; i < v.size(); i += 2) {
        auto cell = [](glm::vec2 p) { return int(p.x * 4) + 4 * int(p.y * 4); };
        same += cell(v[i]) == cell(v[i + 1]);
    }
    EXPECT_LT(same, 64 * 16 / 4); // expected 64; far below "always" (1024)
}

TEST(ShaderSampling, JitteredOneDimensionalIsStratified) {
    const uint32_t spp = 12;
    std::vector<gpu::SampleCase> cases;
    for (uint32_t s = 0; s < spp; ++s) cases.push_back({9, s, 4, 2});
    auto v = sample(gpu::SAMPLER_JITTERED, spp, cases);
    std::set<int> cells;
    for (auto& p : v) cells.insert(int(p.x * spp));
    EXPECT_EQ(cells.size(), spp);
}

TEST(ShaderSampling, RegularIsTheCentredGrid) {
    const uint32_t n = 3;
    std::vector<gpu::SampleCase> cases;
    for (uint32_t s = 0; s < n * n; ++s) cases.push_back({5, s, 0, 0});
    auto v = sample(gpu::SAMPLER_REGULAR, n * n, cases);
    std::set<std::pair<float, float>> got, want;
    for (auto& p : v) got.insert({p.x, p.y});
    for (uint32_t q = 0; q < n; ++q)
        for (uint32_t p = 0; p < n; ++p) want.insert({(p + 0.5f) / n, (q + 0.5f) / n});
    EXPECT_EQ(got, want);
}

// Whether 2^k points are a (0,k,2)-net in base 2 (Niederreiter): for every split a + b = k, each
// of the 2^k elementary intervals [i/2^a, (i+1)/2^a) x [j/2^b, (j+1)/2^b) holds exactly one.
bool is_zero_two_net(const std::vector<glm::vec2>& v, uint32_t k) {
    const uint32_t n = 1u << k;
    if (v.size() != n) return false;
    for (uint32_t a = 0; a <= k; ++a) {
        std::vector<int> count(n);
        for (auto& p : v) {
            uint32_t i = uint32_t(p.x * float(1u << a));
            uint32_t j = uint32_t(p.y * float(1u << (k - a)));
            if (++count[i * (1u << (k - a)) + j] > 1) return false;
        }
    }
    return true;
}

// Samples [first, first + count) of one pixel in dimension pair dim.
std::vector<glm::vec2> sobol_points(uint32_t spp, uint32_t pixel, uint32_t dim, uint32_t first,
                                    uint32_t count) {
    std::vector<gpu::SampleCase> cases;
    for (uint32_t s = 0; s < count; ++s) cases.push_back({pixel, first + s, dim, 1});
    return sample(gpu::SAMPLER_SOBOL, spp, cases);
}

TEST(ShaderSampling, SobolEpochsAreZeroTwoNets) {
    // Every epoch of 2^k samples is a (0,k,2)-net: the first (pixel 0) and the second (pixel 17),
    // in the pixel pair and a later one. The index permutation within an epoch keeps its set of
    // indices, and each block of digits' nested scramble keeps the elementary intervals.
    for (uint32_t k : {4u, 6u, 7u, 8u})
        for (uint32_t pixel : {0u, 17u})
            for (uint32_t dim : {0u, 3u}) {
                uint32_t n = 1u << k;
                EXPECT_TRUE(is_zero_two_net(sobol_points(n, pixel, dim, pixel == 0 ? 0 : n, n), k))
                    << "k " << k << " pixel " << pixel << " dim " << dim;
            }
}

TEST(ShaderSampling, SobolEpochsAccumulateIntoNets) {
    // With the epoch columns (host/render/sobol_epochs.h) the first 2^(k + r) samples of an
    // epoch of 2^k are a (0,k+r,2)-net, as a Sobol' sequence's are. Without them (zeros in
    // SceneGlobals) the second epoch repeats the first one's y, and no union is a net.
    for (uint32_t k : {0u, 3u, 4u, 7u})
        for (uint32_t r : {1u, 2u, 3u})
            for (uint32_t dim : {0u, 5u})
                EXPECT_TRUE(is_zero_two_net(sobol_points(1u << k, 9, dim, 0, 1u << (k + r)), k + r))
                    << "epoch 2^" << k << ", " << (1u << r) << " epochs, dim " << dim;
}

TEST(ShaderSampling, SobolEpochsAreCorrelatedLikeKenslers) {
    // Within an epoch of 2^k = 2^a x 2^b (a = k / 2) every cell of a row of the 2^a x 2^b grid
    // takes the same sub-column, and every cell of a column the same sub-row, as in correlated
    // multi-jittered sampling (Kensler 2013): the sub-column is a function of the row, the
    // sub-row of the column. An Owen-scrambled Sobol' net draws each cell's apart (the
    // sampler before; the chance that all rows agree by luck is nil).
    for (uint32_t k : {4u, 7u, 8u})
        for (uint32_t pixel : {2u, 31u}) {
            const uint32_t a = k / 2, b = k - a, n = 1u << k;
            auto v = sobol_points(n, pixel, 1, 0, n);
            std::vector<int> sub_column_of_row(1u << b, -1), sub_row_of_column(1u << a, -1);
            int disagree = 0;
            for (auto& p : v) {
                uint32_t column = uint32_t(p.x * float(1u << a));
                uint32_t row = uint32_t(p.y * float(1u << b));
                int sub_column = int(uint32_t(p.x * float(n)) % (1u << b));
                int sub_row = int(uint32_t(p.y * float(n)) % (1u << a));
                int& c = sub_column_of_row[row];
                int& r = sub_row_of_column[column];
                disagree += (c >= 0 && c != sub_column) + (r >= 0 && r != sub_row);
                c = sub_column;
                r = sub_row;
            }
            EXPECT_EQ(disagree, 0) << "k " << k << " pixel " << pixel;
        }
}

// The area of [0,1]^2 where n . (p - (0.5, 0.5)) > offset: the square clipped by one plane
// (Sutherland-Hodgman), then the shoelace formula.
double area_beyond_edge(glm::dvec2 n, double offset) {
    const glm::dvec2 square[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    std::vector<glm::dvec2> poly;
    auto f = [&](glm::dvec2 p) { return glm::dot(n, p - 0.5) - offset; };
    for (int k = 0; k < 4; ++k) {
        glm::dvec2 p = square[k], q = square[(k + 1) % 4];
        if (f(p) > 0) poly.push_back(p);
        if ((f(p) > 0) != (f(q) > 0)) poly.push_back(p + (q - p) * (f(p) / (f(p) - f(q))));
    }
    double area = 0;
    for (size_t k = 0; k < poly.size(); ++k) {
        glm::dvec2 p = poly[k], q = poly[(k + 1) % poly.size()];
        area += p.x * q.y - q.x * p.y;
    }
    return std::abs(area) / 2;
}

TEST(ShaderSampling, SobolIntegratesAnEdgeBetterThanJittered) {
    // An edge within one 2D pair, a silhouette in the pixel or a shadow's edge across a light,
    // is where CMJ beat Owen-scrambled Sobol' nets (by 12-16 % of squared error at 256 points,
    // tools/edge_samplers.py). drt's sobol keeps CMJ's correlation within a net; that tool
    // measures 0.87 of CMJ's squared error at 256 points. Here 4000 pixels, each a random
    // edge (angle and offset), estimate the area beyond it from 256 samples: the mean squared
    // error's relative standard error is about 2.3 % for each sampler, so "below jittered's"
    // holds by some 4.5 standard errors of the ratio, and fails for the sampler before (1.09).
    const uint32_t n = 256, pixels = 4000;
    std::vector<gpu::SampleCase> cases;
    for (uint32_t pixel = 0; pixel < pixels; ++pixel)
        for (uint32_t s = 0; s < n; ++s) cases.push_back({pixel, s, 0, 0});
    std::vector<glm::dvec2> normal(pixels);
    std::vector<double> offset(pixels), exact(pixels);
    uint64_t h = 0x9e3779b97f4a7c15ull;
    auto uniform = [&] {
        h ^= h << 13, h ^= h >> 7, h ^= h << 17;
        return double(h >> 11) / double(1ull << 53);
    };
    for (uint32_t i = 0; i < pixels; ++i) {
        double theta = 2 * M_PI * uniform();
        normal[i] = {std::cos(theta), std::sin(theta)};
        offset[i] = uniform() - 0.5;
        exact[i] = area_beyond_edge(normal[i], offset[i]);
    }
    auto mse = [&](uint32_t sampler) {
        auto v = sample(sampler, n, cases, 5);
        double sum = 0;
        for (uint32_t i = 0; i < pixels; ++i) {
            int beyond = 0;
            for (uint32_t s = 0; s < n; ++s)
                beyond += glm::dot(normal[i], glm::dvec2(v[i * n + s]) - 0.5) > offset[i];
            double e = double(beyond) / n - exact[i];
            sum += e * e;
        }
        return sum / pixels;
    };
    const double sobol = mse(gpu::SAMPLER_SOBOL), jittered = mse(gpu::SAMPLER_JITTERED);
    EXPECT_LT(sobol, jittered) << "sobol " << sobol << " jittered " << jittered;
    std::printf("squared error of an edge's area at 256 samples: sobol %.4g, jittered %.4g (%.3f)\n",
                sobol, jittered, sobol / jittered);
}

TEST(ShaderSampling, SobolTiesNoSamplesAcrossDimensionPairs) {
    // Each dimension pair takes its own permutation of the pixel's sample indices, so the pairs
    // are paired at random. Count the ordered pairs of samples (i, j) that lie in opposite
    // quadrants of [0,1)^2 in all of 8 dimension pairs: each quadrant holds a quarter of a
    // net's points, so a random pairing makes that 1 chance in 4^8 for each of the
    // 256 x 255 pairs, about 1 in all. A shuffle by nested scramble (Burley 2020) keeps the
    // index's lowest bit with the rest, so every sample has such a twin (the index that differs
    // in that bit, whose Sobol point is in the opposite quadrant of every pair): 256.
    const uint32_t n = 256, pairs = 8;
    for (uint32_t pixel : {3u, 40u}) {
        std::vector<gpu::SampleCase> cases;
        for (uint32_t s = 0; s < n; ++s)
            for (uint32_t d = 0; d < pairs; ++d) cases.push_back({pixel, s, d, 1});
        auto v = sample(gpu::SAMPLER_SOBOL, n, cases);
        auto quadrant = [&](uint32_t s, uint32_t d) {
            glm::vec2 p = v[s * pairs + d];
            return int(p.x * 2) * 2 + int(p.y * 2);
        };
        int twins = 0;
        for (uint32_t i = 0; i < n; ++i)
            for (uint32_t j = 0; j < n; ++j) {
                bool opposite = i != j;
                for (uint32_t d = 0; d < pairs && opposite; ++d)
                    opposite = quadrant(j, d) == (quadrant(i, d) ^ 3);
                twins += opposite;
            }
        EXPECT_LT(twins, 16) << "pixel " << pixel;
    }
}

TEST(ShaderSampling, SobolSecondDimensionMatchesTheRecurrence) {
    // sobol_dim1_digits computes the Pascal-matrix product in closed form; the reference here is
    // the textbook construction (Joe & Kuo; pbrt-v4's SobolSample): xor the direction number
    // v_k of every set bit k of the index, v_0 = 2^31, v_k = v_{k-1} xor (v_{k-1} >> 1).
    // Every index below 2^16, then 2^16 scattered 32-bit ones (the scrambled indices are).
    auto reference = [](uint32_t i) {
        uint32_t v = 1u << 31, r = 0;
        for (; i != 0; i >>= 1, v ^= v >> 1)
            if (i & 1u) r ^= v;
        return r;
    };
    std::vector<gpu::SampleCase> cases;
    for (uint32_t i = 0; i < (1u << 16); ++i) cases.push_back({0, i, 0, 4});
    for (uint32_t i = 0, h = 12345; i < (1u << 16); ++i) {
        h = h * 747796405u + 2891336453u;
        cases.push_back({0, h ^ (h >> 13), 0, 4});
    }
    auto v = sample(gpu::SAMPLER_SOBOL, 1, cases);
    for (size_t k = 0; k < cases.size(); ++k) {
        uint32_t got;
        std::memcpy(&got, &v[k].x, sizeof got);
        ASSERT_EQ(got, reference(cases[k].index)) << "index " << cases[k].index;
    }
}

TEST(ShaderSampling, SamplesArePureFunctionsOfPixelIndexAndDimension) {
    // The same case twice, in different positions of the dispatch, gives the same value.
    std::vector<gpu::SampleCase> cases;
    for (uint32_t i = 0; i < 256; ++i) cases.push_back({i % 7, i, i % 5, 1});
    std::vector<gpu::SampleCase> reversed(cases.rbegin(), cases.rend());
    for (uint32_t sampler : {gpu::SAMPLER_RANDOM, gpu::SAMPLER_JITTERED, gpu::SAMPLER_SOBOL}) {
        auto a = sample(sampler, 16, cases);
        auto b = sample(sampler, 16, reversed);
        for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[a.size() - 1 - i]);
    }
}

} // namespace
} // namespace drt::test
