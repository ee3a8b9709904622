// Shader unit tests of shaders/environment.glsl: the sample / pdf pair of an environment map
// (pixels hit in proportion to luminance x sin(theta): chi-square; the pdf it returns is what
// environment_pdf says of its direction, and integrates to the solid angle it covers; pixels
// of no light are never sampled; the rotation about +Y), and the uniform background's cosine
// sampling about the normal.
#include "harness.h"
#include "test_layout.h"

#include "environment_spv.h"

#include <cmath>

namespace drt::test {
namespace {

constexpr double PI_D = 3.14159265358979323846;

// A w x h map with a fixed pattern: luminance between 0.5 and 2 (so 1 / pdf varies little),
// coloured, and every seventh pixel black.
EnvironmentMap pattern_map(uint32_t w, uint32_t h, float rotation_deg) {
    EnvironmentMap m;
    m.width = w, m.height = h;
    m.rotation = rotation_deg * float(PI_D / 180.0);
    for (uint32_t k = 0; k < w * h; ++k) {
        float a = 0.5f + 1.5f * float((k * 2654435761u) % 1000u) / 1000.0f;
        m.radiance.push_back(k % 7 == 3 ? glm::vec3(0.0f) : a * glm::vec3(1.0f, 0.6f, 0.3f));
    }
    return m;
}

// The map pixel of world direction d, from docs/conventions.md's convention (not the
// kernel's code): local = R_y(-rotation) d, u = atan2(-x, z) / 2 pi, v = acos(y) / pi.
uint32_t pixel_of(const EnvironmentMap& m, glm::vec3 d) {
    double c = std::cos(m.rotation), s = std::sin(m.rotation);
    double x = c * d.x - s * d.z, y = d.y, z = s * d.x + c * d.z;
    double u = std::atan2(-x, z) / (2.0 * PI_D);
    if (u < 0.0) u += 1.0;
    double v = std::acos(std::clamp(y / std::sqrt(x * x + y * y + z * z), -1.0, 1.0)) / PI_D;
    uint32_t i = std::min(uint32_t(u * m.width), m.width - 1);
    uint32_t j = std::min(uint32_t(v * m.height), m.height - 1);
    return j * m.width + i;
}

std::vector<gpu::EnvResult> sample_environment(const Scene& scene, glm::vec3 n, uint32_t count) {
    FlatScene flat = flatten(scene);
    gpu::SceneGlobals g = make_globals(scene, flat, RenderSettings{});
    std::vector<gpu::EnvCase> cases;
    for (uint32_t i = 0; i < count; ++i) cases.push_back({n, i / 256, i % 256, 0, 0, 0});
    return run_cases<gpu::EnvResult>(DRT_SPIRV(environment_spv), cases, count, &flat, g,
                                     {scene_features(flat, g), gpu::SAMPLER_RANDOM});
}

// Chi-square's 99.99th percentile for k degrees of freedom (Wilson-Hilferty, z = 3.719).
double chi_square_limit(double k) {
    double a = 2.0 / (9.0 * k);
    return k * std::pow(1.0 - a + 3.719 * std::sqrt(a), 3.0);
}

TEST(ShaderEnvironment, MapSamplesFollowLuminanceTimesSinTheta) {
    Scene scene;
    scene.environment = pattern_map(16, 8, 30.0f);
    const EnvironmentMap& m = scene.environment;
    const uint32_t n = 160000;
    auto r = sample_environment(scene, glm::vec3(0, 1, 0), n);
    // The share of each pixel: luminance x sin(theta at the row's centre), normalised.
    std::vector<double> p(m.width * m.height);
    double total = 0;
    for (uint32_t k = 0; k < p.size(); ++k) {
        const glm::vec3& c = m.radiance[k];
        double lum = 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
        p[k] = lum * std::sin(PI_D * ((k / m.width) + 0.5) / m.height);
        total += p[k];
    }
    std::vector<int> counts(p.size(), 0);
    int same_pixel = 0;
    for (const auto& s : r) {
        uint32_t k = pixel_of(m, s.dir);
        counts[k]++;
        same_pixel += s.radiance == m.radiance[k];
    }
    double chi = 0;
    int bins = 0, in_black = 0;
    for (uint32_t k = 0; k < p.size(); ++k) {
        if (p[k] == 0.0) {
            in_black += counts[k];
            continue;
        }
        double e = n * p[k] / total;
        chi += (counts[k] - e) * (counts[k] - e) / e;
        ++bins;
    }
    EXPECT_LT(chi, chi_square_limit(bins - 1)) << bins << " bins";
    // Only a direction rounded across a pixel's edge may land in a black one.
    EXPECT_LE(in_black, int(n) / 1000);
    // The radiance returned is the pixel the direction lies in (but for edge roundings).
    EXPECT_GE(same_pixel, int(n) - int(n) / 1000);
}

TEST(ShaderEnvironment, MapPdfIsWhatEvaluationSaysAndIntegratesToTheLitSolidAngle) {
    Scene scene;
    scene.environment = pattern_map(16, 8, -75.0f);
    const EnvironmentMap& m = scene.environment;
    const uint32_t n = 160000;
    auto r = sample_environment(scene, glm::normalize(glm::vec3(0.3f, -1, 0.2f)), n);
    // E[1 / pdf] = the solid angle where pdf > 0: the non-black pixels, each
    // (2 pi / w) (cos theta_j - cos theta_j+1).
    double lit = 0;
    for (uint32_t k = 0; k < m.width * m.height; ++k) {
        if (m.radiance[k] == glm::vec3(0.0f)) continue;
        double j = k / m.width;
        lit += 2.0 * PI_D / m.width *
               (std::cos(PI_D * j / m.height) - std::cos(PI_D * (j + 1) / m.height));
    }
    double sum = 0;
    int agree = 0;
    for (const auto& s : r) {
        ASSERT_GT(s.pdf, 0.0f);
        ASSERT_NEAR(glm::length(s.dir), 1.0f, 1e-5f);
        sum += 1.0 / s.pdf;
        agree += std::abs(s.pdf_eval - s.pdf) <= 1e-3f * s.pdf && s.radiance_eval == s.radiance;
    }
    // The ratio of 1 / pdf over its mean stays within [0.25, 4]: its relative standard
    // error at n = 160,000 is below 0.25 %; 1 % is 4 of them at the worst.
    EXPECT_NEAR(sum / n / lit, 1.0, 0.01);
    // A direction within rounding (the device's sin, cos and atan) of a pixel's edge may be
    // looked up in its neighbour: allow 0.1 % (the edges' share of the square at 1e-5).
    EXPECT_GE(agree, int(n) - int(n) / 1000) << "sample and evaluation disagree";
}

TEST(ShaderEnvironment, UniformBackgroundIsCosineSampledAboutTheNormal) {
    Scene scene;
    scene.background = glm::vec3(1, 2, 3);
    const glm::vec3 normal = glm::normalize(glm::vec3(1, 2, -3));
    const uint32_t n = 100000;
    auto r = sample_environment(scene, normal, n);
    // Cosine-weighted: cos^2 is uniform on [0, 1] (pbrt-v3 13.6.3, Malley's method).
    std::vector<int> bins(50, 0);
    for (const auto& s : r) {
        float c = glm::dot(s.dir, normal);
        ASSERT_GE(c, -1e-6f);
        ASSERT_NEAR(s.pdf, std::max(c, 0.0f) / float(PI_D), 1e-6f);
        ASSERT_NEAR(s.pdf_eval, s.pdf, 1e-6f);
        ASSERT_EQ(s.radiance, glm::vec3(1, 2, 3));
        ASSERT_EQ(s.radiance_eval, glm::vec3(1, 2, 3));
        bins[std::min(49, int(c * c * 50))]++;
    }
    double chi = 0, e = n / 50.0;
    for (int b : bins) chi += (b - e) * (b - e) / e;
    EXPECT_LT(chi, chi_square_limit(49));
}

} // namespace
} // namespace drt::test
