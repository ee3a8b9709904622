// traverse.comp — test kernel: shaders/bvh.glsl's closest-hit and any-hit traversal against a
// brute-force loop over every primitive with the same intersection code.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "bindings.glsl"
#include "bvh.glsl"
#include "test_layout.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { uint count; };
layout(std430, binding = BINDING_COUNT) readonly buffer Cases { TraverseCase cases[]; };
layout(std430, binding = BINDING_COUNT + 1) writeonly buffer Results { TraverseResult results[]; };

void main() {
    load_globals();
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    Ray ray = Ray(cases[i].origin.xyz, cases[i].dir.xyz, 0.0);
    float t_max = cases[i].origin.w;
    uint from = cases[i].leaving.x == 0u ? NONE : cases[i].leaving.x - 1u;
    Hit hit;
    trace_closest(ray, t_max, from, hit);
    Hit brute;
    brute.t = t_max;
    brute.prim = NONE;
    RayShear sh = make_shear(ray.dir);
    for (uint p = 0u; p < globals.num_triangles + globals.num_spheres; ++p)
        intersect_prim(ray, sh, p, from, NONE, brute);
    bool occ = occluded(TraceRay(ray, t_max, from, NONE));
    results[i] = TraverseResult(hit.prim, hit.t, brute.prim, brute.t, occ ? 1u : 0u, 0u, 0u, 0u);
}
