// lights.comp — test kernel: quad lights' map of the unit square (shaders/lights.glsl,
// quad_barycentrics), on the lights of the scene the test uploads.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "bindings.glsl"
#include "lights.glsl"
#include "test_layout.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { uint count; };
layout(std430, binding = BINDING_COUNT) readonly buffer Cases { QuadCase cases[]; };
layout(std430, binding = BINDING_COUNT + 1) writeonly buffer Results { QuadResult results[]; };

void main() {
    load_globals();
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    QuadCase c = cases[i];
    uint prim;
    vec2 b = quad_barycentrics(light_at(c.light), c.u, prim);
    Triangle t = triangle_at(prim, 0.0);
    results[i].point = (1.0 - b.x - b.y) * t.p0 + b.x * t.p1 + b.y * t.p2;
    results[i].prim = prim;
}
