// render.comp — the render kernel: each invocation is one pixel of the dispatch's tile and adds
// samples [sample_start, sample_start + sample_count) of it to the accumulation buffer
// (film.glsl). An invocation stops early when lavapipe's loop limit is reached and the host
// dispatches the pixel again (bindings.glsl, "lavapipe's loop limit").
#version 460
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"

layout(local_size_x = WORKGROUP_SIZE_X, local_size_y = WORKGROUP_SIZE_Y, local_size_z = 1) in;
layout(push_constant) uniform Push { DispatchParams params; };

#include "camera.glsl"
#include "film.glsl"
#include "integrate.glsl"

void main() {
    uvec2 px = gl_GlobalInvocationID.xy + uvec2(params.tile_x, params.tile_y);
    if (px.x >= globals.width || px.y >= globals.height) return;
    // The sampler is keyed by the frame's pixel index, the film by the pixel's slot in the
    // film's region, so a region renders exactly the samples the whole frame would.
    uvec2 f = px - uvec2(params.film_x, params.film_y); // left of or above the film: wraps
    if (f.x >= params.film_width || f.y >= params.film_height) return;
    uint pixel = px.y * globals.width + px.x;
    uint slot = f.y * params.film_width + f.x;

    // The pixel resumes at its own count: normally sample_start, more if an earlier round of
    // this pass already added some.
    uint first = max(params.count_base + samples_in(slot), params.sample_start);
    uint last = params.sample_start + params.sample_count;
    FilmSum sum = FILM_ZERO; // exact: the same bits however the samples are split (film.glsl)
    uint rays = 0u;
    uint done = 0u;
    uint cut = 0u;
    bool stopped = false;
    // Tested at the bottom (bindings.glsl, "Loops on lavapipe"): a loop tested at the top runs
    // its whole body once more, masked, when the test fails, and this body is the renderer.
    uint index = first;
    if (index < last) do {
        Sampler s = make_sampler(pixel, index, globals.seed, globals.strata, globals.strata_x,
                                 globals.strata_y);
        uint sample_rays = 0u;
        vec3 L = radiance(camera_sample(vec2(px) + next_pixel_2d(s), s), s, sample_rays);
        // A NaN or infinite sample would poison the pixel for good; it marks a bug, and is
        // dropped (counted as black) rather than kept.
        if (any(isnan(L)) || any(isinf(L))) L = vec3(0.0);
        bool keep = true;
        if (loop_limit_reached()) {
            // The sample may be wrong: drop it and stop, unless it is the first of a round in
            // which the host asks to keep it (it alone needs more than the limit).
            stopped = true;
            keep = params.keep_cut != 0u && done == 0u;
            if (keep) cut++;
        }
        if (keep) {
            add_sample(sum, L);
            done++;
            rays += sample_rays;
        }
        ++index;
    } while (index < last && !stopped);
    if (done > 0u) accumulate(slot, sum, done);
    if (first + done < last) atomicAdd(stats[STAT_PIXELS_BEHIND], 1u);
    if (done == 0u && first < last) atomicAdd(stats[STAT_PIXELS_STUCK], 1u);
    if (cut > 0u) atomicAdd(stats[STAT_SAMPLES_CUT], cut);
    atomicAdd(stats[STAT_PRIMARY_RAYS], done);
    atomicAdd(stats[STAT_TOTAL_RAYS], rays);
}
