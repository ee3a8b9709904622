// geometry.h — the triangle, shading-normal and sphere records of shaders/intersect.glsl and
// their bounds for the BVH, in primitive id order (triangles first, then spheres).
#pragma once

#include "layout.h"
#include "render/bvh.h"
#include "scene/scene.h"

#include <vector>

namespace drt {

struct GeometryTable {
    std::vector<gpu::Triangle> triangles;
    std::vector<gpu::TriangleNormals> normals; // empty unless some triangle has normals
    std::vector<gpu::Sphere> spheres;
};

// `moving`: the scene moves while the shutter is open (pack_motion made tracks). Every
// record's light is NONE here; pack_area_lights fills it in.
GeometryTable pack_geometry(const Scene& scene, bool moving);

// Bounds of every primitive in primitive id order, enclosing its motion over the shutter.
std::vector<Aabb> primitive_bounds(const Scene& scene, bool moving);

} // namespace drt
