// render.comp — the render kernel: each invocation is one pixel of the dispatch's tile and adds
// samples [sample_start, sample_start + sample_count) of it to the accumulation buffer. The
// pixel filter is the box: the image is sum / count (host/render.cpp divides). An invocation
// stops early when its loop budget runs low and the host dispatches again (LOOP_BUDGET).
#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_vote : require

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

    // The pixel resumes at its own count: normally sample_start, more if an earlier round of
    // this pass already added some (see LOOP_BUDGET).
    uint first = max(uint(accum[2u * pixel].w), params.sample_start);
    uint last = params.sample_start + params.sample_count;
    // Compensated (Kahan) sum within the dispatch too, which may add thousands of samples.
    precise vec3 sum = vec3(0.0);
    precise vec3 carry = vec3(0.0);
    uint rays = 0u;
    uint done = 0u;
    // lavapipe runs a subgroup's invocations as SIMD lanes and counts a loop iteration whenever
    // any lane iterates, so the subgroup's sum of per-lane counts bounds its count. With
    // LOOP_BUDGETED the loop runs in step across the subgroup and stops, for all its lanes,
    // before that sum could pass LOOP_BUDGET; `costliest` is the largest such sum one sample
    // has cost so far.
    uint costliest = 0u;
    // Tested at the bottom (bindings.glsl, "Loops on lavapipe"): a loop tested at the top runs
    // its whole body once more, masked, when the test fails, and this body is the renderer.
    uint index = first;
    bool go = LOOP_BUDGETED ? subgroupAny(index < last) : index < last;
    loop_iterations++; // the masked run when no lane has a sample to add
    if (go) do {
        loop_iterations++;
        uint before = loop_iterations;
        if (index < last) {
            Sampler s = make_sampler(pixel, index, globals.seed, globals.strata, globals.strata_x,
                                     globals.strata_y);
            vec2 film = vec2(px) + next_pixel_2d(s);
            vec2 lens = HAS_THIN_LENS ? next_2d(s) : vec2(0.5);
            float time = globals.shutter_open;
            if (HAS_MOTION) time = mix(globals.shutter_open, globals.shutter_close, next_1d(s));
            Ray ray = camera_ray(film, lens, time);
            vec3 L = radiance(ray, s, rays);
            // A NaN or infinite sample would poison the pixel for good; it marks a bug, and is
            // dropped (counted as black) rather than kept.
            if (any(isnan(L)) || any(isinf(L))) L = vec3(0.0);
            precise vec3 y = L - carry;
            precise vec3 t = sum + y;
            carry = (t - sum) - y;
            sum = t;
            done++;
        }
        ++index;
        if (LOOP_BUDGETED) {
            costliest = max(costliest, subgroupAdd(loop_iterations - before));
            go = subgroupAny(index < last) &&
                 subgroupAdd(loop_iterations) + 2u * costliest <= LOOP_BUDGET;
        } else {
            go = index < last;
        }
    } while (go);
    if (done > 0u) accumulate(pixel, vec4(sum, float(done)));
    if (first + done < last) atomicAdd(stats[STAT_PIXELS_BEHIND], 1u);
    atomicAdd(stats[STAT_PRIMARY_RAYS], done);
    atomicAdd(stats[STAT_TOTAL_RAYS], rays);
    atomicMax(stats[STAT_LOOP_ITERATIONS], LOOP_BUDGETED ? costliest : loop_iterations);
}
