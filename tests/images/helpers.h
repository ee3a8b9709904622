// helpers.h — small scenes built in C++ for the image tests, and the in-process render that
// runs them on the test context (validation on).
#pragma once

#include "image/image_io.h"
#include "render/renderer.h"
#include "shaders/harness.h"

#include <algorithm>
#include <cmath>
#include <vector>
#include <glm/gtc/constants.hpp>

namespace drt::test {

inline Image render(const Scene& scene, RenderSettings settings, uint32_t frames = 1) {
    FlatScene flat = flatten(scene);
    std::unique_ptr<Renderer> r = make_renderer(context(), scene, flat, settings);
    for (uint32_t f = 0; f < frames; ++f) r->render(settings.spp / frames);
    EXPECT_EQ(r->samples_done(), settings.spp);
    EXPECT_EQ(vk::Context::validation_messages(), 0);
    return Image{settings.width, settings.height, r->image()};
}

inline glm::vec3 pixel(const Image& im, uint32_t x, uint32_t y) {
    const float* p = &im.rgba[4 * (size_t(y) * im.width + x)];
    return {p[0], p[1], p[2]};
}

inline void expect_finite(const Image& im) {
    for (float v : im.rgba) ASSERT_TRUE(std::isfinite(v));
}

// A camera at `eye` looking down -Z with the given vertical field of view.
inline Camera camera_at(glm::vec3 eye, float yfov) {
    Camera c;
    c.position = eye;
    c.yfov = yfov;
    return c;
}

// A camera at `eye` looking straight down (-Y), +X to the right, -Z up in the image.
inline Camera camera_down(glm::vec3 eye, float yfov) {
    Camera c = camera_at(eye, yfov);
    c.forward = glm::vec3(0, -1, 0);
    c.up = glm::vec3(0, 0, -1);
    c.right = glm::vec3(1, 0, 0);
    return c;
}

inline Triangle tri(glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t material) {
    Triangle t;
    t.p[0] = a, t.p[1] = b, t.p[2] = c;
    glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    t.n[0] = t.n[1] = t.n[2] = n;
    t.material = material;
    return t;
}

// A parallelogram corner + s a + t b, front along a x b.
inline void quad(Scene& s, glm::vec3 corner, glm::vec3 a, glm::vec3 b, uint32_t material) {
    s.triangles.push_back(tri(corner, corner + a, corner + a + b, material));
    s.triangles.push_back(tri(corner, corner + a + b, corner + b, material));
}

inline Material emitter(glm::vec3 radiance, bool double_sided = false) {
    Material m;
    m.base_color = glm::vec3(0.0f);
    m.emission = radiance;
    m.double_sided = double_sided;
    return m;
}

inline Material diffuse(glm::vec3 albedo) {
    Material m;
    m.base_color = albedo;
    return m;
}

// Mean of channel 0 over pixels [x0, x1) x [y0, y1).
inline double mean_red(const Image& im, uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1) {
    double s = 0;
    for (uint32_t y = y0; y < y1; ++y)
        for (uint32_t x = x0; x < x1; ++x) s += pixel(im, x, y).x;
    return s / double((x1 - x0) * (y1 - y0));
}

inline Material metal(glm::vec3 albedo, float roughness) {
    Material m;
    m.base_color = albedo;
    m.metallic = 1.0f;
    m.roughness = roughness;
    return m;
}

// A rough metal floor (y = 0, 10 x 10) under a sphere light of the given radius and radiance
// at (0, 1, -3), black around, seen from (0, 1, 1) looking down the floor towards the light's
// reflection: the glossy-reflection scene of the fireflies and next-event-estimation tests.
inline Scene metal_floor_under_sphere_light(float albedo, float roughness, float radius,
                                            float radiance, float yfov) {
    Scene s;
    s.materials = {metal(glm::vec3(albedo), roughness), emitter(glm::vec3(radiance))};
    quad(s, glm::vec3(-5, 0, 5), glm::vec3(10, 0, 0), glm::vec3(0, 0, -10), 0);
    s.spheres.push_back({glm::vec3(0, 1.0f, -3), radius, 1, 0});
    s.camera = camera_at(glm::vec3(0, 1.0f, 1), yfov);
    s.camera.forward = glm::normalize(glm::vec3(0, -0.45f, -1));
    s.camera.up = glm::normalize(glm::cross(s.camera.right, s.camera.forward));
    return s;
}

// Channel 0 of `seeds` renders with seeds first_seed, first_seed + 1, ...: each pixel's mean
// and variance across them, the image mean and its standard error, the largest pixel.
struct SeedStats {
    double image_mean = 0, standard_error = 0, mean_pixel_variance = 0, largest_pixel_variance = 0;
    double largest = 0, median_pixel = 0;
};

inline SeedStats seed_stats(const Scene& scene, RenderSettings rs, int seeds, uint32_t first_seed) {
    const size_t n = size_t(rs.width) * rs.height;
    std::vector<double> sum(n, 0.0), sum2(n, 0.0), means;
    SeedStats st;
    for (int k = 0; k < seeds; ++k) {
        rs.seed = first_seed + uint32_t(k);
        Image im = render(scene, rs);
        expect_finite(im);
        means.push_back(mean_red(im, 0, 0, rs.width, rs.height));
        for (size_t i = 0; i < n; ++i) {
            double v = im.rgba[4 * i];
            sum[i] += v, sum2[i] += v * v;
            st.largest = std::max(st.largest, v);
        }
    }
    double var = 0;
    for (double m : means) st.image_mean += m / seeds;
    for (double m : means) var += (m - st.image_mean) * (m - st.image_mean) / (seeds - 1);
    st.standard_error = std::sqrt(var / seeds);
    std::vector<double> pixel_means(n);
    for (size_t i = 0; i < n; ++i) {
        double v = (sum2[i] - sum[i] * sum[i] / seeds) / (seeds - 1);
        st.mean_pixel_variance += v / double(n);
        st.largest_pixel_variance = std::max(st.largest_pixel_variance, v);
        pixel_means[i] = sum[i] / seeds;
    }
    std::nth_element(pixel_means.begin(), pixel_means.begin() + n / 2, pixel_means.end());
    st.median_pixel = pixel_means[n / 2];
    return st;
}

// Irradiance at p (normal n) from a Lambertian polygon of radiance L (Lambert 1760; Arvo,
// "Analytic Methods for Simulated Light Transport", 1995, eq. 3.9):
// E = L/2 |sum_i theta_i n . (R_i x R_i+1)/|R_i x R_i+1||, R_i unit vectors to the vertices.
inline double polygon_irradiance(glm::dvec3 p, glm::dvec3 n, const std::vector<glm::dvec3>& v,
                                 double L) {
    double sum = 0;
    for (size_t i = 0; i < v.size(); ++i) {
        glm::dvec3 a = glm::normalize(v[i] - p), b = glm::normalize(v[(i + 1) % v.size()] - p);
        glm::dvec3 c = glm::cross(a, b);
        double len = glm::length(c);
        if (len < 1e-15) continue;
        sum += std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0)) * glm::dot(n, c / len);
    }
    return 0.5 * L * std::abs(sum);
}

} // namespace drt::test
