// materials.comp — test kernel: shaders/materials.glsl's dielectric Fresnel reflectance.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "bindings.glsl"
#include "materials.glsl"
#include "test_layout.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { uint count; };
layout(std430, binding = BINDING_COUNT) readonly buffer Cases { FresnelCase cases[]; };
layout(std430, binding = BINDING_COUNT + 1) writeonly buffer Results { FresnelResult results[]; };

void main() {
    load_globals();
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    float cos_t;
    float f = fresnel_dielectric(cases[i].cos_i, cases[i].n_i, cases[i].n_t, cos_t);
    results[i] = FresnelResult(f, cos_t, 0.0, 0.0);
}
