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
    load_globals();
    // lavapipe runs a workgroup's invocations eight at a time in x-major order: an 8 x 1 row
    // of pixels. Rearranged into 4 x 2 blocks, a subgroup's camera rays lie closer together.
    // Block b of the workgroup (layout.h asserts that its sides hold whole blocks).
    uint i = gl_LocalInvocationIndex;
    uint b = i / 8u, across = WORKGROUP_SIZE_X / 4u;
    uvec2 local = uvec2(b % across * 4u + (i & 3u), b / across * 2u + (i >> 2u & 1u));
    uvec2 px = gl_WorkGroupID.xy * gl_WorkGroupSize.xy + local +
               uvec2(params.tile_x, params.tile_y);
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
    // One path vertex an iteration, and a lane whose path ends starts its next sample in the
    // next iteration ("path regeneration"): on lavapipe a subgroup's lanes run in step and
    // every iteration costs all of them, so a lane that waited, masked, for the longest path of
    // its subgroup would waste a third of the bounce loop at 8 bounces. The loop tests at the
    // bottom (bindings.glsl, "Loops on lavapipe").
    uint index = first;
    Sampler s;
    Path path;
    path.alive = false;
    uint path_rays = 0u;
    if (index < last) do {
        if (!path.alive) {
            s = make_sampler(pixel, index, globals.seed);
            path = begin_path(camera_sample(vec2(px) + next_pixel_2d(s), s));
            path_rays = 0u;
        }
        path_vertex(path, s, path_rays);
        if (!path.alive) {
            vec3 L = path.L;
            // A NaN or infinite sample would poison the pixel for good; it marks a bug, and
            // is dropped (counted as black) rather than kept.
            if (any(isnan(L)) || any(isinf(L))) L = vec3(0.0);
            bool keep = true;
            if (loop_limit_reached()) {
                // The sample may be wrong: drop it and stop, unless it is the first of a round
                // in which the host asks to keep it (it alone needs more than the limit).
                stopped = true;
                keep = params.keep_cut != 0u && done == 0u;
                if (keep) cut++;
            }
            if (keep) {
                add_sample(sum, L);
                done++;
                rays += path_rays;
            }
            ++index;
        }
    } while (index < last && !stopped);
    // The limit can also end the loop in the middle of a path. A round that must keep a
    // pixel's first sample keeps what that path has gathered so far.
    if (path.alive && params.keep_cut != 0u && done == 0u) {
        vec3 L = path.L;
        if (any(isnan(L)) || any(isinf(L))) L = vec3(0.0);
        add_sample(sum, L);
        done++;
        cut++;
        rays += path_rays;
    }
    if (done > 0u) accumulate(slot, sum, done);
    if (first + done < last) atomicAdd(stats[STAT_PIXELS_BEHIND], 1u);
    if (done == 0u && first < last) atomicAdd(stats[STAT_PIXELS_STUCK], 1u);
    if (cut > 0u) atomicAdd(stats[STAT_SAMPLES_CUT], cut);
    atomicAdd(stats[STAT_PRIMARY_RAYS], done);
    atomicAdd(stats[STAT_TOTAL_RAYS], rays);
}
