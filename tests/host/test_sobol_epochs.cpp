// The `sobol` sampler's generator matrices, checked whole on the host: for every epoch of 2^m
// samples (m = 0..20) and every k from m to 32, the first 2^k points of (van der Corput, y) are
// a (0,k,2)-net. The shader tests sample a few of these cases on the device
// (ShaderSampling.SobolEpochsAccumulateIntoNets); this one covers the whole table of
// host/render/sobol_epochs.h, which tools/sobol_epochs.py generated.
#include "render/sampler.h"
#include "render/sobol_epochs.h"

#include <gtest/gtest.h>

#include <array>

namespace drt::test {
namespace {

// Sobol' dimension 1 of a small index, in the index's digit order: bit r is the xor of the
// index bits k whose binomial C(k, r) is odd (r's bits a subset of k's; Lucas).
uint32_t sobol_dim1_digits(uint32_t index) {
    uint32_t y = 0;
    for (uint32_t k = 0; k < 32; ++k)
        if ((index >> k) & 1u)
            for (uint32_t r = 0; r <= k; ++r)
                if ((r & k) == r) y ^= 1u << r;
    return y;
}

// y's generator matrix for an epoch of 2^m, one column an index bit (bit r of a column is y's
// digit r, the most significant first): the epoch's own columns as sampling.glsl's sobol_2d
// builds them (index i = hi 2^a + lo; y = Sobol'_b(hi) | Sobol'_a(lo) << b), then the table's.
std::array<uint32_t, 32> y_columns(uint32_t m) {
    const uint32_t a = m / 2, b = m - a;
    std::array<uint32_t, 32> c{};
    for (uint32_t k = 0; k < a; ++k) c[k] = sobol_dim1_digits(1u << k) << b;
    for (uint32_t k = a; k < m; ++k) c[k] = sobol_dim1_digits(1u << (k - a));
    for (uint32_t k = m; k < 32; ++k) c[k] = SOBOL_EPOCH_COLUMNS[m][k - m];
    return c;
}

// Rank over GF(2) of bit vectors.
uint32_t rank(std::array<uint32_t, 32> v, uint32_t n) {
    uint32_t r = 0;
    for (uint32_t bit = 0; bit < 32 && r < n; ++bit) {
        uint32_t p = r;
        while (p < n && !((v[p] >> bit) & 1u)) ++p;
        if (p == n) continue;
        std::swap(v[p], v[r]);
        for (uint32_t i = 0; i < n; ++i)
            if (i != r && ((v[i] >> bit) & 1u)) v[i] ^= v[r];
        ++r;
    }
    return r;
}

// With x's matrix the identity, the first 2^k points are a (0,k,2)-net exactly when for every
// d1 + d2 = k the d2 x d2 block of y's rows 0..d2-1 and columns d1..k-1 is nonsingular
// (Niederreiter's condition: x's top d1 digits fix index bits 0..d1-1, y's top d2 digits must
// then fix the rest).
bool is_net(const std::array<uint32_t, 32>& c, uint32_t k) {
    for (uint32_t d1 = 0; d1 <= k; ++d1) {
        const uint32_t d2 = k - d1;
        const uint32_t mask = d2 == 32 ? ~0u : (1u << d2) - 1u;
        std::array<uint32_t, 32> block{};
        for (uint32_t j = 0; j < d2; ++j) block[j] = c[d1 + j] & mask;
        if (rank(block, d2) != d2) return false;
    }
    return true;
}

TEST(SobolEpochs, EveryPrefixFromTheEpochOnIsANet) {
    for (uint32_t m = 0; m <= gpu::SOBOL_EPOCH_LOG2_MAX; ++m) {
        const auto c = y_columns(m);
        for (uint32_t k = m; k <= 32; ++k) EXPECT_TRUE(is_net(c, k)) << "m " << m << " k " << k;
    }
}

TEST(SobolEpochs, TheCheckRejectsColumnsThatAreNotANet) {
    // The same check on Sobol's dimension-1 columns past the epoch (what an epoch of
    // correlated points does not extend to): 2^(m+1) points are then no net for m = 8.
    auto c = y_columns(8);
    for (uint32_t k = 8; k < 32; ++k) c[k] = sobol_dim1_digits(1u << k);
    EXPECT_TRUE(is_net(c, 8));
    EXPECT_FALSE(is_net(c, 9));
}

TEST(SobolEpochs, TheGlobalsCarryTheTableForPowersOfTwoOnly) {
    gpu::SceneGlobals g{};
    pack_sobol_epochs(256, g);
    for (uint32_t k = 0; k < 24; ++k)
        EXPECT_EQ(g.sobol_epoch_columns[k / 4][k % 4], SOBOL_EPOCH_COLUMNS[8][k]) << k;
    for (uint32_t spp : {0u, 3u, 200u, (1u << 21)}) {
        pack_sobol_epochs(spp, g);
        for (uint32_t k = 0; k < 32; ++k) EXPECT_EQ(g.sobol_epoch_columns[k / 4][k % 4], 0u);
    }
}

} // namespace
} // namespace drt::test
