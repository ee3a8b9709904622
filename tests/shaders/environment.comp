// environment.comp — test kernel: shaders/environment.glsl's sample, pdf and radiance.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "bindings.glsl"
#include "environment.glsl"
#include "test_layout.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { uint count; };
layout(std430, binding = BINDING_COUNT) readonly buffer Cases { EnvCase cases[]; };
layout(std430, binding = BINDING_COUNT + 1) writeonly buffer Results { EnvResult results[]; };

void main() {
    load_globals();
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    EnvCase c = cases[i];
    Sampler s = make_sampler(c.pixel, c.index, globals.seed);
    LightSample ls = sample_environment(c.n, s);
    results[i].dir = ls.dir;
    results[i].pdf = ls.pdf;
    results[i].radiance = ls.radiance;
    results[i].pdf_eval = environment_pdf(c.n, ls.dir);
    results[i].radiance_eval = env_radiance(ls.dir);
}
