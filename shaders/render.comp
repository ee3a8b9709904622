// render.comp — the render kernel: each invocation is one pixel of the dispatch's tile and adds
// samples [sample_start, sample_start + sample_count) of it to the accumulation buffer. The
// pixel filter is the box: the image is sum / count (host/render.cpp divides).
#version 460
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"

layout(local_size_x = WORKGROUP_SIZE_X, local_size_y = WORKGROUP_SIZE_Y, local_size_z = 1) in;
layout(push_constant) uniform Push { DispatchParams params; };

#include "camera.glsl"
#include "integrate.glsl"

// Kahan-compensated add of x into accumulation slot `pixel`: keeps the mean exact to float
// precision over 10^5 and more samples. `precise` forbids the reassociation that would cancel
// the compensation.
void accumulate(uint pixel, vec4 x) {
    precise vec4 sum = accum[2u * pixel];
    precise vec4 c = accum[2u * pixel + 1u];
    precise vec4 y = x - c;
    precise vec4 t = sum + y;
    c = (t - sum) - y;
    accum[2u * pixel] = t;
    accum[2u * pixel + 1u] = c;
}

void main() {
    uvec2 px = gl_GlobalInvocationID.xy + uvec2(params.tile_x, params.tile_y);
    if (px.x >= globals.width || px.y >= globals.height) return;
    uint pixel = px.y * globals.width + px.x;

    vec3 sum = vec3(0.0);
    uint rays = 0u;
    for (uint i = 0u; i < params.sample_count; ++i) {
        Sampler s = make_sampler(pixel, params.sample_start + i, globals.seed, globals.strata,
                                 globals.strata_x, globals.strata_y);
        vec2 film = vec2(px) + next_pixel_2d(s);
        vec2 lens = HAS_THIN_LENS ? next_2d(s) : vec2(0.5);
        float time = globals.shutter_open;
        if (HAS_MOTION) time = mix(globals.shutter_open, globals.shutter_close, next_1d(s));
        Ray ray = camera_ray(film, lens, time);
        vec3 L = radiance(ray, s, rays);
        // A NaN or infinite sample would poison the pixel for good; it marks a bug, and is
        // dropped (counted as black) rather than kept.
        if (any(isnan(L)) || any(isinf(L))) L = vec3(0.0);
        sum += L;
    }
    accumulate(pixel, vec4(sum, float(params.sample_count)));
    atomicAdd(stats[STAT_PRIMARY_RAYS], params.sample_count);
    atomicAdd(stats[STAT_TOTAL_RAYS], rays);
}
