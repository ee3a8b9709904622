// sampling.comp — test kernel: the samplers of shaders/sampling.glsl, one sample a case.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "bindings.glsl"
#include "sampling.glsl"
#include "test_layout.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { uint count; };
layout(std430, binding = BINDING_COUNT) readonly buffer Cases { SampleCase cases[]; };
layout(std430, binding = BINDING_COUNT + 1) writeonly buffer Results { SampleResult results[]; };

void main() {
    load_globals();
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    SampleCase c = cases[i];
    Sampler s = make_sampler(c.pixel, c.index, globals.seed);
    s.dim = c.dim;
    vec2 v;
    if (c.kind == 0u) v = next_pixel_2d(s);
    else if (c.kind == 1u) v = next_2d(s);
    else if (c.kind == 2u) v = vec2(next_1d(s), 0.0);
    else if (c.kind == 3u) v = random_2d(s);
    else v = vec2(uintBitsToFloat(bitfieldReverse(sobol_dim1_digits(c.index))), 0.0); // raw bits
    results[i].value = vec4(v, 0.0, 0.0);
}
