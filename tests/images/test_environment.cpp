// Image tests of the environment light (shaders/environment.glsl, docs/conventions.md
// "Background"): closed forms for a uniform environment and for a map that is uniform over
// the upper hemisphere, the map's directions and rotation as seen by camera rays, and the
// agreement of next-event estimation + MIS with BSDF sampling alone (--light-samples 0).
#include "images/helpers.h"

namespace drt::test {
namespace {

using glm::vec3;

constexpr float DEG = 3.14159265f / 180.0f;

// A w x h map whose rows in the upper hemisphere (v < 1/2) are `sky` and the rest black.
EnvironmentMap hemisphere_map(uint32_t w, uint32_t h, vec3 sky) {
    EnvironmentMap m;
    m.width = w, m.height = h;
    for (uint32_t j = 0; j < h; ++j)
        for (uint32_t i = 0; i < w; ++i) m.radiance.push_back(j < h / 2 ? sky : vec3(0.0f));
    return m;
}

TEST(Environment, UniformEnvironmentLightsAConvexSphereByItsAlbedo) {
    // A convex Lambertian sphere of albedo a in a uniform environment L sees only the
    // environment: L_o = integral over the hemisphere of (a / pi) L cos = a L (Lambert; pbrt's
    // furnace). BSDF sampling alone gives a L per sample. With the background sampled as a
    // light too (--sample-background) and NEE + MIS, both strategies sample cos / pi and both
    // directions escape, so each sample is exactly a L / 2 + a L / 2.
    Scene s;
    s.materials.push_back(diffuse(vec3(0.5f, 0.25f, 0.8f)));
    s.spheres.push_back({vec3(0, 0, -3), 1.0f, 0, 0});
    s.background = vec3(2.0f, 1.0f, 0.5f);
    s.camera = camera_at(vec3(0), 0.9f);
    for (uint32_t light_samples : {1u, 0u, 2u}) {
        s.sample_background = light_samples == 2u ? BackgroundSampling::On : BackgroundSampling::Off; // (2: one light sample, the background's too)
        RenderSettings rs;
        rs.width = rs.height = 16;
        rs.spp = 8;
        rs.light_samples = std::min(light_samples, 1u);
        Image im = render(s, rs);
        for (uint32_t y = 6; y < 10; ++y)
            for (uint32_t x = 6; x < 10; ++x) {
                vec3 p = pixel(im, x, y);
                EXPECT_NEAR(p.x, 1.0f, 1e-5f) << light_samples;
                EXPECT_NEAR(p.y, 0.25f, 1e-5f) << light_samples;
                EXPECT_NEAR(p.z, 0.4f, 1e-5f) << light_samples;
            }
        EXPECT_EQ(pixel(im, 0, 0), s.background);
    }
}

// A Lambertian plane of albedo a through the origin, its normal tilted by beta from +Y
// towards +X, filling the view of a camera looking down at it.
Scene tilted_plane(float beta) {
    Scene s;
    s.materials.push_back(diffuse(vec3(0.6f)));
    vec3 along(std::cos(beta), -std::sin(beta), 0.0f); // in the plane, across the tilt
    quad(s, -50.0f * along + vec3(0, 0, 50), 100.0f * along, vec3(0, 0, -100), 0);
    s.camera = camera_down(vec3(0, 2, 0), 0.3f);
    return s;
}

TEST(Environment, HemisphereMapLightsATiltedPlaneByItsSkyViewFactor) {
    // An environment of radiance L above the horizon and 0 below: a plane whose normal is
    // tilted by beta from +Y sees the part of the sky above its own horizon, of irradiance
    // E = pi L (1 + cos beta) / 2 (the sky view factor of a tilted plane; e.g. Duffie &
    // Beckman, "Solar Engineering of Thermal Processes", 2.19), so L_o = a L (1 + cos beta) / 2.
    // The plane hides nothing of that sky from itself. (Beyond 90 degrees the camera above
    // would see the other side, whose normal is tilted by 180 - beta.)
    for (float beta_deg : {0.0f, 60.0f, 80.0f}) {
        Scene s = tilted_plane(beta_deg * DEG);
        s.environment = hemisphere_map(32, 16, vec3(1.5f));
        RenderSettings rs;
        rs.width = rs.height = 16;
        rs.spp = 64;
        rs.max_bounces = 1;
        Image im = render(s, rs);
        expect_finite(im);
        double expected = 0.6 * 1.5 * (1.0 + std::cos(beta_deg * DEG)) / 2.0;
        // 256 pixels x 64 samples of an estimate whose relative spread per sample is below 1:
        // the standard error of the mean is under 0.3 %; 2 % is far outside it.
        EXPECT_NEAR(mean_red(im, 0, 0, 16, 16) / expected, 1.0, 0.02) << beta_deg;
    }
}

TEST(Environment, TheMapsCentreColumnLooksDownMinusZ) {
    // DESIGN.md: "row 0 is +Y up, the map's centre column looks down -Z". A map of three
    // columns, red, green, blue, over two rows, the top one dimmer: unturned, a camera looking
    // down -Z sees the centre column (u = 1/2, green); one looking towards +X sees u = 3/4
    // (blue), towards -X u = 1/4 (red), so the map seen from inside is not mirrored (+X is to
    // the right of a view down -Z); one looking straight up sees row 0.
    EnvironmentMap m;
    m.width = 3, m.height = 2;
    const vec3 colours[3] = {vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)};
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 3; ++i) m.radiance.push_back(colours[i] * (j == 0 ? 0.5f : 1.0f));
    struct View {
        const char* name;
        vec3 forward, up, right;
        vec3 expected;
    };
    const View views[] = {
        {"down -Z", vec3(0, 0, -1), vec3(0, 1, 0), vec3(1, 0, 0), colours[1]},
        {"towards +X", vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1), colours[2]},
        {"towards -X", vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, 0, -1), colours[0]},
        {"up", vec3(0, 1, 0), vec3(0, 0, 1), vec3(1, 0, 0), 0.5f * colours[1]},
    };
    for (const View& v : views) {
        Scene s;
        s.materials.push_back(diffuse(vec3(0.5f)));
        s.environment = m;
        s.camera = camera_at(vec3(0), 0.1f);
        s.camera.forward = v.forward, s.camera.up = v.up, s.camera.right = v.right;
        RenderSettings rs;
        rs.width = rs.height = 5;
        rs.spp = 4;
        rs.max_bounces = 0;
        Image im = render(s, rs);
        // Pixel (2, 3) is the one below the view's centre: looking sideways its rays dip
        // below the horizon, into row 1; looking up they stay in row 0 and lean towards -Z
        // (the view's down), within 45 degrees: u = atan2(-x, z) / 2 pi in [3/8, 5/8], in the
        // centre column.
        EXPECT_EQ(pixel(im, 2, 3), v.expected) << v.name;
    }
}

TEST(Environment, CameraRaysSeeTheMapWhereDesignPutsItAndTheRotation) {
    // A map of four columns: u in [0, 1/4) red, [1/4, 1/2) green, [1/2, 3/4) blue, the rest
    // white. DESIGN.md: the centre column (u = 1/2) looks down -Z; u = 3/4 towards +X
    // (docs/conventions.md: local d = (-sin theta sin phi, cos theta, sin theta cos phi),
    // phi = 2 pi u, so u = atan2(-x, z) / 2 pi). Turned by alpha about +Y (world = R_y(alpha)
    // local), the camera's -Z sees the local direction R_y(-alpha) (0, 0, -1) =
    // (sin alpha, 0, -cos alpha), at u = atan2(-sin alpha, -cos alpha) / 2 pi =
    // 1/2 + alpha / 360 (mod 1): alpha = 45 + 90 c degrees puts the middle of column
    // (c + 2) mod 4 in the view's centre, and alpha = -45 the middle of green, left of centre.
    EnvironmentMap m;
    m.width = 4, m.height = 2;
    const vec3 colours[4] = {vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1), vec3(1, 1, 1)};
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i) m.radiance.push_back(colours[i]);
    for (int c = -1; c < 4; ++c) {
        Scene s;
        s.materials.push_back(diffuse(vec3(0.5f)));
        s.environment = m;
        s.environment.rotation = (45.0f + 90.0f * c) * DEG; // u = 5/8 + c / 4
        s.camera = camera_at(vec3(0), 0.1f);
        RenderSettings rs;
        rs.width = rs.height = 4;
        rs.spp = 4;
        rs.max_bounces = 0;
        Image im = render(s, rs);
        const int column = (c + 2 + 4) % 4;
        EXPECT_EQ(pixel(im, 2, 2), colours[column]) << "rotation " << 45 + 90 * c;
    }
}

// The image mean of channel 0 and its standard error from `batches` batches of rs.spp
// independent samples (random sampler) on one Renderer: batch k's image is the difference of
// the accumulated sums after k + 1 and after k batches, so the pipeline is made once.
struct Estimate {
    double mean, se;
};
Estimate estimate(const Scene& s, RenderSettings rs, int batches) {
    rs.sampler = gpu::SAMPLER_RANDOM;
    FlatScene flat = flatten(s);
    std::unique_ptr<Renderer> r = make_renderer(context(), s, flat, rs);
    std::vector<double> means;
    double before = 0.0; // sum over pixels of the accumulated mean x samples so far
    for (int k = 0; k < batches; ++k) {
        r->render(rs.spp);
        Image im{rs.width, rs.height, r->image()};
        double now = mean_red(im, 0, 0, rs.width, rs.height) * r->samples_done();
        means.push_back((now - before) / rs.spp);
        before = now;
    }
    EXPECT_EQ(vk::Context::validation_messages(), 0);
    Estimate e{0.0, 0.0};
    for (double m : means) e.mean += m / batches;
    for (double m : means) e.se += (m - e.mean) * (m - e.mean) / (batches - 1);
    e.se = std::sqrt(e.se / batches);
    return e;
}

TEST(Environment, NextEventEstimationAndBsdfSamplingAgree) {
    // The same scenes with NEE + MIS (--light-samples 1) and with BSDF sampling alone (0):
    // both are unbiased, so their image means agree within their standard errors. A diffuse
    // floor, a rough metal sphere and a diffuse sphere, under a sky map with a small bright sun
    // and under a uniform background.
    Scene s;
    s.materials = {diffuse(vec3(0.7f)), metal(vec3(0.9f), 0.3f), diffuse(vec3(0.3f, 0.6f, 0.2f))};
    quad(s, vec3(-5, 0, 5), vec3(10, 0, 0), vec3(0, 0, -10), 0);
    s.spheres.push_back({vec3(-0.6f, 0.5f, -2), 0.5f, 1, 0});
    s.spheres.push_back({vec3(0.6f, 0.5f, -2.2f), 0.5f, 2, 0});
    s.camera = camera_at(vec3(0, 0.8f, 0.5f), 0.9f);
    Scene sky = s;
    sky.environment = hemisphere_map(16, 8, vec3(0.5f, 0.7f, 1.0f));
    for (uint32_t j = 1; j < 3; ++j)
        for (uint32_t i = 2; i < 4; ++i) sky.environment.radiance[j * 16 + i] = vec3(20.0f);
    Scene uniform = s;
    uniform.background = vec3(1.0f, 0.8f, 0.6f);
    uniform.sample_background = BackgroundSampling::On; // NEE of it too (--sample-background), against BSDF alone
    for (const Scene* sc : {&sky, &uniform}) {
        RenderSettings rs;
        rs.width = rs.height = 16;
        rs.spp = 4;
        rs.max_bounces = 3;
        rs.light_samples = 1;
        Estimate nee = estimate(*sc, rs, 10);
        rs.light_samples = 0;
        Estimate bsdf = estimate(*sc, rs, 10);
        double se = std::sqrt(nee.se * nee.se + bsdf.se * bsdf.se);
        EXPECT_LT(std::abs(nee.mean - bsdf.mean), 4.0 * se + 1e-4 * nee.mean)
            << (sc == &sky ? "sky" : "uniform") << ": " << nee.mean << " +- " << nee.se
            << " against " << bsdf.mean << " +- " << bsdf.se;
        // NEE earns its keep where the sun is small: a smaller standard error.
        if (sc == &sky) {
            EXPECT_LT(nee.se, bsdf.se);
        }
    }
}

} // namespace
} // namespace drt::test
