// adaptive.comp — adaptive supersampling (course notes, "Adaptive supersampling"; Whitted 1980;
// Shirley 10.11): rays at the corners of a lattice of pixel-sized cells, a cell whose corners
// differ subdivided into four by its centre and edge midpoints down to 2^-depth of a pixel, and
// each pixel the area-weighted mean of the cells over it. One source, a pipeline per mode
// (layout.h ADAPTIVE_*, SPEC_ADAPTIVE_KERNEL), dispatched level by level over horizontal bands
// by host/adaptive.cpp.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"

layout(local_size_x = ADAPTIVE_WORKGROUP_SIZE, local_size_y = 1, local_size_z = 1) in;
layout(push_constant) uniform Push { AdaptiveParams params; };
// The mode this pipeline runs; the trace pipeline (ADAPTIVE_TRACE_COARSE) runs both trace modes,
// told apart by params.mode, with one call of the path tracer.
layout(constant_id = SPEC_ADAPTIVE_KERNEL) const uint KERNEL = ADAPTIVE_TRACE_COARSE;

// The band's lattice: colour and state of each point, band-local fine coordinates (i, j), point
// index j * row_length() + i. Shared points (pixel corners, edge midpoints) are stored once, so
// neighbouring pixels and sub-pixels read the one ray traced for them.
layout(std430, binding = ADAPTIVE_BINDING_COLOR) buffer Color { float color[]; };
layout(std430, binding = ADAPTIVE_BINDING_STATE) buffer State { uint state[]; };
layout(std430, binding = ADAPTIVE_BINDING_LIST) buffer List { uint list[]; };
layout(std430, binding = ADAPTIVE_BINDING_SCRATCH) buffer Scratch { vec4 scratch[]; };

#include "camera.glsl"
#include "film.glsl"
#include "integrate.glsl"

uint fine() { return 1u << params.depth; } // lattice points per pixel side, S = 2^depth
uint row_length() { return fine() * params.cells_x + 1u; }
uint point_index(uvec2 p) { return p.y * row_length() + p.x; }
bool traced(uvec2 p) { return state[point_index(p)] == ADAPTIVE_POINT_DONE; }

vec3 point_color(uvec2 p) {
    uint k = 3u * point_index(p);
    return vec3(color[k], color[k + 1u], color[k + 2u]);
}

// The ray of lattice point p (band-local). Its film position is the lattice's; the remaining
// dimensions (lens, time, lights, BSDF) come from a random Sampler keyed by the point's
// pass-global coordinates and the pass, so a shared point has one value and every sample is a
// pure function of (point, pass, seed).
void trace(uvec2 p) {
    uvec2 g = uvec2(p.x, p.y + fine() * params.band_row0);
    vec2 film = vec2(params.origin_x, params.origin_y) + vec2(g) / float(fine());
    Sampler s = make_sampler(g.x, g.y, globals.seed ^ (params.pass * 0x9e3779b9u));
    s.dim = 1u; // dimension 0, the pixel position, is the lattice point itself
    uint rays = 0u;
    vec3 L = radiance(camera_sample(film, s), s, rays);
    // As in render.comp: a NaN or infinite sample marks a bug and is dropped, not kept.
    if (any(isnan(L)) || any(isinf(L))) L = vec3(0.0);
    uint i = point_index(p);
    color[3u * i] = L.r;
    color[3u * i + 1u] = L.g;
    color[3u * i + 2u] = L.b;
    state[i] = ADAPTIVE_POINT_DONE;
    atomicAdd(stats[STAT_PRIMARY_RAYS], 1u);
    atomicAdd(stats[STAT_TOTAL_RAYS], rays);
    // A lattice point is traced once: one cut short by lavapipe's loop limit is kept and
    // reported (bindings.glsl).
    if (loop_limit_reached()) atomicAdd(stats[STAT_SAMPLES_CUT], 1u);
}

// The notes' colour difference, |r1 - r2| + |g1 - g2| + |b1 - b2|, on colours clamped to
// [0, 1] (as displayed) so the threshold's range [0, 3] means the same in bright scenes.
float difference(vec3 a, vec3 b) {
    vec3 d = abs(clamp(a, 0.0, 1.0) - clamp(b, 0.0, 1.0));
    return d.r + d.g + d.b;
}

// Puts p on the list of points to trace, once: the first cell to claim it wins.
void claim(uvec2 p) {
    uint i = point_index(p);
    if (atomicCompSwap(state[i], ADAPTIVE_POINT_NONE, ADAPTIVE_POINT_CLAIMED) ==
        ADAPTIVE_POINT_NONE)
        list[ADAPTIVE_LIST_ITEMS + atomicAdd(list[0], 1u)] = i;
}

// Where cells list r (layout.h) starts in the list buffer, and where its count lives.
uint cells_start(uint r) { return adaptive_cells_start(r, params.capacity); }
uint cells_count(uint r) { return adaptive_cells_count(r); }

// A cell of level l (size S / 2^l): level 0, cell `id` of the band; level l > 0, child id % 4
// of the id / 4-th cell that level l - 1 subdivided (listed by its centre). When its corners
// differ, claim its five new points, and list it when its children are to be decided.
// "Differ": the largest difference over the 6 pairs of corners (edges and diagonals) is at
// least the threshold; a threshold of 3 never subdivides (course notes).
void decide(uint id) {
    uint l = params.level;
    uint n = fine() >> l;
    uvec2 o;
    if (l == 0u) {
        o = uvec2(id % params.cells_x, id / params.cells_x) * n;
    } else {
        uint r = (l - 1u) & 1u;
        if (id >= 4u * list[cells_count(r)]) return; // the last workgroup's spare invocations
        uint centre = list[cells_start(r) + id / 4u];
        uvec2 c = uvec2(centre % row_length(), centre / row_length());
        o = c - uvec2(n) + uvec2(id & 1u, (id >> 1u) & 1u) * n;
    }
    if (params.threshold >= 3.0) return;
    vec3 k0 = point_color(o), k1 = point_color(o + uvec2(n, 0u));
    vec3 k2 = point_color(o + uvec2(0u, n)), k3 = point_color(o + uvec2(n, n));
    float d = max(max(max(difference(k0, k1), difference(k0, k2)),
                      max(difference(k0, k3), difference(k1, k2))),
                  max(difference(k1, k3), difference(k2, k3)));
    if (d < params.threshold) return;
    uint h = n / 2u;
    claim(o + uvec2(h, h));
    claim(o + uvec2(h, 0u));
    claim(o + uvec2(h, n));
    claim(o + uvec2(0u, h));
    claim(o + uvec2(n, h));
    if (l + 1u < params.depth) {
        uint r = l & 1u;
        list[cells_start(r) + atomicAdd(list[cells_count(r)], 1u)] = point_index(o + uvec2(h, h));
    }
}

// Bits 0, 2, 4, ... of m (one coordinate of a Morton index, up to 16 bits).
uint compact_bits(uint m) {
    m &= 0x55555555u;
    m = (m | (m >> 1u)) & 0x33333333u;
    m = (m | (m >> 2u)) & 0x0f0f0f0fu;
    m = (m | (m >> 4u)) & 0x00ff00ffu;
    m = (m | (m >> 8u)) & 0x0000ffffu;
    return m;
}

// Overlap of [a, a + n] with [lo, lo + len].
float overlap(float a, float n, float lo, float len) {
    return max(0.0, min(a + n, lo + len) - max(a, lo));
}

// The part of pixel (x, y)'s estimate from the band's cells: each leaf cell (one not
// subdivided) is the mean of its 4 corners, weighted by the area it shares with the pixel.
// The lattice's cells are pixel-sized and offset by origin in (-1, 0], so a pixel overlaps
// the cells (x + dx, y + dy), dx, dy in {0, 1}. Leaves are visited in Morton order, skipping
// every cell that misses the pixel, so a pixel costs about its leaves times the depth.
vec3 resolve(uint x, uint y) {
    uint S = fine();
    float fs = float(S);
    vec3 sum = vec3(0.0);
    for (uint dy = 0u; dy < 2u; ++dy) {
        for (uint dx = 0u; dx < 2u; ++dx) {
            uint cx = x + dx, cy = y + dy;
            if (cx >= params.cells_x || cy < params.band_row0 ||
                cy >= params.band_row0 + params.band_rows)
                continue;
            // The pixel in fine units of this cell: exact, as (x - cx) is a small integer.
            vec2 lo = (vec2(-float(dx), -float(dy)) - vec2(params.origin_x, params.origin_y)) * fs;
            uvec2 base = uvec2(cx, cy - params.band_row0) * S;
            for (uint m = 0u; m < S * S;) {
                uvec2 f = uvec2(compact_bits(m), compact_bits(m >> 1u));
                uint n = S;
                uvec2 o;
                float area;
                for (uint l = 0u;; ++l) {
                    o = f & ~uvec2(n - 1u);
                    area = overlap(float(o.x), float(n), lo.x, fs) *
                           overlap(float(o.y), float(n), lo.y, fs);
                    if (area <= 0.0 || l == params.depth || !traced(base + o + n / 2u)) break;
                    n /= 2u;
                }
                if (area > 0.0) {
                    vec3 mean = point_color(base + o) + point_color(base + o + uvec2(n, 0u)) +
                                point_color(base + o + uvec2(0u, n)) +
                                point_color(base + o + uvec2(n, n));
                    sum += (0.25 * area / (fs * fs)) * mean;
                }
                m += n * n;
            }
        }
    }
    return sum;
}

void main() {
    load_globals();
    uint id = params.first + gl_GlobalInvocationID.x;
    if (id >= params.count) return;
    if (KERNEL == ADAPTIVE_TRACE_COARSE) {
        uvec2 p = uvec2(0u);
        bool needed;
        if (params.mode == ADAPTIVE_TRACE_COARSE) {
            uint columns = params.cells_x + 1u;
            p = uvec2(id % columns, id / columns) * fine();
            needed = !traced(p); // the band's first row may be carried, already traced
        } else { // ADAPTIVE_TRACE_LIST
            needed = id < list[0]; // not the last workgroup's spare invocations
            if (needed) {
                uint i = list[ADAPTIVE_LIST_ITEMS + id];
                p = uvec2(i % row_length(), i / row_length());
            }
        }
        if (needed) trace(p);
    } else if (KERNEL == ADAPTIVE_DECIDE) {
        decide(id);
    } else if (KERNEL == ADAPTIVE_ARGS) {
        list[1] = (list[0] + ADAPTIVE_WORKGROUP_SIZE - 1u) / ADAPTIVE_WORKGROUP_SIZE;
        list[2] = 1u;
        list[3] = 1u;
        uint c = cells_count(params.level & 1u); // the cells of this level that subdivided
        list[c + 1u] = (4u * list[c] + ADAPTIVE_WORKGROUP_SIZE - 1u) / ADAPTIVE_WORKGROUP_SIZE;
        list[c + 2u] = 1u;
        list[c + 3u] = 1u;
    } else if (KERNEL == ADAPTIVE_RESOLVE) {
        uint x = id % globals.width, y = params.pixel_row0 + id / globals.width;
        scratch[y * globals.width + x] += vec4(resolve(x, y), 0.0);
    } else if (KERNEL == ADAPTIVE_COMMIT) {
        FilmSum f = FILM_ZERO;
        add_sample(f, scratch[id].rgb);
        accumulate(id, f, 1u);
        scratch[id] = vec4(0.0);
    }
}
