// film.comp — test kernel: shaders/film.glsl's fixed-point conversion and addition, one case
// an invocation.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "bindings.glsl"
#include "film.glsl"
#include "test_layout.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { uint count; };
layout(std430, binding = BINDING_COUNT) readonly buffer Cases { FilmCase cases[]; };
layout(std430, binding = BINDING_COUNT + 1) writeonly buffer Results { FilmResult results[]; };

void main() {
    load_globals();
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    FilmCase c = cases[i];
    results[i].fixed_a = to_fixed(c.a);
    results[i].fixed_sum = add_fixed(to_fixed(c.a), to_fixed(c.b));
}
