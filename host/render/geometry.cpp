// geometry.cpp — world-space triangles (moving ones in their node's space at shutter_open,
// shaders/motion.glsl) with their shading normals, and analytic spheres, as the records the
// traversal and shading read; and the box of each primitive the BVH is built over.
#include "render/geometry.h"

#include "render/motion.h"

namespace drt {

GeometryTable pack_geometry(const Scene& scene, bool moving) {
    GeometryTable g;
    bool any_normals = false;
    for (const Triangle& t : scene.triangles) any_normals |= t.has_normals;
    g.triangles.resize(scene.triangles.size());
    if (any_normals) g.normals.resize(scene.triangles.size());
    for (size_t i = 0; i < scene.triangles.size(); ++i) {
        const Triangle& t = scene.triangles[i];
        gpu::Triangle& r = g.triangles[i];
        r.p0 = t.p[0];
        r.p1 = t.p[1];
        r.p2 = t.p[2];
        r.material = t.material;
        r.light = gpu::NONE;
        r.motion = kernel_track(moving, t.motion);
        if (any_normals)
            for (int k = 0; k < 3; ++k) (&g.normals[i].n0)[k] = glm::vec4(t.n[k], 0.0f);
    }
    g.spheres.reserve(scene.spheres.size());
    for (const Sphere& s : scene.spheres) {
        gpu::Sphere r{};
        r.center = s.center;
        r.radius = s.radius;
        r.material = s.material;
        r.light = gpu::NONE;
        r.motion = kernel_track(moving, s.motion);
        g.spheres.push_back(r);
    }
    return g;
}

std::vector<Aabb> primitive_bounds(const Scene& scene, bool moving) {
    const size_t nt = scene.triangles.size();
    std::vector<Aabb> bounds(nt + scene.spheres.size());
    for (size_t i = 0; i < nt; ++i) {
        const Triangle& t = scene.triangles[i];
        if (kernel_track(moving, t.motion) == gpu::NONE)
            for (const auto& p : t.p) bounds[i].grow(p);
        else
            bounds[i] = moving_points_bounds(scene.motions[t.motion], t.p, 3);
    }
    for (size_t i = 0; i < scene.spheres.size(); ++i) {
        const Sphere& s = scene.spheres[i];
        if (kernel_track(moving, s.motion) == gpu::NONE) {
            bounds[nt + i].grow(s.center - glm::vec3(s.radius));
            bounds[nt + i].grow(s.center + glm::vec3(s.radius));
        } else {
            bounds[nt + i] = moving_sphere_bounds(scene.motions[s.motion], s.center, s.radius);
        }
    }
    return bounds;
}

} // namespace drt
