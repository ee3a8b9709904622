// environment.glsl — the environment as a light: the radiance of rays that leave the scene,
// sampled by next-event estimation and weighed against BSDF sampling by MIS (integrate.glsl).
// A map (--env; host/render/environment.cpp builds the tables): pixels piecewise constant
// (nearest lookups), sampled in proportion to luminance x sin(theta) by a marginal cdf over
// rows and a conditional cdf per row, pdf over the square / (2 pi^2 sin(theta)) per solid
// angle (pbrt-v3 14.2.4). Directions as DESIGN.md puts them (docs/conventions.md,
// "Background"): row 0 (v = 0) at +Y, the centre column (u = 1/2) down -Z, u = 3/4 towards +X
// (Mitsuba 3's envmap turned half a turn about +Y).
// Uniform (the background), compiled in where it is the scene's only light, with
// --sample-background on, or with DRT_ALL_FEATURES (beside other lights flatten() leaves it to
// BSDF sampling, whose cosine density is already the best for it): directions cosine-weighted
// about the shading normal, pdf cos / pi (for a constant emitter, the product of emission and
// cosine exactly), defined for every direction from the vertex, so a BSDF-sampled miss can be
// weighed against it (Path.prev_n).
#ifndef DRT_ENVIRONMENT_GLSL
#define DRT_ENVIRONMENT_GLSL

#include "bindings.glsl"
#include "lights.glsl"
#include "sampling.glsl"

// DRT_ALL_FEATURES sets HAS_ENV_MAP without a map: then the background is uniform.
bool env_has_map() { return HAS_ENV_MAP && globals.env_width > 0u; }

// The map's frame: world = R_y(alpha) local (--env-rotate alpha about +Y, right-handed).
vec3 env_to_local(vec3 d) {
    float c = globals.env_cos, s = globals.env_sin;
    return vec3(c * d.x - s * d.z, d.y, s * d.x + c * d.z);
}
vec3 env_to_world(vec3 d) {
    float c = globals.env_cos, s = globals.env_sin;
    return vec3(c * d.x + s * d.z, d.y, -s * d.x + c * d.z);
}

// The map pixel around local direction d: u = atan2(-x, z) / 2 pi in [0, 1), v = theta / pi.
uint env_pixel(vec3 d) {
    float u = atan(-d.x, d.z) * (0.5 / PI);
    u = u < 0.0 ? u + 1.0 : u;
    float v = acos(clamp(d.y, -1.0, 1.0)) * (1.0 / PI);
    uint i = min(uint(max(u, 0.0) * float(globals.env_width)), globals.env_width - 1u);
    uint j = min(uint(max(v, 0.0) * float(globals.env_height)), globals.env_height - 1u);
    return j * globals.env_width + i;
}

// Radiance arriving from direction dir (pointing away from the scene).
vec3 env_radiance(vec3 dir) {
    if (!env_has_map()) return globals.background.rgb;
    return env_texel(env_pixel(env_to_local(dir))).rgb;
}

// Solid-angle pdf with which sample_environment(n, ...) picks dir.
float environment_pdf(vec3 n, vec3 dir) {
    if (!env_has_map()) return max(dot(n, dir), 0.0) * (1.0 / PI);
    vec3 d = env_to_local(dir);
    // sin(theta) from x and z, not sqrt(1 - y^2): that cancels near the poles.
    float sin_theta = length(d.xz);
    if (!(sin_theta > 0.0)) return 0.0;
    return env_texel(env_pixel(d)).w / (2.0 * PI * PI * sin_theta);
}

// The interval of cdf[first .. first + n] that holds u: the largest i < n with
// cdf[first + i] <= u. cdf[first] = 0 and cdf[first + n] = 1 > u, so an interval of zero
// width (a row or pixel of no light) is never the answer. Tested at the bottom (bindings.glsl,
// "Loops on lavapipe").
uint env_find(uint first, uint n, float u) {
    uint lo = 0u;
    uint hi = n - 1u;
    if (lo < hi) do {
        uint mid = (lo + hi + 1u) / 2u;
        if (env_cdf_at(first + mid) <= u) lo = mid;
        else hi = mid - 1u;
    } while (lo < hi);
    return lo;
}

// u within cdf interval k of `first`, rescaled to [0, 1): the position inside the pixel.
float env_within(uint first, uint k, float u) {
    float lo = env_cdf_at(first + k);
    float hi = env_cdf_at(first + k + 1u);
    return clamp((u - lo) / (hi - lo), 0.0, ONE_MINUS_EPSILON);
}

// One environment direction from a vertex with shading normal n; a shadow ray to infinity.
LightSample sample_environment(vec3 n, inout Sampler s) {
    LightSample ls;
    ls.dist = FAR;
    ls.prim = NONE;
    vec2 u = next_2d(s);
    if (!env_has_map()) {
        ls.dir = cosine_hemisphere(n, u);
        ls.pdf = max(dot(n, ls.dir), 0.0) * (1.0 / PI);
        ls.radiance = globals.background.rgb;
        return ls;
    }
    uint w = globals.env_width;
    uint h = globals.env_height;
    uint j = env_find(0u, h, u.y);
    float v = (float(j) + env_within(0u, j, u.y)) / float(h);
    uint row = h + 1u + j * (w + 1u);
    uint i = env_find(row, w, u.x);
    float uu = (float(i) + env_within(row, i, u.x)) / float(w);
    float theta = PI * v;
    float phi = 2.0 * PI * uu;
    float sin_theta = sin(theta);
    ls.dir = env_to_world(vec3(-sin_theta * sin(phi), cos(theta), sin_theta * cos(phi)));
    // The pixel sampled, not a lookup of ls.dir: the density is exactly that pixel's.
    vec4 t = env_texel(j * w + i);
    ls.radiance = t.rgb;
    ls.pdf = sin_theta > 0.0 ? t.w / (2.0 * PI * PI * sin_theta) : 0.0;
    return ls;
}

#endif
