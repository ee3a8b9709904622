// intersect.comp — test kernel: shaders/intersect.glsl on one case per invocation.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "bindings.glsl"
#include "intersect.glsl"
#include "test_layout.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { uint count; };
layout(std430, binding = BINDING_COUNT) readonly buffer Cases { IntersectCase cases[]; };
layout(std430, binding = BINDING_COUNT + 1) writeonly buffer Results { IntersectResult results[]; };

void main() {
    load_globals();
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    IntersectCase c = cases[i];
    IntersectResult r = IntersectResult(0u, 0.0, 0.0, 0.0);
    float t;
    if (c.kind == CASE_TRIANGLE) {
        vec2 b;
        RayShear sh = make_shear(c.dir.xyz);
        if (intersect_triangle(c.origin.xyz, sh, c.p0.xyz, c.p1.xyz, c.p2.xyz, c.t_min, c.t_max, t, b))
            r = IntersectResult(1u, t, b.x, b.y);
    } else if (c.kind == CASE_BOX) {
        // t: the entry t; hit: whether the slab test enters the box before t_max.
        t = intersect_box(c.origin.xyz, safe_inverse(c.dir.xyz), c.p0.xyz, c.p1.xyz, c.t_max);
        if (t != BOX_MISSED) r = IntersectResult(1u, t, 0.0, 0.0);
    } else {
        if (intersect_sphere(c.origin.xyz, c.dir.xyz, c.p0.xyz, c.p0.w, c.t_min, c.t_max, false,
                             t))
            r = IntersectResult(1u, t, 0.0, 0.0);
    }
    results[i] = r;
}
