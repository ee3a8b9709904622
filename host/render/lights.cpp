// lights.cpp — what next-event estimation samples (shaders/lights.glsl). Area lights are
// picked in proportion to their power, luminance(emission) x area x pi (x 2 when
// double-sided), so bright large emitters get most shadow rays (pbrt-v3 14.3's power light
// distribution); punctual lights are taken radiometrically (docs/conventions.md, "Punctual
// lights").
#include "render/lights.h"

#include "render/motion.h"

#include <cmath>
#include <numeric>

namespace drt {

static float luminance(const glm::vec3& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

std::vector<gpu::AreaLight> pack_area_lights(const Scene& scene, GeometryTable& geometry) {
    std::vector<gpu::AreaLight> lights;
    std::vector<float> power;
    auto add = [&](uint32_t kind, uint32_t index, float p, uint32_t& light) {
        if (!(p > 0.0f) || !std::isfinite(p)) return;
        light = static_cast<uint32_t>(lights.size());
        lights.push_back({kind, index, 0.0f, 0.0f});
        power.push_back(p);
    };
    for (uint32_t i = 0; i < scene.triangles.size(); ++i) {
        const Triangle& t = scene.triangles[i];
        const Material& m = scene.materials[t.material];
        if (!m.emits()) continue;
        float area = 0.5f * glm::length(glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]));
        float p = luminance(m.emission) * area * float(M_PI) * (m.double_sided ? 2.0f : 1.0f);
        add(gpu::LIGHT_TRIANGLE, i, p, geometry.triangles[i].light);
    }
    for (uint32_t i = 0; i < scene.spheres.size(); ++i) {
        const Sphere& s = scene.spheres[i];
        const Material& m = scene.materials[s.material];
        if (!m.emits()) continue;
        float p = luminance(m.emission) * 4.0f * float(M_PI) * s.radius * s.radius * float(M_PI);
        add(gpu::LIGHT_SPHERE, i, p, geometry.spheres[i].light);
    }
    if (lights.empty()) return lights;
    double total = std::accumulate(power.begin(), power.end(), 0.0);
    double cdf = 0.0;
    for (size_t i = 0; i < lights.size(); ++i) {
        lights[i].pick_probability = static_cast<float>(power[i] / total);
        cdf += power[i] / total;
        lights[i].cdf = static_cast<float>(cdf);
    }
    lights.back().cdf = 1.0f; // u < 1 always lands on a light
    return lights;
}

std::vector<gpu::PunctualLight> pack_punctual_lights(const Scene& scene, bool moving) {
    std::vector<gpu::PunctualLight> out;
    for (const PunctualLight& l : scene.punctual_lights) {
        gpu::PunctualLight g{};
        g.position = l.position;
        g.direction = l.direction;
        g.intensity = l.intensity;
        g.kind = l.kind == PunctualKind::Point  ? gpu::PUNCTUAL_POINT
                 : l.kind == PunctualKind::Spot ? gpu::PUNCTUAL_SPOT
                                                : gpu::PUNCTUAL_DIRECTIONAL;
        g.cos_inner = std::cos(l.inner_cone);
        g.cos_outer = std::cos(l.outer_cone);
        g.motion = kernel_track(moving, l.motion);
        out.push_back(g);
    }
    return out;
}

} // namespace drt
