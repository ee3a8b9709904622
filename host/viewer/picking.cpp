// picking.cpp — a ray against every triangle (Moller & Trumbore 1997) and sphere of the scene
// on the CPU. Brute force: F is pressed rarely, and a million triangles take milliseconds; the
// GPU's BVH is not worth a round trip here. Animated geometry is taken at its rest pose (the
// shutter's opening), which is how the scene was loaded.
#include "viewer/picking.h"

#include <cmath>

namespace drt {

float pick(const Scene& scene, glm::vec3 o, glm::vec3 d) {
    float best = -1.0f;
    auto take = [&](float t) {
        if (t > 0.0f && (best < 0.0f || t < best)) best = t;
    };
    for (const Triangle& tri : scene.triangles) { // Moller-Trumbore
        glm::vec3 e1 = tri.p[1] - tri.p[0], e2 = tri.p[2] - tri.p[0];
        glm::vec3 p = glm::cross(d, e2);
        float det = glm::dot(e1, p);
        if (std::abs(det) < 1e-12f) continue;
        glm::vec3 s = o - tri.p[0];
        float u = glm::dot(s, p) / det;
        if (u < 0.0f || u > 1.0f) continue;
        glm::vec3 q = glm::cross(s, e1);
        float v = glm::dot(d, q) / det;
        if (v < 0.0f || u + v > 1.0f) continue;
        take(glm::dot(e2, q) / det);
    }
    for (const Sphere& sp : scene.spheres) {
        glm::vec3 oc = o - sp.center;
        float a = glm::dot(d, d), b = glm::dot(oc, d), c = glm::dot(oc, oc) - sp.radius * sp.radius;
        float disc = b * b - a * c;
        if (disc < 0.0f) continue;
        float r = std::sqrt(disc);
        take((-b - r) / a);
        if (best < 0.0f) take((-b + r) / a); // inside the sphere
    }
    return best;
}

} // namespace drt
