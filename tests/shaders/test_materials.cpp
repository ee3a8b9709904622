// Shader unit tests of shaders/materials.glsl: the exact dielectric Fresnel reflectance against
// double precision (Hecht, "Optics", 4.6; pbrt-v3 8.2.1), its normal-incidence value
// ((n - 1)/(n + 1))^2, and total internal reflection past the critical angle.
#include "harness.h"
#include "test_layout.h"

#include "materials_spv.h"

#include <cmath>
#include <random>

namespace drt::test {
namespace {

double fresnel(double cos_i, double n_i, double n_t) {
    double sin2_t = (n_i / n_t) * (n_i / n_t) * (1 - cos_i * cos_i);
    if (sin2_t >= 1) return 1;
    double cos_t = std::sqrt(1 - sin2_t);
    double rs = (n_i * cos_i - n_t * cos_t) / (n_i * cos_i + n_t * cos_t);
    double rp = (n_t * cos_i - n_i * cos_t) / (n_t * cos_i + n_i * cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

TEST(ShaderMaterials, FresnelMatchesTheExactDielectricFormula) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(0.0f, 1.0f), eta(1.0f, 2.5f);
    std::vector<gpu::FresnelCase> cases;
    for (int i = 0; i < 10000; ++i) {
        float n = eta(rng);
        bool inside = i % 2;
        cases.push_back({u(rng), inside ? n : 1.0f, inside ? 1.0f : n, 0});
    }
    auto res = run_cases<gpu::FresnelResult>(DRT_SPIRV(materials_spv), cases, cases.size());
    int tir = 0;
    for (size_t i = 0; i < cases.size(); ++i) {
        double want = fresnel(cases[i].cos_i, cases[i].n_i, cases[i].n_t);
        tir += want == 1.0;
        // Near the critical angle the slope is infinite; elsewhere float agrees to ~1e-6.
        double sin2_t = std::pow(cases[i].n_i / cases[i].n_t, 2) * (1 - std::pow(cases[i].cos_i, 2));
        if (std::abs(sin2_t - 1) < 1e-3) continue;
        EXPECT_NEAR(res[i].reflectance, want, 2e-5) << i;
    }
    EXPECT_GT(tir, 500); // from inside, total internal reflection happens often
}

TEST(ShaderMaterials, FresnelAtNormalIncidenceIsTheSquaredRatio) {
    // At cos_i = 1 both polarisations give ((n_t - n_i)/(n_t + n_i))^2, e.g. 0.04 for glass.
    std::vector<gpu::FresnelCase> cases;
    for (float n : {1.0f, 1.33f, 1.5f, 2.0f, 2.42f}) {
        cases.push_back({1.0f, 1.0f, n, 0});
        cases.push_back({1.0f, n, 1.0f, 0});
    }
    auto res = run_cases<gpu::FresnelResult>(DRT_SPIRV(materials_spv), cases, cases.size());
    for (size_t i = 0; i < cases.size(); ++i) {
        double n = std::max(cases[i].n_i, cases[i].n_t);
        EXPECT_NEAR(res[i].reflectance, std::pow((n - 1) / (n + 1), 2), 1e-6) << "n " << n;
        EXPECT_NEAR(res[i].cos_t, 1.0f, 1e-6);
    }
    EXPECT_NEAR(res[4].reflectance, 0.04, 1e-6);
}

TEST(ShaderMaterials, FresnelIsOneForIorZero) {
    // KHR_materials_ior's ior 0 means an infinite index, where Fresnel must be 1; the loader
    // stands INFINITE_IOR for it. Exactly 1 from either side at every angle a float cosine
    // takes, grazing included, so no ray is ever refracted into (or out of) such a surface.
    std::vector<gpu::FresnelCase> cases;
    for (float c : {1.0f, 0.9f, 0.5f, 0.1f, 1e-3f, 1e-6f, 1e-9f, 0.0f}) {
        cases.push_back({c, 1.0f, INFINITE_IOR, 0});
        cases.push_back({c, INFINITE_IOR, 1.0f, 0});
    }
    auto res = run_cases<gpu::FresnelResult>(DRT_SPIRV(materials_spv), cases, cases.size());
    for (size_t i = 0; i < cases.size(); ++i)
        EXPECT_EQ(res[i].reflectance, 1.0f) << "cos " << cases[i].cos_i << " from "
                                            << (i % 2 ? "inside" : "outside");
}

} // namespace
} // namespace drt::test
