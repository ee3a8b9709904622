// Stability tests: where sampling methods are known to fail, drt fails the known way and no
// worse. Aliasing of the regular grid against an analytic coverage reference, the 1/spp noise
// of random sampling, self-intersection far from the origin and at millimetre scale, fireflies,
// degenerate input, long accumulation (exact integer sums), determinism and BVH-independence. Each expected
// value says where it comes from; docs/stability.md lists them with the measured values.
#include "images/helpers.h"
#include "meshes.h"
#include "scene/gltf.h"
#include "temp_dir.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace drt::test {
namespace {

namespace fs = std::filesystem;
using glm::dvec3;
using glm::vec3;

// docs/conventions.md "Measuring": mean over pixels and RGB of (x - ref)^2 / (ref^2 + 0.01).
double rel_mse(const Image& im, const std::vector<double>& ref_rgb) {
    double s = 0;
    size_t n = size_t(im.width) * im.height;
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            double r = ref_rgb[3 * i + c], d = im.rgba[4 * i + c] - r;
            s += d * d / (r * r + 0.01);
        }
    return s / double(3 * n);
}

double max_abs(const Image& im) {
    double m = 0;
    for (float v : im.rgba) m = std::max(m, double(std::abs(v)));
    return m;
}

// ---- Aliasing of regular sampling -----------------------------------------------------------

// Vertical emissive stripes (radiance 1, black elsewhere) at distance 1 in front of a 32 x 8
// camera whose view plane spans x in [-1, 1] (tan(fov/2) = 0.25, aspect 4: camera.glsl maps
// film x linearly to that range), so a pixel is 1/16 wide. Stripe k covers
// [k P, k P + P/2) with P = pixel / 8.05: 8.05 cycles per pixel, above the Nyquist limit n/2
// of every n x n grid with n <= 16.
constexpr double STRIPE_CYCLES = 8.05;
constexpr double PIXEL_WIDTH = 2.0 / 32.0;
constexpr double STRIPE_PERIOD = PIXEL_WIDTH / STRIPE_CYCLES;

Scene stripe_scene() {
    Scene s;
    s.materials.push_back(emitter(vec3(1.0f)));
    for (int k = int(std::floor(-1.0 / STRIPE_PERIOD)) - 1; k * STRIPE_PERIOD < 1.0; ++k)
        quad(s, vec3(float(k * STRIPE_PERIOD), -1, -1), vec3(float(STRIPE_PERIOD / 2), 0, 0),
             vec3(0, 2, 0), 0);
    s.camera = camera_at(vec3(0), 2.0f * std::atan(0.25f));
    return s;
}

// Exact fraction of [x0, x1] the stripes cover: the measure of the union of [kP, kP + P/2).
double stripe_coverage(double x0, double x1) {
    double covered = 0;
    for (long k = long(std::floor(x0 / STRIPE_PERIOD)) - 1; k * STRIPE_PERIOD < x1; ++k) {
        double a = std::max(x0, k * STRIPE_PERIOD), b = std::min(x1, (k + 0.5) * STRIPE_PERIOD);
        covered += std::max(0.0, b - a);
    }
    return covered / (x1 - x0);
}

// The analytic reference: each pixel's true box-filtered value (its stripe coverage).
std::vector<double> stripe_reference() {
    std::vector<double> ref;
    for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 32; ++x) {
            double c = stripe_coverage(-1.0 + x * PIXEL_WIDTH, -1.0 + (x + 1) * PIXEL_WIDTH);
            ref.insert(ref.end(), {c, c, c});
        }
    return ref;
}

TEST(Stability, RegularGridAliasesFineStripesWhileJitteredConverges) {
    Scene s = stripe_scene();
    std::vector<double> ref = stripe_reference();
    RenderSettings rs;
    rs.width = 32;
    rs.height = 8;
    rs.max_bounces = 0;
    std::vector<double> regular, jittered;
    for (uint32_t spp : {1u, 4u, 16u, 64u}) {
        rs.spp = spp;
        rs.sampler = gpu::SAMPLER_REGULAR;
        Image r = render(s, rs);
        regular.push_back(rel_mse(r, ref));
        // The grid of n = sqrt(spp) columns samples x = (i + 0.5) / n of each pixel: at 8.05
        // cycles per pixel every column sits at almost the same stripe phase (8.05 / n cycles
        // apart, n | 8), so a pixel reads ~0 or ~1 where the truth is ~0.5: a beat pattern of
        // period 1 / 0.05 = 20 pixels that more samples below the Nyquist rate cannot remove.
        // The error is structure, not noise: another seed gives the same image, bit for bit.
        RenderSettings other = rs;
        other.seed = 12345;
        Image r2 = render(s, other);
        EXPECT_EQ(r.rgba, r2.rgba) << "regular grid depends on the seed at spp " << spp;
        rs.sampler = gpu::SAMPLER_JITTERED;
        jittered.push_back(rel_mse(render(s, rs), ref));
        std::printf("[ aliasing ] spp %3u  relMSE regular %.4f  jittered %.4f\n", spp,
                    regular.back(), jittered.back());
    }
    // Regular: the beat makes |x - ref| ~ 0.5 on most pixels at every n | 8, relMSE ~ 0.25 /
    // 0.26 ~ 0.9; it must not fall: within a factor 2 of its 1-spp value all the way to 64.
    for (double e : regular) {
        EXPECT_GT(e, 0.5 * regular[0]);
        EXPECT_GT(e, 0.3);
    }
    // Jittered: one uniform point per stratum of width 1/8 pixel ~ one stripe period, so the
    // samples are nearly independent coin flips and the error falls as 1/spp (factor 64 from
    // 1 to 64 spp); 256 pixels give the relMSE to ~10%, so a factor 16 is a safe floor.
    EXPECT_LT(jittered[3], jittered[0] / 16.0);
    EXPECT_LT(jittered[3], regular[3] / 16.0);
}

// ---- Random sampling noise ------------------------------------------------------------------

// test_effects' soft shadow scene (floor under a square light, a black square half over it):
// direct lighting with penumbra, the integrand random sampling sees as noise.
Scene penumbra_scene(dvec3 offset = dvec3(0), double scale = 1.0) {
    Scene s;
    s.materials = {diffuse(vec3(0.5f)), emitter(vec3(5.0f)), diffuse(vec3(0.0f))};
    auto P = [&](double x, double y, double z) { return vec3(offset + scale * dvec3(x, y, z)); };
    // Corners are placed in double then rounded once, so the far copies are the nearest floats
    // to the scene at the origin moved there (their edges are computed from rounded corners).
    auto quad_at = [&](dvec3 c, dvec3 a, dvec3 b, uint32_t m) {
        s.triangles.push_back(tri(P(c.x, c.y, c.z), P(c.x + a.x, c.y + a.y, c.z + a.z),
                                  P(c.x + a.x + b.x, c.y + a.y + b.y, c.z + a.z + b.z), m));
        s.triangles.push_back(tri(P(c.x, c.y, c.z),
                                  P(c.x + a.x + b.x, c.y + a.y + b.y, c.z + a.z + b.z),
                                  P(c.x + b.x, c.y + b.y, c.z + b.z), m));
        // tri() takes the normal of the rounded corners; keep the exact one.
        glm::vec3 n = glm::normalize(glm::vec3(glm::cross(a, b)));
        for (size_t i = s.triangles.size() - 2; i < s.triangles.size(); ++i)
            s.triangles[i].n[0] = s.triangles[i].n[1] = s.triangles[i].n[2] = n;
    };
    quad_at({-5, 0, 5}, {10, 0, 0}, {0, 0, -10}, 0);         // floor, faces up
    quad_at({-0.5, 2, -0.5}, {1, 0, 0}, {0, 0, 1}, 1);       // light, faces down
    quad_at({0, 1, -1}, {1, 0, 0}, {0, 0, 2}, 2);            // occluder over x in [0, 1]
    s.camera = camera_down(P(0, 0.5, 0), 2.0f * std::atan(1.6f));
    return s;
}

TEST(Stability, RandomSamplingVarianceFallsAsOneOverSpp) {
    // Independent samples: the variance of a pixel mean of n samples is sigma^2 / n exactly,
    // so var(4 spp) / var(64 spp) = 16. Estimated from 16 seeds on 256 pixels: the relative
    // error of a variance from 16 samples is sqrt(2 / 15) ~ 0.37 per pixel, ~0.026 averaged
    // over the ~200 noisy pixels, ~0.04 for a ratio: 16 x [0.75, 1.25] is over 6 sigma.
    Scene s = penumbra_scene();
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.max_bounces = 1;
    rs.sampler = gpu::SAMPLER_RANDOM;
    std::vector<double> var;
    for (uint32_t spp : {4u, 16u, 64u}) {
        rs.spp = spp;
        const int seeds = 16;
        std::vector<double> sum(256, 0.0), sum2(256, 0.0);
        for (int k = 0; k < seeds; ++k) {
            rs.seed = 100 + k;
            Image im = render(s, rs);
            for (size_t i = 0; i < 256; ++i) {
                double v = im.rgba[4 * i];
                sum[i] += v;
                sum2[i] += v * v;
            }
        }
        double mean_var = 0;
        for (size_t i = 0; i < 256; ++i)
            mean_var += (sum2[i] - sum[i] * sum[i] / seeds) / (seeds - 1) / 256.0;
        var.push_back(mean_var);
        std::printf("[ noise ] random spp %2u: mean pixel variance across seeds %.4g\n", spp,
                    mean_var);
    }
    double r1 = var[0] / var[1], r2 = var[1] / var[2];
    std::printf("[ noise ] ratios 4->16: %.3f, 16->64: %.3f (1/spp predicts 4)\n", r1, r2);
    EXPECT_NEAR(var[0] / var[2], 16.0, 16.0 * 0.25);
    EXPECT_NEAR(r1, 4.0, 4.0 * 0.25);
    EXPECT_NEAR(r2, 4.0, 4.0 * 0.25);
}

// ---- Self-intersection far from the origin and at millimetre scale --------------------------

// The penumbra scene moved to `offset` (every axis: a floor at y = 0 would otherwise keep the
// near-origin offset of offset_ray in y) or scaled, against the same scene at the origin with
// the same samples (the same seed: sample s of pixel p is the same numbers). Differences can
// come only from float geometry: corners rounded to ULP(|offset|) (1e-3 at 1e4, 8e-3 at 1e5,
// against a floor footprint of 0.1 per pixel and a 1 x 1 light) and from the ray offsets. So:
//  - umbra pixels (the whole light hidden; analytically 0, test_effects' shadow_expected) stay
//    exactly 0: any light there is a leak;
//  - each column mean (16 pixels) matches the origin's within 1% of the unoccluded value: a
//    corner moved by 8e-3 changes a penumbra column by under 1%; acne (a surface shadowing
//    itself) would darken whole columns by far more.
void expect_like_origin(const char* what, dvec3 offset, double scale) {
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 256;
    rs.max_bounces = 1;
    Image origin = render(penumbra_scene(), rs);
    Image moved = render(penumbra_scene(offset, scale), rs);
    expect_finite(moved);
    // Radiance is scale-free (the same solid angles), so the images compare directly.
    double full = mean_red(origin, 0, 0, 8, 16); // x < 0: the unoccluded half (not umbra)
    int umbra = 0, leaks = 0;
    double worst = 0;
    for (uint32_t i = 0; i < 16; ++i) {
        double a = mean_red(origin, i, 0, i + 1, 16), b = mean_red(moved, i, 0, i + 1, 16);
        worst = std::max(worst, std::abs(a - b) / full);
        EXPECT_NEAR(b, a, 0.01 * full) << what << ": column " << i;
        // Floor x of column i: 0.8 (2 (i + 0.5) / 16 - 1); umbra where x > 0.5 + margin (the
        // occluder's shadow of the whole light, test_effects' shadow_expected: -x_p <= -0.5).
        if (0.8 * (2.0 * i / 16.0 - 1.0) > 0.52) {
            for (uint32_t j = 0; j < 16; ++j) {
                ++umbra;
                EXPECT_EQ(pixel(origin, i, j).x, 0.0f) << "origin umbra " << i << "," << j;
                if (pixel(moved, i, j).x != 0.0f) ++leaks;
            }
        }
    }
    std::printf("[ offsets ] %s: worst column difference %.3g of unoccluded, %d/%d umbra "
                "pixels lit\n", what, worst, leaks, umbra);
    EXPECT_GT(umbra, 0);
    EXPECT_EQ(leaks, 0) << what << ": light leaks into the umbra";
}

// These found two bugs (docs/stability.md): shadow rays that kept p's distance from their
// offset origin, and the light's own surface counted as an occluder once the rounded end of a
// shadow ray passed it; both fixed (integrate.glsl shadowed(), bvh.glsl's `to`).
TEST(Stability, SceneTenThousandUnitsAwayRendersLikeAtTheOrigin) {
    expect_like_origin("offset 1e4", dvec3(1e4, 1e4, -1e4), 1.0);
}

// This one needed ray origins offset by the hit point's error bound (integrate.glsl
// offset_ray): the 4 ULPs used before lifted shadow rays by 0.03 units here, 1.2% off.
TEST(Stability, SceneHundredThousandUnitsAwayRendersLikeAtTheOrigin) {
    expect_like_origin("offset 1e5", dvec3(1e5, 1e5, -1e5), 1.0);
}

TEST(Stability, MillimetreScaleSceneRendersLikeAtMetreScale) {
    expect_like_origin("scale 1e-3", dvec3(0), 1e-3);
}

// A faceted convex mesh in a white furnace, and the same mesh seen from inside, at the origin,
// far from it and at millimetre scale. Where the offsets fall short of the hit point's rounding,
// a ray leaving one facet meets a neighbour (acne), or starts on the far side of the surface
// and escapes through it (a leak). Both are exact (without offsets, 1e5 gives 135 and 168):
//  - outside: a diffuse convex surface under background 1 returns exactly its albedo a on
//    every sample (the bounce escapes; pbrt's furnace), so with one bounce any ray meeting
//    the mesh again makes a sample 0 and its pixel falls below a;
//  - inside, with no emitter: every path stays in the closed mesh, so every pixel is exactly
//    0 and any path that slipped out to the background shows.
void expect_no_acne_no_leaks(const char* what, dvec3 offset, double scale) {
    Scene s;
    s.materials = {diffuse(vec3(0.5f))};
    s.triangles = icosphere(3, offset, scale, /*flat=*/true); // 1280 facets
    s.background = vec3(1.0f);
    auto at = [&](dvec3 p) { return vec3(offset + scale * p); };
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 16;
    rs.max_bounces = 1;
    s.camera = camera_at(at(dvec3(0, 0, 4)), 0.35f); // the sphere fills the frame
    Image outside = render(s, rs);
    int below = 0;
    for (uint32_t y = 0; y < 16; ++y)
        for (uint32_t x = 0; x < 16; ++x) below += pixel(outside, x, y).x < 0.5f - 1e-5f;
    EXPECT_NEAR(pixel(outside, 8, 8).x, 0.5f, 1e-5f) << what;
    EXPECT_EQ(below, 0) << what << ": pixels darkened by rays meeting the mesh again";
    rs.max_bounces = 6;
    s.camera = camera_at(at(dvec3(0.1, -0.2, 0.3)), 1.2f);
    Image inside = render(s, rs);
    int lit = 0;
    for (uint32_t y = 0; y < 16; ++y)
        for (uint32_t x = 0; x < 16; ++x) lit += pixel(inside, x, y).x != 0.0f;
    EXPECT_EQ(lit, 0) << what << ": light leaked into the closed mesh";
    std::printf("[ offsets ] %s icosphere: %d pixels with acne outside, %d leaking inside\n",
                what, below, lit);
}

TEST(Stability, FacetedMeshHasNoAcneAndNoLeaksNearAndFarFromTheOrigin) {
    expect_no_acne_no_leaks("origin", dvec3(0), 1.0);
    expect_no_acne_no_leaks("offset 1e4", dvec3(1e4, -1e4, 1e4), 1.0);
    expect_no_acne_no_leaks("offset 1e5", dvec3(-1e5, 1e5, 1e5), 1.0);
    expect_no_acne_no_leaks("scale 1e-3", dvec3(0), 1e-3);
}

// ---- Fireflies ------------------------------------------------------------------------------

TEST(Stability, FirefliesThroughRoughMetalStayBoundedAndAreReported) {
    // A small bright sphere light (radius 0.02, radiance 2000) seen in a rough metal floor
    // (albedo 0.9, roughness 0.3). With BSDF sampling alone (--light-samples 0) a reflected ray
    // rarely finds the light, and when it does the sample carries albedo x radiance = 1800
    // (scatter_metal's weight is the albedo), the largest value any sample can have: fireflies.
    // With next-event estimation from the metal lobe's density and MIS (the default), the light
    // is sampled directly and the BSDF hits are weighted down, so they shrink. drt has no
    // sample clamping (docs/stability.md); this prints both.
    Scene s = metal_floor_under_sphere_light(0.9f, 0.3f, 0.02f, 2000.0f, 0.5f);
    RenderSettings rs;
    rs.width = rs.height = 32;
    rs.spp = 16;
    rs.max_bounces = 1;
    SeedStats st[2];
    for (uint32_t nee : {0u, 1u}) {
        rs.light_samples = nee;
        st[nee] = seed_stats(s, rs, 6, 0);
        std::printf("[ fireflies ] light samples %u, 16 spp x 6 seeds: largest pixel %.1f, "
                    "image mean %.3f, median pixel %.3g, mean pixel variance %.3g, largest "
                    "pixel variance %.3g\n",
                    nee, st[nee].largest, st[nee].image_mean, st[nee].median_pixel,
                    st[nee].mean_pixel_variance, st[nee].largest_pixel_variance);
        EXPECT_LE(st[nee].largest, 1800.0 * (1 + 1e-5));
    }
    // BSDF sampling alone does make fireflies (else the test would measure nothing): some
    // pixel of 16 samples caught the light, worth 1800 / 16 = 112 at least, far above the
    // median. Next-event estimation brings the largest pixel and the variance down tenfold.
    EXPECT_GE(st[0].largest, 1800.0 / 16 * 0.999);
    EXPECT_GT(st[0].largest, 100.0 * st[0].median_pixel);
    EXPECT_LT(st[1].largest, st[0].largest / 10.0);
    EXPECT_LT(st[1].mean_pixel_variance, st[0].mean_pixel_variance / 10.0);
}

// ---- Degenerate input -----------------------------------------------------------------------

// A lit room for the degenerate additions: floor, square light, a sphere.
Scene lit_room() {
    Scene s;
    s.materials = {diffuse(vec3(0.6f)), emitter(vec3(4.0f)), diffuse(vec3(0.5f, 0.4f, 0.3f))};
    quad(s, vec3(-3, 0, 3), vec3(6, 0, 0), vec3(0, 0, -6), 0);
    quad(s, vec3(-0.5f, 2, -2.5f), vec3(1, 0, 0), vec3(0, 0, 1), 1);
    s.spheres.push_back({vec3(0.6f, 0.4f, -2), 0.4f, 2, 0});
    s.camera = camera_at(vec3(0, 1, 1), 1.0f);
    return s;
}

Triangle raw_tri(vec3 a, vec3 b, vec3 c, uint32_t material) {
    Triangle t;
    t.p[0] = a, t.p[1] = b, t.p[2] = c;
    t.n[0] = t.n[1] = t.n[2] = vec3(0, 1, 0); // a zero-area face has no normal of its own
    t.material = material;
    return t;
}

TEST(Stability, DegeneratePrimitivesAreInvisibleAndNeverNaN) {
    // Zero-area triangles (collinear and coincident vertices, diffuse and emissive), spheres of
    // radius 0 (diffuse and emissive) and a black-body "light" of zero emission have no area to
    // hit or to sample, so the image must equal the room without them: the watertight test
    // rejects det = 0, the sphere test hits only along a measure-zero set, and flatten() lists
    // no light of zero power. The same samples are drawn (they do not depend on the scene), so
    // only BVH traversal order differs: the images agree to float rounding.
    Scene base = lit_room();
    Scene s = base;
    s.materials.push_back(emitter(vec3(10.0f)));
    s.materials.push_back(emitter(vec3(0.0f)));
    const uint32_t light = 3, dark = 4;
    s.triangles.push_back(raw_tri(vec3(-1, 0.5f, -2), vec3(0, 1, -2), vec3(1, 1.5f, -2), 0));
    s.triangles.push_back(raw_tri(vec3(0, 1, -1.5f), vec3(0, 1, -1.5f), vec3(0, 1, -1.5f), 0));
    s.triangles.push_back(raw_tri(vec3(-1, 1, -2), vec3(1, 1, -2), vec3(0, 1, -2), light));
    s.triangles.push_back(raw_tri(vec3(0.2f, 0.3f, -1), vec3(0.2f, 0.3f, -1),
                                  vec3(0.7f, 0.3f, -1), light));
    s.spheres.push_back({vec3(-0.5f, 0.5f, -1.5f), 0.0f, 0, 0});
    s.spheres.push_back({vec3(-0.2f, 0.8f, -1.2f), 0.0f, light, 0});
    s.triangles.push_back(raw_tri(vec3(-2, 0.01f, -2), vec3(-2, 0.01f, -2),
                                  vec3(-1, 0.01f, -2), dark)); // a zero-emission emitter
    PunctualLight off;
    off.position = vec3(0, 1.5f, -1);
    off.intensity = vec3(0.0f); // zero power: skipped, no shadow ray
    s.punctual_lights.push_back(off);
    FlatScene flat = flatten(s);
    ASSERT_EQ(flat.lights.size(), 1u) << "only the square light's two triangles have power";
    EXPECT_EQ(flat.lights[0].kind, gpu::LIGHT_QUAD) << "and they make one quad";
    RenderSettings rs;
    rs.width = rs.height = 24;
    rs.spp = 16;
    rs.max_bounces = 3;
    Image want = render(base, rs);
    Image got = render(s, rs);
    expect_finite(got);
    double worst = 0;
    for (size_t i = 0; i < got.rgba.size(); ++i)
        worst = std::max(worst, double(std::abs(got.rgba[i] - want.rgba[i])) /
                                    (std::abs(want.rgba[i]) + 1e-3));
    std::printf("[ degenerate ] largest relative difference from the room without them %.3g\n",
                worst);
    EXPECT_LT(worst, 1e-5);
}

TEST(Stability, GrazingRaysAlongAFloorStayFinite) {
    // The camera's eye lies in the floor's plane, looking along it: half the primary rays
    // graze (direction . normal -> 0, t -> infinity) and the hits they find are at the far
    // edge, where the offset ray origin and the light's cosine are both ~0. Nothing may become
    // NaN or Inf, and the lit floor seen further down stays non-negative.
    Scene s = lit_room();
    s.camera = camera_at(vec3(0, 0, 2.9f), 0.8f);
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 16;
    for (uint32_t sampler : {gpu::SAMPLER_JITTERED, gpu::SAMPLER_RANDOM, gpu::SAMPLER_SOBOL}) {
        rs.sampler = sampler;
        Image im = render(s, rs);
        expect_finite(im);
        for (float v : im.rgba) EXPECT_GE(v, 0.0f);
    }
}

TEST(Stability, ExtremeLensAndShutterValuesStayFinite) {
    // apertureRadius 0 (pinhole), huge (1e6 with focus 1: lens points far outside the scene),
    // focusDistance tiny (1e-6: every ray crosses at the eye), shutterOpen = shutterClose with
    // the default scene's moving ball (posed at shutterOpen, motion compiled out): finite.
    Scene base = load_gltf(std::string(DRT_SCENES) + "/default.gltf");
    struct Case {
        const char* what;
        float aperture, focus, open, close;
    };
    for (Case c : {Case{"aperture 0", 0.0f, 1.0f, 0.0f, 1.0f},
                   Case{"aperture 1e6", 1e6f, 1.0f, 0.0f, 1.0f},
                   Case{"focus 1e-6", 0.1f, 1e-6f, 0.0f, 1.0f},
                   Case{"shutter [0.5, 0.5]", 0.06f, 7.0f, 0.5f, 0.5f}}) {
        Scene s = base;
        s.camera.aperture_radius = c.aperture;
        s.camera.focus_distance = c.focus;
        s.camera.shutter_open = c.open;
        s.camera.shutter_close = c.close;
        RenderSettings rs;
        rs.width = rs.height = 12;
        rs.spp = 4;
        Image im = render(s, rs);
        for (float v : im.rgba) ASSERT_TRUE(std::isfinite(v)) << c.what;
        std::printf("[ lens ] %s: largest value %.3g\n", c.what, max_abs(im));
    }
}

// ---- Sample counts 1 and 2^20, long accumulation --------------------------------------------


TEST(Stability, OneAndTwoToTheTwentySamplesPerPixel) {
    // One pixel looking straight down (fov 0.002 rad: a 1 mm footprint at 0.5) at a floor of
    // albedo 0.5 under a 1 x 1 light of radiance 5 at height 2: the pixel is a / pi * E with E
    // from Lambert's formula, the footprint's spread of E being ~1e-7 relative. At 1 spp the
    // value is finite; at 2^20 spp (MAX_SPP, the largest --spp) it matches to 1e-3: the
    // estimator's relative sd per sample is below 1, so 2^20 samples give ~1e-3 / 3 or less.
    Scene s = penumbra_scene();
    s.triangles.resize(4); // floor and light only
    s.camera = camera_down(vec3(0, 0.5f, 0), 0.002f);
    double expected = 0.5 / glm::pi<double>() *
                      polygon_irradiance({0, 0, 0}, {0, 1, 0},
                                         {{-0.5, 2, -0.5}, {0.5, 2, -0.5}, {0.5, 2, 0.5},
                                          {-0.5, 2, 0.5}}, 5.0);
    RenderSettings rs;
    rs.width = rs.height = 1;
    rs.max_bounces = 1;
    rs.spp = 1;
    Image one = render(s, rs);
    expect_finite(one);
    rs.spp = 1u << 20;
    Image many = render(s, rs);
    expect_finite(many);
    std::printf("[ spp ] 1 spp %.6f, 2^20 spp %.6f, Lambert %.6f (relative error %.2g)\n",
                pixel(one, 0, 0).x, pixel(many, 0, 0).x, expected,
                pixel(many, 0, 0).x / expected - 1.0);
    EXPECT_NEAR(pixel(many, 0, 0).x, expected, 1e-3 * expected);
}

// Every sample of an emitter filling the view is exactly its radiance (L, 3L, 7L), L = 0.1f;
// after 10^5 samples the mean must be exactly that float. Each sample is a whole number of
// 2^-64 units (0.1f = 13421773 x 2^-27) and the film adds them as integers (film.glsl), so the
// sum is exact and sum / count rounds back to L itself. A plain float running sum drifts (each
// add to a sum near 10^4 rounds by up to ULP/2 = 5e-4, biased for a constant addend), which
// the C++ float sum below shows: that is the failure this test would catch.
void expect_exact_accumulation(uint32_t sampler) {
    const float L = 0.1f;
    Scene s;
    s.materials.push_back(emitter(vec3(L, 3 * L, 7 * L)));
    quad(s, vec3(-10, -10, -2), vec3(20, 0, 0), vec3(0, 20, 0), 0);
    s.camera = camera_at(vec3(0), 0.8f);
    RenderSettings rs;
    rs.width = rs.height = 2;
    rs.max_bounces = 0;
    rs.sampler = sampler;
    double worst = 0;
    for (uint32_t n : {1000u, 10000u, 100000u}) {
        rs.spp = n;
        Image im = render(s, rs);
        worst = 0;
        for (uint32_t y = 0; y < 2; ++y)
            for (uint32_t x = 0; x < 2; ++x)
                for (int c = 0; c < 3; ++c) {
                    double want = double((c == 0 ? 1 : c == 1 ? 3 : 7) * L);
                    worst = std::max(worst, std::abs(pixel(im, x, y)[c] - want) / want);
                }
        std::printf("[ film ] sampler %u, %u samples: worst relative error %.3g\n", sampler, n,
                    worst);
    }
    float naive = 0.0f;
    for (int i = 0; i < 100000; ++i) naive += L;
    double naive_err = std::abs(double(naive) / 1e5 / double(L) - 1.0);
    std::printf("[ film ] plain float sum of 1e5: relative error %.3g\n", naive_err);
    EXPECT_EQ(worst, 0.0);
    EXPECT_GT(naive_err, 1e-5) << "a plain float sum would pass a bound this loose";
}

TEST(Stability, LongAccumulationOfAConstantIsExact) {
    expect_exact_accumulation(gpu::SAMPLER_RANDOM);
    expect_exact_accumulation(gpu::SAMPLER_SOBOL);
}

// Jittered at 10^5 spp walks permute()'s cycles over 10^5 strata, of unbounded (geometric)
// length: once, with the loop limit counted by hand, a few samples per pixel were cut short
// and added nothing. The probe (bindings.glsl) catches every cut, so the mean is exact.
TEST(Stability, LongJitteredAccumulationOfAConstantIsExact) {
    expect_exact_accumulation(gpu::SAMPLER_JITTERED);
}

// ---- Determinism ----------------------------------------------------------------------------

// Inside the process's temporary directory, removed when the tests end (tests/temp_dir.h).
std::string scratch(const std::string& name) {
    return temp_path("stability", name);
}

int run_drt(const std::string& args) {
    std::string cmd = std::string(DRT_BINARY) + " " + args + " >/dev/null 2>&1";
    int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::string bytes_of(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

TEST(Stability, SameSeedGivesTheSameExrBytes) {
    // The default scene (every feature: area light, glass, metal, thin lens, motion) rendered
    // twice by build/drt with one seed: bit-identical files (the samples are a pure function of
    // (pixel, index, seed) and the device sums them in a fixed order). Another seed differs.
    std::string scene = std::string(DRT_SCENES) + "/default.gltf";
    std::string a = scratch("a.exr"), b = scratch("b.exr"), c = scratch("c.exr");
    std::string common = " --width 24 --height 24 --spp 8 --seed 7 --out ";
    ASSERT_EQ(run_drt("render " + scene + common + a), 0);
    ASSERT_EQ(run_drt("render " + scene + common + b), 0);
    ASSERT_EQ(run_drt("render " + scene + " --width 24 --height 24 --spp 8 --seed 8 --out " + c),
              0);
    std::string x = bytes_of(a), y = bytes_of(b), z = bytes_of(c);
    EXPECT_GT(x.size(), 1000u);
    EXPECT_TRUE(x == y) << "two renders with one seed differ";
    EXPECT_FALSE(x == z) << "the seed changes nothing";
}

TEST(Stability, UnevenFrameSplitsGiveTheSameImage) {
    // 24 spp of the default scene as one pass, as 24 frames of 1, and as 5 + 11 + 8: sample s
    // of pixel p does not depend on the split, and the film's integer sums do not depend on
    // the order they are added in (film.glsl), so the images are the same bits.
    Scene scene = load_gltf(std::string(DRT_SCENES) + "/default.gltf");
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 24;
    FlatScene flat = flatten(scene);
    auto run = [&](std::vector<uint32_t> parts) {
        std::unique_ptr<Renderer> r = make_renderer(context(), scene, flat, rs);
        for (uint32_t k : parts) r->render(k);
        EXPECT_EQ(r->samples_done(), 24u);
        return r->image();
    };
    std::vector<float> one = run({24}), many = run(std::vector<uint32_t>(24, 1)),
                       uneven = run({5, 11, 8});
    EXPECT_TRUE(one == many) << "24 passes of 1 differ from one pass of 24";
    EXPECT_TRUE(one == uneven) << "passes of 5, 11 and 8 differ from one pass of 24";
}

// ---- BVH quality: speed, not the image ------------------------------------------------------

TEST(Stability, BvhSplitChangesSpeedNotTheImage) {
    // SAH and median trees hold the same primitives, so every ray finds the same closest hit
    // (ties between distinct primitives at one t are measure zero here): the images agree to
    // float rounding. The SAH tree's cost (bvh.h sah_cost) is no higher. Prints build seconds,
    // SAH cost and device seconds (tools/converge --study bvh reads these lines); the scene is
    // DRT_BVH_SCENE when set, else a 40 x 40 height field of 3200 triangles under a light.
    Scene scene;
    const char* path = std::getenv("DRT_BVH_SCENE");
    RenderSettings rs;
    rs.width = rs.height = 32;
    rs.spp = 4;
    if (path) {
        scene = load_gltf(path);
        if (const char* w = std::getenv("DRT_BVH_WIDTH")) rs.width = uint32_t(std::atoi(w));
        if (const char* h = std::getenv("DRT_BVH_HEIGHT")) rs.height = uint32_t(std::atoi(h));
        if (const char* n = std::getenv("DRT_BVH_SPP")) rs.spp = uint32_t(std::atoi(n));
    } else {
        scene.materials = {diffuse(vec3(0.7f)), emitter(vec3(6.0f))};
        auto h = [](int i, int j) {
            return 0.15f * std::sin(0.7f * float(i)) * std::cos(0.5f * float(j));
        };
        for (int i = 0; i < 40; ++i)
            for (int j = 0; j < 40; ++j) {
                auto P = [&](int a, int b) {
                    return vec3(-2 + 0.1f * float(a), h(a, b), 1 - 0.1f * float(b));
                };
                scene.triangles.push_back(tri(P(i, j), P(i + 1, j), P(i + 1, j + 1), 0));
                scene.triangles.push_back(tri(P(i, j), P(i + 1, j + 1), P(i, j + 1), 0));
            }
        quad(scene, vec3(-0.5f, 2, -1.5f), vec3(1, 0, 0), vec3(0, 0, 1), 1);
        scene.camera = camera_at(vec3(0, 1.2f, 1.5f), 0.9f);
        scene.camera.forward = glm::normalize(vec3(0, -0.6f, -1));
        scene.camera.up = glm::normalize(glm::cross(scene.camera.right, scene.camera.forward));
    }
    std::vector<std::vector<float>> images;
    std::vector<float> costs;
    for (BvhSplit split : {BvhSplit::Sah, BvhSplit::Median}) {
        BvhOptions opt;
        opt.split = split;
        FlatScene flat = flatten(scene, opt);
        std::unique_ptr<Renderer> made = make_renderer(context(), scene, flat, rs);
        Renderer& r = *made;
        r.render(1); // warm-up: lavapipe may compile the kernel at its first dispatch
        r.reset();
        r.render(rs.spp);
        std::printf("bvh: split=%s triangles=%zu nodes=%zu depth=%u sah_cost=%.4f "
                    "build_s=%.6f trace_s=%.6f\n",
                    split == BvhSplit::Sah ? "sah" : "median", scene.triangles.size(),
                    flat.nodes.size(), flat.bvh.depth, flat.bvh.sah_cost, flat.bvh.build_seconds,
                    r.device_seconds());
        images.push_back(r.image());
        costs.push_back(flat.bvh.sah_cost);
    }
    EXPECT_LE(costs[0], costs[1] * (1 + 1e-4));
    double worst = 0;
    size_t differ = 0;
    for (size_t i = 0; i < images[0].size(); ++i) {
        double d = std::abs(images[0][i] - images[1][i]) / (std::abs(images[0][i]) + 1e-3);
        worst = std::max(worst, d);
        differ += d > 1e-5;
    }
    std::printf("[ bvh ] largest relative difference %.3g, %zu values beyond 1e-5\n", worst,
                differ);
    EXPECT_EQ(differ, 0u);
}

// ---- Meaningless input: a clear error -------------------------------------------------------

TEST(Stability, MeaninglessInputIsRefusedWithOneLine) {
    // Values with no meaning are refused by the CLI or the loader with exit code 1, one line
    // starting "drt: error: " and no EXR left behind (docs/conventions.md, "Command line").
    std::string text = bytes_of(std::string(DRT_SCENES) + "/default.gltf");
    auto variant = [&](const std::string& from, const std::string& to, const char* name) {
        std::string t = text;
        size_t at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) t.replace(at, from.size(), to);
        std::string p = scratch(name);
        std::ofstream(p) << t;
        return p;
    };
    std::string out = scratch("refused.exr"), err = scratch("refused.txt");
    std::vector<std::string> cases = {
        variant("\"apertureRadius\": 0.06", "\"apertureRadius\": -0.06", "neg_aperture.gltf"),
        variant("\"focusDistance\": 7.0", "\"focusDistance\": 0.0", "zero_focus.gltf"),
        variant("\"shutterClose\": 1.0", "\"shutterClose\": -1.0", "shutter.gltf"),
        variant("\"radius\": 0.6", "\"radius\": -0.6", "neg_radius.gltf"),
    };
    std::string scene = std::string(DRT_SCENES) + "/default.gltf";
    std::vector<std::string> runs;
    for (const auto& c : cases) runs.push_back("render " + c + " --spp 1 --width 4 --height 4");
    runs.push_back("render " + scene + " --spp 0");
    runs.push_back("render " + scene + " --spp 1048577");
    runs.push_back("render " + scene + " --width 0");
    runs.push_back("render " + scene + " --sampler regular --spp 8");
    for (const auto& r : runs) {
        fs::remove(out);
        std::string cmd = std::string(DRT_BINARY) + " " + r + " --out " + out + " 2>" + err +
                          " >/dev/null";
        int status = std::system(cmd.c_str());
        int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
        std::string e = bytes_of(err);
        EXPECT_EQ(code, 1) << r << "\n" << e;
        EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << r << "\n" << e;
        EXPECT_EQ(e.rfind("drt: error: ", 0), 0u) << e;
        EXPECT_FALSE(fs::exists(out)) << r;
    }
}

} // namespace
} // namespace drt::test
