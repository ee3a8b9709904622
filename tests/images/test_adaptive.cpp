// Image tests of the adaptive sampler (course notes, "Adaptive supersampling"; Whitted 1980):
// ray counts derived by hand from the lattice, an edge's area-weighted value, the thin-object
// failure of issue #5, convergence of shifted passes to the true coverage, and bands that
// change nothing. The scenes are emitters on black seen with --max-bounces 0, so every ray is
// exactly 0 or 1 and the expected values are exact.
#include "images/helpers.h"

#include "render/adaptive.h"
#include "app/options.h"
#include "scene/gltf.h"

#include <cmath>

namespace drt::test {
namespace {

using glm::vec3;

constexpr uint32_t W = 32, H = 8;

// Camera x at distance 1 of film position u (pixels) in a 32 x 8 image, tan(yfov/2) = 0.25.
float film_x(double u) {
    return float((2.0 * u / W - 1.0) * 0.25 * 4.0);
}

// An emitter (radiance 1) over film x in [u0, u1), all rows; black elsewhere.
Scene stripe_scene(double u0, double u1) {
    Scene s;
    s.materials.push_back(emitter(vec3(1.0f)));
    float a = film_x(u0), b = film_x(u1);
    quad(s, vec3(a, -10, -1), vec3(b - a, 0, 0), vec3(0, 20, 0), 0);
    s.camera = camera_at(vec3(0), 2.0f * std::atan(0.25f));
    return s;
}

struct Result {
    Image image;
    uint64_t primary_rays;
    uint64_t total_rays;
};

Result render_adaptive(const Scene& scene, float threshold, uint32_t depth, uint32_t passes = 1,
                       uint32_t band_points = 0, uint32_t width = W, uint32_t height = H) {
    RenderSettings rs;
    rs.width = width;
    rs.height = height;
    rs.spp = passes;
    rs.max_bounces = 0;
    rs.sampler = gpu::SAMPLER_ADAPTIVE;
    rs.adaptive = AdaptiveSettings{threshold, depth, band_points};
    FlatScene flat = flatten(scene);
    std::unique_ptr<Renderer> r = make_renderer(context(), scene, flat, rs);
    r->render(passes);
    EXPECT_EQ(r->samples_done(), passes);
    EXPECT_EQ(vk::Context::validation_messages(), 0);
    return {Image{width, height, r->image()}, r->primary_rays(), r->total_rays()};
}

TEST(Adaptive, Threshold3TracesOnlyThePixelCorners) {
    // No cell ever subdivides: one ray per pixel corner, (W + 1)(H + 1), shared by the pixels
    // around it; also when every band holds a single row of pixels (the shared row carried).
    Scene s = stripe_scene(-100, 16.3);
    for (uint32_t band_points : {0u, (8 * (W + 1) + 1) * 9}) {
        Result r = render_adaptive(s, 3.0f, 3, 1, band_points);
        EXPECT_EQ(r.primary_rays, uint64_t(W + 1) * (H + 1));
        EXPECT_EQ(r.total_rays, r.primary_rays); // no bounces: primary rays only
    }
}

TEST(Adaptive, Threshold0TracesTheFullLattice) {
    // Every cell subdivides down to 2^-d: (2^d W + 1)(2^d H + 1) rays, none traced twice.
    Scene s = stripe_scene(-100, 16.3);
    for (uint32_t d : {0u, 1u, 2u, 3u}) {
        Result r = render_adaptive(s, 0.0f, d);
        uint64_t n = 1u << d;
        EXPECT_EQ(r.primary_rays, (n * W + 1) * (n * H + 1)) << "depth " << d;
    }
}

TEST(Adaptive, OnlyTheEdgeIsRefined) {
    // The edge at x = 16.3 lies inside pixel column 16 only. Level 0: the 8 cells of that column
    // differ (lit left corners, dark right ones); level 1: their left halves [16, 16.5]; level
    // 2: [16.25, 16.5]. A column of N stacked cells that subdivide adds N centres, N + 1
    // horizontal-edge midpoints and 2N vertical-edge ones: 4N + 1, with N = 8, 16, 32.
    Scene s = stripe_scene(-100, 16.3);
    Result r = render_adaptive(s, 0.3f, 3);
    EXPECT_EQ(r.primary_rays,
              uint64_t(W + 1) * (H + 1) + (4 * 8 + 1) + (4 * 16 + 1) + (4 * 32 + 1));
    // Flat pixels are exact; the edge pixel is [16, 16.25] lit (1) plus the leaf
    // [16.25, 16.375] whose corners are half lit (0.5): 0.25 + 0.125 / 2 = 0.3125.
    for (uint32_t y = 0; y < H; ++y) {
        EXPECT_EQ(pixel(r.image, 15, y).x, 1.0f);
        EXPECT_EQ(pixel(r.image, 16, y).x, 0.3125f);
        EXPECT_EQ(pixel(r.image, 17, y).x, 0.0f);
    }
}

TEST(Adaptive, ThinObjectBetweenCornersIsMissedUntilALatticePointLandsOnIt) {
    // Issue #5's known failure: a stripe x in [16.45, 16.55] (true coverage 0.1) between the
    // pixel corners 16 and 17. The corners all see black, so at threshold 0.3 nothing
    // subdivides at any depth and the stripe is lost.
    Scene s = stripe_scene(16.45, 16.55);
    for (uint32_t d : {0u, 3u}) {
        Result r = render_adaptive(s, 0.3f, d);
        EXPECT_EQ(r.primary_rays, uint64_t(W + 1) * (H + 1));
        for (uint32_t x = 0; x < W; ++x)
            EXPECT_EQ(pixel(r.image, x, 0).x, 0.0f) << x;
    }
    // Threshold 0 subdivides anyway: at depth 0 there is no point inside it either, but from
    // depth 1 the midpoint 16.5 lies in it. Depth 1: two leaves of width 1/2 with 2 of 4 corners
    // lit, 0.5; depth 3: two leaves of width 1/8 at 0.5, 0.125. Its neighbours stay black.
    const float expected[] = {0.0f, 0.5f, 0.25f, 0.125f};
    for (uint32_t d : {0u, 1u, 3u}) {
        Result r = render_adaptive(s, 0.0f, d);
        for (uint32_t y = 0; y < H; ++y) {
            EXPECT_EQ(pixel(r.image, 16, y).x, expected[d]) << "depth " << d;
            EXPECT_EQ(pixel(r.image, 15, y).x, 0.0f);
            EXPECT_EQ(pixel(r.image, 17, y).x, 0.0f);
        }
    }
}

TEST(Adaptive, ShiftedPassesConvergeToTheTrueCoverage) {
    // One pass sees the edge at 16.3 as 0.3125 (above). Each further pass shifts the lattice by
    // (ox, oy) = AdaptiveSampler::shift, so its x origin is ox - 1 and the leaf of width
    // h = 1/8 that straddles the edge starts at a = ox - 1 + h floor((16.3 - ox + 1) / h);
    // that leaf lies inside pixel 16, so the pass's value is 0.3 + (h/2 - (16.3 - a)), whose
    // mean over uniform shifts is 0. Checked pass by pass (through the running mean) and for
    // the mean of 64 passes, which the quasi-random shifts bring within 0.004 of 0.3.
    Scene s = stripe_scene(-100, 16.3);
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.spp = 64;
    rs.max_bounces = 0;
    rs.sampler = gpu::SAMPLER_ADAPTIVE;
    rs.adaptive = AdaptiveSettings{0.3f, 3, 0};
    FlatScene flat = flatten(s);
    std::unique_ptr<Renderer> made = make_renderer(context(), s, flat, rs);
    Renderer& r = *made;
    const double h = 1.0 / 8;
    double sum = 0;
    for (uint32_t n : {1u, 2u, 5u, 64u}) {
        for (uint32_t p = r.samples_done(); p < n; ++p) {
            double ox = p == 0 ? 1.0 : AdaptiveSampler::shift(p, 0).x;
            double a = ox - 1 + h * std::floor((16.3 - ox + 1) / h);
            sum += 0.3 + (h / 2 - (16.3 - a));
        }
        r.render(n - r.samples_done());
        Image im{W, H, r.image()};
        for (uint32_t y = 0; y < H; ++y) {
            EXPECT_NEAR(pixel(im, 16, y).x, sum / n, 2e-6) << n << " passes";
            EXPECT_EQ(pixel(im, 15, y).x, 1.0f);
            EXPECT_EQ(pixel(im, 17, y).x, 0.0f);
        }
        expect_finite(im);
    }
    EXPECT_EQ(vk::Context::validation_messages(), 0);
    EXPECT_NEAR(sum / 64, 0.3, 0.004);
    EXPECT_GT(std::abs(0.3125 - 0.3), 0.004); // one pass alone would fail the bound
}

TEST(Adaptive, BandsChangeNothing) {
    // The lattice is one function of (point, pass, seed): splitting it into bands of one pixel
    // row (the smallest band_points allows) gives the same rays and the same image, bit for
    // bit, for the unshifted pass and a shifted one. Threshold 0.3 on a scene with two edges.
    Scene s = stripe_scene(7.7, 16.3);
    Result whole = render_adaptive(s, 0.3f, 2, 2);
    Result banded = render_adaptive(s, 0.3f, 2, 2, (4 * (W + 1) + 1) * 5);
    EXPECT_EQ(whole.primary_rays, banded.primary_rays);
    EXPECT_EQ(whole.image.rgba, banded.image.rgba);
}

TEST(Adaptive, AreaWeightsCoverEveryPixelAtTheDeepestLevel) {
    // A flat emitter fills the view: every pixel is exactly 1 when the leaves' area weights sum
    // to 1, including shifted passes (a pixel over parts of 4 cells) at depth 6, threshold 0,
    // where a pixel's resolve visits the most leaves (65^2): a resolve cut short by lavapipe's
    // loop limit would leave it below 1.
    Scene s = stripe_scene(-100, 100);
    Result r = render_adaptive(s, 0.0f, 6, 3, 0, 4, 4);
    EXPECT_EQ(r.primary_rays,
              uint64_t(64 * 4 + 1) * (64 * 4 + 1) + 2 * uint64_t(64 * 5 + 1) * (64 * 5 + 1));
    for (uint32_t y = 0; y < 4; ++y)
        for (uint32_t x = 0; x < 4; ++x)
            EXPECT_NEAR(pixel(r.image, x, y).x, 1.0f, 1e-6) << x << " " << y;
}

TEST(Adaptive, DefaultSceneIsFinite) {
    // Every feature of the demo scene through the adaptive kernel: no NaN or Inf, silent
    // validation, and more rays than lattice points (bounces and shadow rays are counted).
    Scene scene = load_gltf(std::string(DRT_SCENES) + "/default.gltf", LoadOptions{});
    RenderSettings rs;
    rs.width = rs.height = 24;
    rs.spp = 2;
    rs.sampler = gpu::SAMPLER_ADAPTIVE;
    FlatScene flat = flatten(scene);
    std::unique_ptr<Renderer> made = make_renderer(context(), scene, flat, rs);
    Renderer& r = *made;
    r.render(rs.spp);
    Image im{rs.width, rs.height, r.image()};
    expect_finite(im);
    EXPECT_GE(r.primary_rays(), 2u * 25 * 25);
    EXPECT_GT(r.total_rays(), r.primary_rays());
    EXPECT_EQ(vk::Context::validation_messages(), 0);
}

TEST(Adaptive, OptionsAndLimits) {
    auto parse = [](std::vector<std::string> args) {
        std::vector<char*> argv;
        for (auto& a : args)
            argv.push_back(a.data());
        return parse_options(int(argv.size()), argv.data());
    };
    Options o = parse({"drt", "render", "s.gltf", "--out", "o.exr", "--sampler", "adaptive"});
    EXPECT_EQ(o.sampler, gpu::SAMPLER_ADAPTIVE);
    EXPECT_EQ(o.adaptive_threshold, 0.3f);
    EXPECT_EQ(o.adaptive_depth, 3u);
    o = parse({"drt", "render", "s.gltf", "--out", "o.exr", "--sampler", "adaptive",
               "--adaptive-threshold", "0", "--adaptive-depth", "6"});
    EXPECT_EQ(o.adaptive_threshold, 0.0f);
    EXPECT_EQ(o.adaptive_depth, 6u);
    EXPECT_THROW(
        parse({"drt", "render", "s.gltf", "--out", "o.exr", "--adaptive-threshold", "3.5"}), Error);
    EXPECT_THROW(parse({"drt", "render", "s.gltf", "--out", "o.exr", "--adaptive-depth", "7"}),
                 Error);
    // A band must hold one row of pixels' lattice: refused with one line, not a crash.
    Scene s = stripe_scene(-100, 16.3);
    EXPECT_THROW(render_adaptive(s, 0.3f, 3, 1, 100), Error);
}

} // namespace
} // namespace drt::test
