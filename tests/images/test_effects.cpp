// Image tests of the distribution effects, each against a value derived by hand: pixel
// antialiasing patterns, soft shadows (Lambert's polygon irradiance), depth of field (the
// thin-lens circle of confusion), fuzzy metal, glass, motion blur (time-averaged coverage),
// diffuse interreflection (pbrt's furnace) and punctual lights.
#include "images/helpers.h"
#include "scene/animation.h"

#include <glm/gtc/matrix_transform.hpp>

namespace drt::test {
namespace {

using glm::dvec3;
using glm::vec3;

// ---- Pixel sampling -------------------------------------------------------------------------

// A black scene with an emitter filling everything left of a vertical edge that falls at
// `edge` (in pixels, from the left) of a 32 x 8 image.
Scene edge_scene(double edge) {
    Scene s;
    s.materials.push_back(emitter(vec3(1.0f)));
    const float tan_half = 0.25f;
    const float aspect = 4.0f;
    float x = float((2.0 * edge / 32.0 - 1.0) * tan_half * aspect); // at distance 1
    quad(s, vec3(-10, -10, -1), vec3(10 + x, 0, 0), vec3(0, 20, 0), 0);
    s.camera = camera_at(vec3(0), 2.0f * std::atan(tan_half));
    return s;
}

TEST(Sampling, RegularGridSeesTheCoverageItsGridPredicts) {
    // The edge crosses pixel 16 at 0.3 of its width. A regular 4 x 4 grid samples at
    // x = (p + 0.5)/4 = 0.125, 0.375, ...: one column of four lies left of 0.3, so the pixel is
    // exactly 4/16 = 0.25, not the true 0.3 (the regular grid's aliasing, Shirley 10.11.1).
    RenderSettings rs;
    rs.width = 32;
    rs.height = 8;
    rs.spp = 16;
    rs.max_bounces = 0;
    rs.sampler = gpu::SAMPLER_REGULAR;
    Image im = render(edge_scene(16.3), rs);
    for (uint32_t y = 0; y < 8; ++y) {
        EXPECT_EQ(pixel(im, 16, y).x, 0.25f);
        EXPECT_EQ(pixel(im, 15, y).x, 1.0f);
        EXPECT_EQ(pixel(im, 17, y).x, 0.0f);
    }
    // Jittered is right on average: one uniform point per column stratum, so the expected
    // coverage is the true 0.3; over 8 rows x 256 samples its standard error is ~0.004.
    rs.sampler = gpu::SAMPLER_JITTERED;
    rs.spp = 256;
    Image j = render(edge_scene(16.3), rs);
    EXPECT_NEAR(mean_red(j, 16, 0, 17, 8), 0.3, 0.015);
}

// ---- Soft shadows ---------------------------------------------------------------------------


// A floor (albedo 0.5) lit by a 1 x 1 square light (radiance 5) at height 2, centred above the
// origin, seen from a camera at height 0.5 looking down over [-0.8, 0.8]^2 (16 x 16 pixels).
// With `occluder`, a black square at height 1 over x in [0, 1] (z in [-1, 1]) shades it.
Scene shadow_scene(bool occluder) {
    Scene s;
    s.materials = {diffuse(vec3(0.5f)), emitter(vec3(5.0f)), diffuse(vec3(0.0f))};
    quad(s, vec3(-5, 0, 5), vec3(10, 0, 0), vec3(0, 0, -10), 0);         // faces up
    quad(s, vec3(-0.5f, 2, -0.5f), vec3(1, 0, 0), vec3(0, 0, 1), 1);     // faces down
    if (occluder) quad(s, vec3(0, 1, -1), vec3(1, 0, 0), vec3(0, 0, 2), 2);
    s.camera = camera_down(vec3(0, 0.5f, 0), 2.0f * std::atan(1.6f));
    return s;
}

// The floor point at film position (u, v) (in pixels) of shadow_scene's camera.
dvec3 shadow_point(double u, double v) {
    double x = 0.8 * (2.0 * u / 16.0 - 1.0);
    double z = -0.8 * (1.0 - 2.0 * v / 16.0);
    return {x, 0, z};
}

// Expected floor radiance: a/pi * E of the part of the light the point sees. The occluder
// projects from p onto the light's plane (twice its height) as x in [-x_p, 2 - x_p] (and all
// of z), so the visible part is the rectangle x in [-0.5, min(0.5, -x_p)].
double shadow_expected(dvec3 p, bool occluder) {
    double x1 = occluder ? std::clamp(-p.x, -0.5, 0.5) : 0.5;
    if (x1 <= -0.5) return 0.0; // umbra
    std::vector<dvec3> rect = {{-0.5, 2, -0.5}, {x1, 2, -0.5}, {x1, 2, 0.5}, {-0.5, 2, 0.5}};
    return 0.5 / glm::pi<double>() * polygon_irradiance(p, {0, 1, 0}, rect, 5.0);
}

// The box-filtered pixel: shadow_expected averaged over pixel (i, j)'s footprint (a 10 cm
// square of floor, over which the penumbra changes a lot), by a 16 x 16 midpoint rule.
double shadow_pixel(uint32_t i, uint32_t j, bool occluder) {
    double sum = 0;
    for (int b = 0; b < 16; ++b)
        for (int a = 0; a < 16; ++a)
            sum += shadow_expected(shadow_point(i + (a + 0.5) / 16, j + (b + 0.5) / 16), occluder);
    return sum / 256;
}

TEST(SoftShadows, IrradianceMatchesLambertsPolygonFormula) {
    // The penumbra runs along x: each column's mean over its 16 pixels is compared with the
    // analytic mean. At 4096 spp a penumbra column's standard error is about 0.2% of the
    // unoccluded value (from the spread of single pixels: ~0.8% at 1024 spp), so 1% is 5 sigma.
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 4096;
    rs.max_bounces = 1;
    for (bool occluder : {false, true}) {
        Image im = render(shadow_scene(occluder), rs);
        expect_finite(im);
        int penumbra = 0, umbra = 0;
        for (uint32_t i = 0; i < 16; ++i) {
            double got = 0, want = 0, full = 0;
            for (uint32_t j = 0; j < 16; ++j) {
                double w = shadow_pixel(i, j, occluder);
                got += pixel(im, i, j).x / 16;
                want += w / 16;
                full += shadow_pixel(i, j, false) / 16;
                if (w == 0.0) {
                    EXPECT_EQ(pixel(im, i, j).x, 0.0f) << "umbra pixel " << i << "," << j;
                }
            }
            umbra += want == 0.0;
            penumbra += want > 0.0 && want < 0.98 * full;
            EXPECT_NEAR(got, want, 0.01 * full) << "column " << i << " occluder " << occluder;
        }
        if (occluder) {
            EXPECT_GE(penumbra, 5); // x in (-0.5, 0.5): the middle columns
            EXPECT_GE(umbra, 3);    // x > 0.5
        }
    }
}

TEST(SoftShadows, AQuadLightKeepsItsSamplesStrataAcrossThePenumbra) {
    // shadow_scene's light two ways, over a ball's penumbra: as one LIGHT_QUAD (both triangles
    // of one material), whose map of the unit square is affine (lights.glsl,
    // quad_barycentrics), so each 2D stratum of the light sample is a cell of the square; and as
    // two triangle lights (two materials of equal emission), where the pick spends u.x and each
    // half of the square is warped onto a triangle by the sqrt map, so the strata reach the
    // penumbra as slivers. Both are unbiased (the test above renders the quad); the quad's
    // pixels must vary less from seed to seed. Measured at 64 spp, jittered, eight seeds:
    // 0.65-0.69 of the triangles' variance over seeds 0-23 (0.63-0.70 with four); asserted
    // below 0.8.
    RenderSettings rs;
    rs.width = rs.height = 32;
    rs.spp = 64;
    rs.max_bounces = 1;
    Scene quad_light = shadow_scene(false);
    Sphere ball;
    ball.center = glm::vec3(0.1f, 1.0f, 0.05f);
    ball.radius = 0.3f;
    ball.material = 2; // black
    quad_light.spheres.push_back(ball);
    Scene two_lights = quad_light;
    two_lights.materials.push_back(two_lights.materials[1]);
    two_lights.triangles[3].material = 3; // the light's second triangle (shadow_scene's order)
    ASSERT_EQ(flatten(quad_light).lights.size(), 1u);
    ASSERT_EQ(flatten(quad_light).lights[0].kind, gpu::LIGHT_QUAD);
    ASSERT_EQ(flatten(two_lights).lights.size(), 2u);
    const double quad = seed_stats(quad_light, rs, 8, 0).mean_pixel_variance;
    const double triangles = seed_stats(two_lights, rs, 8, 0).mean_pixel_variance;
    EXPECT_LT(quad, 0.8 * triangles) << "quad " << quad << " triangles " << triangles;
}

// ---- Depth of field -------------------------------------------------------------------------

TEST(DepthOfField, PointOffTheFocalPlaneBlursToTheCircleOfConfusion) {
    // Thin lens of radius a = 0.1 focused at f = 4; a small emitter at depth z = 2. Lens points
    // l through it reach the plane of focus spread over a disc of radius a (f - z) / z = 0.1
    // (Suffern 10.2): diameter 0.2, i.e. 20 pixels of 0.01 (64 pixels over 2 f tan(fov/2) =
    // 0.64). The disc's area is the image's total over its central level, whatever the size
    // of the emitter (the blur convolves its image with the lens disc).
    Scene s;
    s.materials.push_back(emitter(vec3(1.0f)));
    s.spheres.push_back({vec3(0, 0, -2), 0.03f, 0, 0});
    s.camera = camera_at(vec3(0), 2.0f * std::atan(0.08f));
    s.camera.aperture_radius = 0.1f;
    s.camera.focus_distance = 4.0f;
    RenderSettings rs;
    rs.width = rs.height = 64;
    rs.spp = 256;
    rs.max_bounces = 0;
    Image im = render(s, rs);
    expect_finite(im);
    double total = 0, centre = 0;
    int n = 0;
    for (uint32_t y = 0; y < 64; ++y)
        for (uint32_t x = 0; x < 64; ++x) {
            double v = pixel(im, x, y).x;
            total += v;
            double r = std::hypot(x + 0.5 - 32.0, y + 0.5 - 32.0);
            if (r < 3.0) centre += v, ++n;
        }
    double diameter = 2.0 * std::sqrt(total / (centre / n) / glm::pi<double>());
    EXPECT_NEAR(diameter, 20.0, 1.0);
    // Nothing beyond the disc plus the emitter's own image (radius 6 px): 10 + 6 + 1.
    for (uint32_t y = 0; y < 64; ++y)
        for (uint32_t x = 0; x < 64; ++x)
            if (std::hypot(x + 0.5 - 32.0, y + 0.5 - 32.0) > 17.5) {
                EXPECT_EQ(pixel(im, x, y).x, 0.0f);
            }
}

TEST(DepthOfField, PlaneOfFocusStaysAsSharpAsAPinhole) {
    // An emitter's edge lying in the plane of focus: every lens point's ray through a film
    // point meets that plane at the same place, so the image equals the pinhole's (the same
    // pixel samples; only rounding at the edge may differ).
    Scene s = edge_scene(16.3);
    for (auto& t : s.triangles)
        for (auto& p : t.p) p.z = -4.0f, p.x *= 4.0f, p.y *= 4.0f;
    RenderSettings rs;
    rs.width = 32;
    rs.height = 8;
    rs.spp = 64;
    rs.max_bounces = 0;
    Image pinhole = render(s, rs);
    s.camera.aperture_radius = 0.2f;
    s.camera.focus_distance = 4.0f;
    Image lens = render(s, rs);
    double diff = 0;
    for (size_t i = 0; i < pinhole.rgba.size(); ++i) diff += std::abs(pinhole.rgba[i] - lens.rgba[i]);
    EXPECT_LT(diff / pinhole.rgba.size(), 1e-3);
    EXPECT_GT(mean_red(lens, 16, 0, 17, 8), 0.2); // the edge pixel is partly covered
    EXPECT_LT(mean_red(lens, 16, 0, 17, 8), 0.4);
}

// ---- Orthographic camera --------------------------------------------------------------------

// An emissive unit square facing +Z at depth z, seen by an orthographic camera at z = 5
// looking down -Z with ymag 1: a 64 x 32 image spans 4 x 2 scene units, 1/16 a pixel, so the
// square covers exactly pixels [24, 40) x [8, 24), its edges on pixel borders.
Scene ortho_square(float z) {
    Scene s;
    s.materials.push_back(emitter(vec3(1.0f)));
    quad(s, vec3(-0.5f, -0.5f, z), vec3(1, 0, 0), vec3(0, 1, 0), 0);
    s.camera = camera_at(vec3(0, 0, 5), 0.5f);
    s.camera.ymag = 1.0f;
    return s;
}

RenderSettings ortho_settings() {
    RenderSettings rs;
    rs.width = 64;
    rs.height = 32;
    rs.spp = 64;
    rs.max_bounces = 0;
    return rs;
}

bool in_ortho_square(uint32_t x, uint32_t y) { return x >= 24 && x < 40 && y >= 8 && y < 24; }

TEST(Orthographic, ASquareCoversTheSamePixelsAtAnyDistance) {
    // Parallel rays: the square's image is 16 x 16 pixels however far it is (a perspective
    // camera would shrink it tenfold from 5 to 50 units away). An emitter behind the camera's
    // plane (z = 6, facing it) is not seen: the rays start on the view rectangle.
    for (float z : {0.0f, -45.0f}) {
        Scene s = ortho_square(z);
        quad(s, vec3(-4, -4, 6), vec3(0, 8, 0), vec3(8, 0, 0), 0); // front along -Z
        Image im = render(s, ortho_settings());
        for (uint32_t y = 0; y < 32; ++y)
            for (uint32_t x = 0; x < 64; ++x)
                ASSERT_EQ(pixel(im, x, y).x, in_ortho_square(x, y) ? 1.0f : 0.0f)
                    << "z " << z << " pixel " << x << ", " << y;
    }
}

TEST(Orthographic, ATelecentricLensBlursOnlyOffThePlaneOfFocus) {
    // Thin lens of radius a = 0.25 in front of the orthographic view, focused 5 units ahead
    // (pbrt-v3 6.2.3 does the same for its orthographic camera). The ray from lens point l
    // through the focus point of film point p meets depth d at p + l (1 - d / f): on the plane
    // of focus (d = f) every lens point sees the pinhole's point, so the image stays sharp;
    // at d = 2 f it is blurred by the lens disc itself, radius a = 4 pixels, and keeps its
    // total (each film point's rays spread the same disc). The square's centre, 8 pixels from
    // its edges, stays 1.
    RenderSettings rs = ortho_settings();
    rs.spp = 256;
    for (float z : {0.0f, -5.0f}) {
        Scene s = ortho_square(z);
        s.camera.aperture_radius = 0.25f;
        s.camera.focus_distance = 5.0f;
        Image im = render(s, rs);
        double total = 0.0, outside = 0.0;
        for (uint32_t y = 0; y < 32; ++y)
            for (uint32_t x = 0; x < 64; ++x) {
                const float v = pixel(im, x, y).x;
                total += v;
                if (!in_ortho_square(x, y)) outside += v;
                // Beyond the disc's reach of the square nothing, at its centre everything.
                if (x + 5 <= 24 || x >= 40 + 5 || y + 5 <= 8 || y >= 24 + 5) {
                    EXPECT_EQ(v, 0.0f) << x << ", " << y;
                }
                if (x >= 29 && x < 35 && y >= 13 && y < 19) {
                    EXPECT_EQ(v, 1.0f) << x << ", " << y;
                }
            }
        if (z == 0.0f) {
            EXPECT_LT(outside, 1.0) << "in focus: sharp";
        } else {
            // What the disc of radius r = 4 carries out of the 16 x 16 square: 2 r / (3 pi)
            // a unit of straight edge, 54.3 for the four edges, less at the corners: 51.77
            // (the disc's offsets integrated over the square, 4 million Monte Carlo points).
            EXPECT_NEAR(outside, 51.77, 1.0);
        }
        EXPECT_NEAR(total, 256.0, 256.0 * 0.02) << "z " << z; // the square's 16 x 16 pixels
    }
}

// ---- Metal and glass ------------------------------------------------------------------------

Scene furnace_sphere(Material m) {
    Scene s;
    s.materials.push_back(m);
    s.spheres.push_back({vec3(0, 0, -3), 1.0f, 0, 0});
    s.background = vec3(1.0f);
    s.camera = camera_at(vec3(0), 0.9f);
    return s;
}

TEST(Metal, SmoothMirrorReflectsExactlyItsAlbedo) {
    // A perfect mirror sphere under background 1: every reflected ray leaves (the sphere is
    // convex), carrying albedo x 1, with roughness 0 exactly (no random perturbation).
    Material m;
    m.base_color = vec3(0.9f, 0.6f, 0.3f);
    m.metallic = 1.0f;
    m.roughness = 0.0f;
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 4;
    Image im = render(furnace_sphere(m), rs);
    EXPECT_EQ(pixel(im, 8, 8), m.base_color);
}

TEST(Metal, RoughMetalNeverReflectsMoreThanSmooth) {
    // Fuzzing can only send directions below the surface (absorbed, docs/conventions.md), never add
    // energy: under a uniform background a rough sphere is at most the smooth one everywhere,
    // and strictly darker on average. BSDF sampling alone, so that this holds sample by sample
    // (each is a or 0): with the background sampled as a light too (NEE + MIS), a sample may
    // exceed a, and the bound holds in expectation only.
    Material m;
    m.base_color = vec3(0.8f);
    m.metallic = 1.0f;
    m.roughness = 0.0f;
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 64;
    rs.light_samples = 0;
    Image smooth = render(furnace_sphere(m), rs);
    m.roughness = 0.7f;
    Image rough = render(furnace_sphere(m), rs);
    expect_finite(rough);
    for (size_t i = 0; i < smooth.rgba.size(); ++i) EXPECT_LE(rough.rgba[i], smooth.rgba[i] + 1e-6f);
    EXPECT_LT(mean_red(rough, 0, 0, 16, 16), mean_red(smooth, 0, 0, 16, 16) - 0.01);
}

// A floor's image (24 x 24, 64 spp, one bounce) with next-event estimation (--light-samples 1)
// and with BSDF sampling alone (0), over six seeds each: both estimators are unbiased, so the
// image means agree within the noise across seeds, and next-event estimation's pixels are at
// least `gain` times less noisy.
void expect_nee_agrees_with_bsdf(const Scene& s, const char* name, double gain) {
    RenderSettings rs;
    rs.width = rs.height = 24;
    rs.spp = 64;
    rs.max_bounces = 1;
    SeedStats st[2];
    for (uint32_t nee : {0u, 1u}) {
        rs.light_samples = nee;
        st[nee] = seed_stats(s, rs, 6, 10);
        std::printf("[ %s nee ] light samples %u: image mean %.5f +- %.5f, pixel variance "
                    "%.3g\n", name, nee, st[nee].image_mean, st[nee].standard_error,
                    st[nee].mean_pixel_variance);
    }
    const double sigma = std::hypot(st[0].standard_error, st[1].standard_error);
    EXPECT_GT(st[1].image_mean, 0.01); // the light is seen in the floor
    EXPECT_LT(sigma, 0.05 * st[1].image_mean) << "too noisy to tell a bias";
    EXPECT_NEAR(st[1].image_mean, st[0].image_mean, 4.0 * sigma);
    EXPECT_LT(st[1].mean_pixel_variance, st[0].mean_pixel_variance / gain);
}

TEST(Metal, RoughMetalNextEventEstimationAgreesWithBsdfSampling) {
    // Rough metal has an evaluable density (materials.glsl fuzz_pdf), so drt samples lights
    // from it and weighs both strategies by MIS. Both estimators are unbiased, so the image of
    // a sphere light reflected in a rough metal floor must have the same mean with next-event
    // estimation (--light-samples 1) as with BSDF sampling alone (0), within the noise measured
    // across seeds; and the first must be far less noisy. A wrong pdf (off by a constant, or by
    // the shape of the lobe) biases the first and fails here.
    expect_nee_agrees_with_bsdf(metal_floor_under_sphere_light(0.9f, 0.5f, 0.3f, 10.0f, 0.8f),
                                "metal", 4.0);
}

TEST(Metal, ABlendedSphereLightIsSampledByItsCoverage) {
    // A BLEND sphere light (alpha 0.4) over the rough metal floor: a ray from outside meets its
    // near side with probability 0.4, so next-event estimation weighs its samples by 0.4
    // (textures.glsl, sphere_coverage) and BSDF sampling hits it on the coin: the two must
    // agree. Without the weight the first is 2.5 times too bright. (Its gain in noise is
    // smaller than for an opaque light: the BSDF hits' MIS share keeps its coins.)
    Scene s = metal_floor_under_sphere_light(0.9f, 0.5f, 0.3f, 10.0f, 0.8f);
    s.materials[1].alpha = 0.4f;
    s.materials[1].alpha_mode = AlphaMode::Blend;
    expect_nee_agrees_with_bsdf(s, "blended light", 2.0);
}

TEST(Glass, SphereInAUniformEnvironmentConservesEnergy) {
    // A clear glass sphere (albedo 1, ior 1.5) under background 1: Fresnel splits but never
    // absorbs, and the (eta_i/eta_t)^2 radiance factors of entering and leaving cancel, so
    // every pixel's expectation is 1 (a furnace test). Noise comes from the Fresnel choice and
    // Russian roulette only; the mean of the centre 8 x 8 pixels at 128 spp is within 1%.
    Material m;
    m.base_color = vec3(1.0f);
    m.metallic = 0.0f;
    m.roughness = 0.0f;
    m.transmission = 1.0f;
    m.ior = 1.5f;
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 128;
    rs.max_bounces = 64;
    Image im = render(furnace_sphere(m), rs);
    expect_finite(im);
    EXPECT_NEAR(mean_red(im, 4, 4, 12, 12), 1.0, 0.01);
}

// The density of normalize(r + rough * a uniform point in the unit ball) at direction d, r
// unit: the ball's volume along d, (t1^3 - t0^3) / (4 pi rough^3) over the chord [t0, t1] of
// the ray from the origin through the ball B(r, rough) (materials.glsl fuzz_pdf), in double.
double fuzz_density(dvec3 d, dvec3 r, double rough) {
    dvec3 c = glm::cross(d, r);
    double b = glm::dot(d, r), disc = rough * rough - glm::dot(c, c);
    if (disc <= 0) return 0.0;
    double t1 = b + std::sqrt(disc), t0 = std::max(b - std::sqrt(disc), 0.0);
    double volume = 4.0 / 3.0 * glm::pi<double>() * rough * rough * rough;
    return t1 <= 0 ? 0.0 : (t1 * t1 * t1 - t0 * t0 * t0) / (3.0 * volume);
}

// A sheet of material m at y = 0 under (or over) point lights, seen straight down from
// (0, 1, 0) over [-1, 1]^2, 16 x 16 pixels, one regular sample each (the pixel's centre), one
// bounce: what the sheet shows of the lights by next-event estimation alone.
Image sheet_under_point_lights(const Material& m, const std::vector<PunctualLight>& lights) {
    Scene s;
    s.materials.push_back(m);
    quad(s, vec3(-50, 0, 50), vec3(100, 0, 0), vec3(0, 0, -100), 0);
    s.punctual_lights = lights;
    s.camera = camera_down(vec3(0, 1, 0), 2.0f * std::atan(1.0f));
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 1;
    rs.max_bounces = 1;
    rs.sampler = gpu::SAMPLER_REGULAR;
    return render(s, rs);
}

Material rough_glass(float roughness) {
    Material m;
    m.base_color = vec3(0.9f);
    m.metallic = 0.0f;
    m.roughness = roughness;
    m.transmission = 1.0f;
    m.ior = 1.5f;
    return m;
}

TEST(Glass, RoughGlassNextEventEstimationAgreesWithBsdfSampling) {
    // Rough glass has an evaluable density on either side (materials.glsl glass_pdf: the
    // reflected branch's above the surface, the refracted one's below), so drt samples lights
    // from it and weighs both strategies by MIS, as for rough metal. A glass floor between two
    // sphere lights, one above it (seen reflected) and one below (seen through it, the
    // radiance scaled by tint / ior^2 on the way in): both estimators are unbiased, so the
    // image mean with next-event estimation must match BSDF sampling alone within the noise
    // across seeds, and be less noisy. A wrong density on either side, or emitters hit after
    // a rough glass bounce counted without their MIS weight, biases the first and fails here.
    Scene s = metal_floor_under_sphere_light(0.9f, 0.4f, 0.3f, 10.0f, 0.8f);
    s.materials[0] = rough_glass(0.4f);
    s.spheres.push_back({vec3(0.4f, -0.8f, -2.5f), 0.3f, 1, 0});
    expect_nee_agrees_with_bsdf(s, "glass", 2.0);
}

TEST(PunctualLights, RoughGlassShowsPointLightsThroughItsLobes) {
    // A point light is reached by next-event estimation alone, so a rough glass sheet shows a
    // light above it where its reflected lobe has density and one below it where its refracted
    // lobe has: towards the eye, F fuzz_pdf(l, R) I / d^2 for the light above and
    // (1 - F) tint / ior^2 fuzz_pdf(l, T) I / d^2 for the one below (scatter_glass() takes
    // reflection with Fresnel's F, weight 1, and refraction with 1 - F, weight tint / ior^2;
    // pbrt-v3 8.2), F the exact dielectric Fresnel reflectance at the eye's angle, R the mirror
    // and T the refracted direction (Snell), fuzz_pdf the ball's volume along l (as for rough
    // metal above), all here in double precision. Regular sampling at 1 spp evaluates it at
    // each pixel's centre; nothing else lights the sheet.
    PunctualLight above, below;
    above.position = vec3(-0.3f, 3.0f, 0.2f);
    above.intensity = vec3(20.0f);
    below.position = vec3(0.2f, -0.8f, -0.1f);
    below.intensity = vec3(3.0f);
    Image im = sheet_under_point_lights(rough_glass(0.5f), {above, below});
    const double eta = 1.0 / 1.5;
    int lit_above = 0, lit_below = 0;
    for (uint32_t j = 0; j < 16; ++j)
        for (uint32_t i = 0; i < 16; ++i) {
            dvec3 p(2.0 * (i + 0.5) / 16.0 - 1.0, 0.0, -(1.0 - 2.0 * (j + 0.5) / 16.0));
            dvec3 n(0, 1, 0);
            dvec3 wo = glm::normalize(p - dvec3(0, 1, 0));
            double cos_i = -glm::dot(wo, n);
            double cos_t = std::sqrt(1.0 - eta * eta * (1.0 - cos_i * cos_i));
            double rs_ = (cos_i - 1.5 * cos_t) / (cos_i + 1.5 * cos_t);
            double rp = (1.5 * cos_i - cos_t) / (1.5 * cos_i + cos_t);
            double F = 0.5 * (rs_ * rs_ + rp * rp);
            dvec3 r = glm::reflect(wo, n);
            dvec3 t = glm::normalize(eta * wo + (eta * cos_i - cos_t) * n);
            double want = 0.0, from_above = 0.0, from_below = 0.0;
            for (const PunctualLight* l : {&above, &below}) {
                dvec3 to = dvec3(l->position) - p;
                double d2 = glm::dot(to, to);
                dvec3 dir = to / std::sqrt(d2);
                double f_cos = dir.y > 0 ? F * fuzz_density(dir, r, 0.5)
                                         : (1.0 - F) * 0.9 * eta * eta * fuzz_density(dir, t, 0.5);
                (l == &above ? from_above : from_below) = f_cos * l->intensity.x / d2;
            }
            want = from_above + from_below;
            EXPECT_NEAR(pixel(im, i, j).x, want, 2e-4 + 2e-3 * want) << i << "," << j;
            lit_above += from_above > 0.0;
            lit_below += from_below > 0.0;
        }
    EXPECT_GT(lit_above, 10); // both lobes reach the image ...
    EXPECT_GT(lit_below, 10);
    EXPECT_LT(lit_above, 256); // ... and their edges are in it
    EXPECT_LT(lit_below, 256);
}

// ---- Motion blur ----------------------------------------------------------------------------

TEST(MotionBlur, MovingSphereLeavesItsTimeAveragedCoverage) {
    // An emitting sphere of radius 1 moves from x = -2 to x = 2 at constant speed while the
    // shutter is open [0, 1], seen from afar (nearly orthographic: 1000 units away). A point x
    // on its path is covered while |x - c(t)| < 1, i.e. for a time |[x-1, x+1] n [-2, 2]| / 4.
    // A static sphere at y = 3 stays sharp: its centre is 1 and its surroundings 0.
    Scene s;
    s.materials.push_back(emitter(vec3(1.0f)));
    s.spheres.push_back({vec3(-2, 0, 0), 1.0f, 0, 0, 0});
    s.spheres.push_back({vec3(0, 3, 0), 1.0f, 0, 0, STATIC});
    MotionTrack track;
    track.times = {0.0f, 1.0f};
    track.relative = {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), vec3(4, 0, 0))};
    s.motions.push_back(track);
    s.camera = camera_at(vec3(0, 1.5f, 1000), 2.0f * std::atan(0.002f));
    s.camera.shutter_open = 0.0f;
    s.camera.shutter_close = 1.0f;
    RenderSettings rs;
    rs.width = 64; // x in [-4, 4]: 0.125 per pixel; y in [-0.5, 3.5]
    rs.height = 32;
    rs.spp = 256;
    rs.max_bounces = 0;
    Image im = render(s, rs);
    expect_finite(im);
    // Rows of 0.125 from y = 3.5 down: rows 27 and 28 meet at y = 0, the path's centre line.
    for (uint32_t x = 0; x < 64; ++x) {
        double cx = -4.0 + (x + 0.5) * 0.125;
        double covered = std::max(0.0, std::min(cx + 1, 2.0) - std::max(cx - 1, -2.0)) / 4.0;
        // Pixel rows span y in [0, 0.125): the sphere's half-width there is >= 0.992.
        double got = 0.5 * (pixel(im, x, 27).x + pixel(im, x, 28).x);
        EXPECT_NEAR(got, covered, 0.03) << "x = " << cx;
    }
    // The static sphere (centre y = 3, rows 3 and 4): sharp, 1 inside and 0 just outside.
    EXPECT_EQ(pixel(im, 32, 4).x, 1.0f);
    EXPECT_EQ(pixel(im, 20, 4).x, 0.0f); // x = -1.44: outside, never blurred
    EXPECT_EQ(pixel(im, 43, 4).x, 0.0f); // x = 1.44
}

TEST(MotionBlur, SplinePathIsFollowedBetweenItsKeys) {
    // A CUBICSPLINE translation that leaves x = 0 and comes back within the shutter [0, 1]: both
    // keys at x = 0, both tangents 8 per second, so c(t) = 8 (2t^3 - 3t^2 + t) (glTF 2.0,
    // Appendix C), out to +0.770 at t = 0.211 and to -0.770 at t = 0.789. Motion blur keys it
    // as the loader does (host/scene/animation.cpp); drawn as the chord between its keys the
    // sphere would stand still. Seen from afar as in the test above, a point x on the path is
    // covered for the fraction of the shutter in which |x - c(t)| < 1 (counted on 2^20 times).
    Rig rig;
    rig.rest.resize(1);
    rig.parent = {-1};
    Channel c;
    c.path = ChannelPath::Translation;
    c.interpolation = Interpolation::CubicSpline;
    c.times = {0.0f, 1.0f};
    c.values = {glm::vec4(0.0f), glm::vec4(0.0f)};
    c.in_tangents = c.out_tangents = {glm::vec4(8, 0, 0, 0), glm::vec4(8, 0, 0, 0)};
    rig.channels = {c};
    const std::vector<glm::mat4> fixed = pose_nodes(rig, 0.0f);
    std::vector<std::vector<glm::mat4>> poses;
    MotionTrack track;
    track.times = motion_sample_times(rig, moving_set(rig, {0}), fixed, 0.0f, 1.0f, poses);
    for (const std::vector<glm::mat4>& p : poses) track.relative.push_back(p[0]);

    Scene s;
    s.materials.push_back(emitter(vec3(1.0f)));
    s.spheres.push_back({vec3(0, 0, 0), 1.0f, 0, 0, 0});
    s.motions.push_back(track);
    s.camera = camera_at(vec3(0, 1.5f, 1000), 2.0f * std::atan(0.002f));
    s.camera.shutter_open = 0.0f;
    s.camera.shutter_close = 1.0f;
    RenderSettings rs;
    rs.width = 64; // x in [-4, 4]: 0.125 per pixel
    rs.height = 32;
    rs.spp = 256;
    rs.max_bounces = 0;
    Image im = render(s, rs);
    expect_finite(im);
    const int n = 1 << 20;
    for (uint32_t x = 0; x < 64; ++x) {
        const double cx = -4.0 + (x + 0.5) * 0.125;
        int inside = 0;
        for (int i = 0; i < n; ++i) {
            const double t = (i + 0.5) / n;
            inside += std::abs(cx - 8.0 * (2 * t * t * t - 3 * t * t + t)) < 1.0;
        }
        const double covered = double(inside) / n;
        const double got = 0.5 * (pixel(im, x, 27).x + pixel(im, x, 28).x);
        EXPECT_NEAR(got, covered, 0.03) << "x = " << cx;
    }
}

// ---- Interreflection ------------------------------------------------------------------------

TEST(Interreflection, InsideAnEmittingDiffuseSphereRadianceIsLeOverOneMinusA) {
    // pbrt's furnace: inside a closed sphere of albedo a emitting Le everywhere, L = Le + a L,
    // so L = Le / (1 - a) = 2 for a = 0.5, Le = 1 (up to a^(B+1) for B bounces: 2^-1001).
    // Both estimators (next-event estimation with MIS, and BSDF sampling alone) must agree.
    Scene s;
    Material m;
    m.base_color = vec3(0.5f);
    m.emission = vec3(1.0f);
    m.double_sided = true; // the inside of the sphere is its back face
    s.materials.push_back(m);
    s.spheres.push_back({vec3(0), 1.0f, 0, 0});
    s.camera = camera_at(vec3(0.1f, -0.2f, 0.3f), 1.2f);
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 64;
    rs.max_bounces = 1000;
    double mean[2];
    for (uint32_t nee : {1u, 0u}) {
        rs.light_samples = nee;
        Image im = render(s, rs);
        expect_finite(im);
        mean[nee] = mean_red(im, 0, 0, 16, 16);
        EXPECT_NEAR(mean[nee], 2.0, 0.04) << "light samples " << nee;
    }
    EXPECT_NEAR(mean[0], mean[1], 0.05);
}

// ---- Punctual lights ------------------------------------------------------------------------

TEST(PunctualLights, SpotConeAndDirectionalFollowTheExtension) {
    // A spot light 2 above a diffuse floor (albedo 0.6), pointing down, inner 0.2, outer 0.4:
    // at angle theta from its axis the KHR_lights_punctual falloff is s^2 with
    // s = clamp((cos theta - cos outer) / (cos inner - cos outer), 0, 1), and the floor's
    // radiance is a/pi * I s^2 cos(theta) / d^2. The regular sampler at 1 spp puts the one
    // sample at each pixel's centre, where the formula is evaluated.
    Scene s;
    s.materials.push_back(diffuse(vec3(0.6f)));
    quad(s, vec3(-50, 0, 50), vec3(100, 0, 0), vec3(0, 0, -100), 0);
    PunctualLight spot;
    spot.kind = PunctualKind::Spot;
    spot.position = vec3(0, 2, 0);
    spot.direction = vec3(0, -1, 0);
    spot.intensity = vec3(8.0f);
    spot.inner_cone = 0.2f;
    spot.outer_cone = 0.4f;
    s.punctual_lights.push_back(spot);
    s.camera = camera_down(vec3(0, 1, 0), 2.0f * std::atan(1.0f)); // floor [-1, 1]^2
    RenderSettings rs;
    rs.width = rs.height = 32;
    rs.spp = 1;
    rs.max_bounces = 1;
    rs.sampler = gpu::SAMPLER_REGULAR;
    Image im = render(s, rs);
    const double ci = std::cos(0.2), co = std::cos(0.4);
    int lit = 0, dark = 0, falloff = 0;
    for (uint32_t j = 0; j < 32; ++j)
        for (uint32_t i = 0; i < 32; ++i) {
            double x = 2.0 * (i + 0.5) / 32.0 - 1.0, z = -(1.0 - 2.0 * (j + 0.5) / 32.0);
            double d2 = 4.0 + x * x + z * z, cos_t = 2.0 / std::sqrt(d2);
            double sc = std::clamp((cos_t - co) / (ci - co), 0.0, 1.0);
            double want = 0.6 / glm::pi<double>() * 8.0 * sc * sc * cos_t / d2;
            EXPECT_NEAR(pixel(im, i, j).x, want, 1e-4 + 1e-3 * want) << i << "," << j;
            lit += sc == 1.0, dark += sc == 0.0, falloff += sc > 0.0 && sc < 1.0;
        }
    EXPECT_GT(lit, 20);
    EXPECT_GT(dark, 20);
    EXPECT_GT(falloff, 20);

    // A directional light of irradiance E = 3 at 45 degrees: the floor is a/pi E cos 45.
    s.punctual_lights[0].kind = PunctualKind::Directional;
    s.punctual_lights[0].direction = glm::normalize(vec3(0, -1, -1));
    s.punctual_lights[0].intensity = vec3(3.0f);
    Image d = render(s, rs);
    EXPECT_NEAR(pixel(d, 16, 16).x, 0.6 / glm::pi<double>() * 3.0 * std::sqrt(0.5), 1e-5);
}

TEST(PunctualLights, RoughMetalShowsAPointLightThroughItsLobeDensity) {
    // A point light can only be reached by next-event estimation, so a rough metal floor shows
    // it exactly where its fuzzy lobe has density: the radiance towards the eye is
    // f cos I / d^2 with f cos = albedo * pdf(l) (the lobe's weight is its albedo), pdf the
    // density of normalize(R + r * ball) at the light direction l: the ball's volume along l,
    // (t1^3 - t0^3) / (4 pi r^3) over the chord [t0, t1] of the ray from the origin through
    // the ball B(R, r) (materials.glsl fuzz_pdf), here in double precision. Regular sampling
    // at 1 spp evaluates it at each pixel's centre; nothing else lights the floor.
    PunctualLight point;
    point.position = vec3(0.3f, 1.5f, 0.2f);
    point.intensity = vec3(5.0f);
    Image im = sheet_under_point_lights(metal(vec3(0.8f), 0.5f), {point});
    int lit = 0;
    double brightest = 0;
    for (uint32_t j = 0; j < 16; ++j)
        for (uint32_t i = 0; i < 16; ++i) {
            dvec3 p(2.0 * (i + 0.5) / 16.0 - 1.0, 0.0, -(1.0 - 2.0 * (j + 0.5) / 16.0));
            dvec3 wo = glm::normalize(p - dvec3(0, 1, 0));
            dvec3 r = glm::reflect(wo, dvec3(0, 1, 0));
            dvec3 to = dvec3(point.position) - p;
            double d2 = glm::dot(to, to);
            dvec3 l = to / std::sqrt(d2);
            double want = 0.8 * fuzz_density(l, r, 0.5) * 5.0 / d2;
            EXPECT_NEAR(pixel(im, i, j).x, want, 2e-4 + 2e-3 * want) << i << "," << j;
            lit += want > 0.0;
            brightest = std::max(brightest, want);
        }
    EXPECT_GT(lit, 20);           // the highlight covers some pixels ...
    EXPECT_LT(lit, 256);          // ... and not all of them: the lobe's edge is in the image
    EXPECT_GT(brightest, 0.5);
}

// ---- Shading normals ------------------------------------------------------------------------

TEST(ShadingNormals, AreTurnedToFaceTheIncomingRay) {
    // A floor (geometric normal +y) whose shading normals all lean towards +x,
    // n = normalize(1, 0.25, 0), lit by a directional light straight down (irradiance E = 2) in
    // black surroundings; albedo a = 0.5, one bounce. docs/conventions.md: the shading normal is turned
    // to face the incoming ray. Seen from +x, n faces the eye and the floor shows Lambert's
    // a/pi E (n . up). Seen from -x at a grazing angle the eye is above the geometric surface
    // but behind n, so the turned normal is -n, which faces away from the light: nothing
    // reaches the eye (every BSDF direction leaves into the black). Turning n by the
    // geometric side instead would light it exactly as seen from +x.
    Scene s;
    s.materials.push_back(diffuse(vec3(0.5f)));
    quad(s, vec3(-50, 0, 50), vec3(100, 0, 0), vec3(0, 0, -100), 0);
    const vec3 n = glm::normalize(vec3(1.0f, 0.25f, 0.0f));
    for (Triangle& t : s.triangles) {
        t.n[0] = t.n[1] = t.n[2] = n;
        t.has_normals = true;
    }
    PunctualLight sun;
    sun.kind = PunctualKind::Directional;
    sun.direction = vec3(0, -1, 0);
    sun.intensity = vec3(2.0f);
    s.punctual_lights.push_back(sun);
    RenderSettings rs;
    rs.width = rs.height = 8;
    rs.spp = 4;
    rs.max_bounces = 1;
    auto look = [&](vec3 eye) {
        s.camera = camera_at(eye, 0.05f);
        s.camera.forward = glm::normalize(-eye); // at the origin
        s.camera.right = glm::normalize(glm::cross(s.camera.forward, vec3(0, 1, 0)));
        s.camera.up = glm::cross(s.camera.right, s.camera.forward);
        return render(s, rs);
    };
    Image facing = look(vec3(10, 1, 0)), behind = look(vec3(-10, 1, 0));
    expect_finite(behind);
    const double lambert = 0.5 / glm::pi<double>() * 2.0 * double(n.y);
    EXPECT_NEAR(mean_red(facing, 0, 0, 8, 8), lambert, 1e-4);
    EXPECT_EQ(mean_red(behind, 0, 0, 8, 8), 0.0);
}

} // namespace
} // namespace drt::test
