// integrate.glsl — the path tracer: radiance along one camera ray (Kajiya 1986), with
// next-event estimation at diffuse vertices combined with BSDF sampling by multiple importance
// sampling (Veach 1997, power heuristic), specular (metal, glass) vertices followed by their
// sampled direction only, and Russian roulette (unbiased: survivors are divided by the
// survival probability). `max_bounces` counts scattering events (DESIGN.md, --max-bounces).
#ifndef DRT_INTEGRATE_GLSL
#define DRT_INTEGRATE_GLSL

#include "bvh.glsl"
#include "lights.glsl"
#include "materials.glsl"

// Paths roulette from this many scattering events on (pbrt and Mitsuba use 3-5).
const uint ROULETTE_DEPTH = 3u;

// Spawn point off a surface (Waechter & Binder, "A Fast and Robust Method for Avoiding
// Self-Intersection", Ray Tracing Gems ch. 6): move p along n by a few float ULPs, which
// scales with |p| and so holds near the origin and 10^5 units away alike. Their int_scale of
// 256 ULPs covers a hit point rebuilt from the ray (o + t d) and rays that may meet their own
// surface again. drt rebuilds the point from the primitive (barycentrics, or projected onto
// the sphere), good to a few ULPs (pbrt-v3 3.9.2), and never tests a ray against the surface
// it leaves (bvh.glsl, `from`), so 4 ULPs do: 0.004 units 10^4 units away, where 256 lifted
// shadow rays by 0.25, over the occluders of a unit-sized scene.
vec3 offset_ray(vec3 p, vec3 n) {
    const float origin = 1.0 / 32.0;
    const float float_scale = 1.0 / 65536.0;
    const float int_scale = 4.0;
    ivec3 of_i = ivec3(int_scale * n);
    vec3 p_i = vec3(intBitsToFloat(floatBitsToInt(p.x) + (p.x < 0.0 ? -of_i.x : of_i.x)),
                    intBitsToFloat(floatBitsToInt(p.y) + (p.y < 0.0 ? -of_i.y : of_i.y)),
                    intBitsToFloat(floatBitsToInt(p.z) + (p.z < 0.0 ? -of_i.z : of_i.z)));
    return vec3(abs(p.x) < origin ? p.x + float_scale * n.x : p_i.x,
                abs(p.y) < origin ? p.y + float_scale * n.y : p_i.y,
                abs(p.z) < origin ? p.z + float_scale * n.z : p_i.z);
}

float power_heuristic(float a, float b) {
    float a2 = a * a;
    float b2 = b * b;
    return a2 + b2 > 0.0 ? a2 / (a2 + b2) : 0.0;
}

float max3(vec3 v) { return max(v.x, max(v.y, v.z)); }

// The shadow ray from the offset origin to the point `dist` along `dir` from p, stopping just
// short of it. Aiming from the ray's real origin matters: the offset grows with |p| (far from
// the origin it is a good fraction of a unit), and a ray from there that kept p's distance
// would reach the light's own surface and call it an occluder. dist 1e30: a direction only.
bool shadowed(vec3 origin, vec3 p, LightSample ls, float time, uint from) {
    if (ls.dist >= 1e30) return occluded(Ray(origin, ls.dir, time), 0.0, 1e30, from, NONE);
    vec3 to = (p + ls.dir * ls.dist) - origin;
    float d = length(to);
    return d > 0.0 &&
           occluded(Ray(origin, to / d, time), 0.0, d * (1.0 - 1e-4), from, ls.prim);
}

struct SurfaceHit {
    vec3 p;        // position, recomputed from the primitive for precision
    vec3 ng;       // unit geometric normal (triangle: counter-clockwise front; sphere: outward)
    vec3 ns;       // unit shading normal (same side as ng)
    uint material;
    uint light;    // AreaLight index or NONE
};

SurfaceHit surface_at(Ray ray, Hit hit) {
    SurfaceHit sh;
    if (!HAS_SPHERES || hit.prim < globals.num_triangles) {
        Triangle tri = triangle_at(hit.prim, ray.time);
        float b0 = 1.0 - hit.bary.x - hit.bary.y;
        sh.p = b0 * tri.p0 + hit.bary.x * tri.p1 + hit.bary.y * tri.p2;
        sh.ng = normalize(cross(tri.p1 - tri.p0, tri.p2 - tri.p0));
        sh.ns = sh.ng;
        if (HAS_SHADING_NORMALS) {
            TriangleNormals tn = normals[hit.prim];
            vec3 n = b0 * tn.n0.xyz + hit.bary.x * tn.n1.xyz + hit.bary.y * tn.n2.xyz;
            if (HAS_MOTION && tri.motion != NONE) n = transform_normal(motion_at(tri.motion, ray.time), n);
            if (dot(n, n) > 0.0) sh.ns = normalize(n);
            if (dot(sh.ns, sh.ng) < 0.0) sh.ns = -sh.ns;
        }
        sh.material = tri.material;
        sh.light = tri.light;
    } else {
        Sphere s = sphere_at(hit.prim - globals.num_triangles, ray.time);
        vec3 p = ray.origin + hit.t * ray.dir;
        sh.ng = s.radius > 0.0 ? normalize(p - s.center) : -ray.dir;
        sh.p = s.center + s.radius * sh.ng;
        sh.ns = sh.ng;
        sh.material = s.material;
        sh.light = s.light;
    }
    return sh;
}

// Direct light at a diffuse vertex: LIGHT_SAMPLES area-light samples and every punctual light,
// each with a shadow ray. n is the shading normal and ng the geometric normal, both facing the
// viewer. With n light samples, MIS weighs the light strategy by n * pdf (Veach 9.2.4).
// Directions are judged against the shading normal alone, as Mitsuba 3 does (no geometric
// test); a shadow ray leaves from the side of the surface it goes to.
vec3 direct_light(vec3 p, vec3 n, vec3 ng, vec3 albedo, float time, uint from,
                  inout Sampler s, inout uint rays) {
    vec3 result = vec3(0.0);
    vec3 above = offset_ray(p, ng);
    vec3 below = offset_ray(p, -ng);
    loop_iterations++; // entering: lavapipe counts a loop's final, exiting test too
    for (uint k = 0u; HAS_AREA_LIGHTS && k < LIGHT_SAMPLES && globals.num_lights > 0u; ++k) {
        loop_iterations++;
        LightSample ls = sample_area_light(p, time, s);
        float cos_s = dot(n, ls.dir);
        if (ls.pdf > 0.0 && cos_s > 0.0) {
            rays++;
            if (!shadowed(dot(ng, ls.dir) > 0.0 ? above : below, p, ls, time, from)) {
                float bsdf_pdf = cos_s / PI;
                float w = power_heuristic(float(LIGHT_SAMPLES) * ls.pdf, bsdf_pdf);
                result += (albedo / PI) * ls.radiance * cos_s * w / (float(LIGHT_SAMPLES) * ls.pdf);
            }
        }
    }
    if (HAS_PUNCTUAL_LIGHTS) {
        loop_iterations++; // entering: lavapipe counts a loop's final, exiting test too
        for (uint i = 0u; i < globals.num_punctual; ++i) {
            loop_iterations++;
            LightSample ls = sample_punctual(i, p, time);
            float cos_s = dot(n, ls.dir);
            if (cos_s <= 0.0 || max3(ls.radiance) <= 0.0) continue;
            rays++;
            if (!shadowed(dot(ng, ls.dir) > 0.0 ? above : below, p, ls, time, from)) result += (albedo / PI) * ls.radiance * cos_s;
        }
    }
    return result;
}

// Radiance arriving along `ray`. `rays` counts every ray traced (shadow rays included).
vec3 radiance(Ray ray, inout Sampler s, inout uint rays) {
    vec3 L = vec3(0.0);
    vec3 beta = vec3(1.0);
    bool specular = true; // the previous vertex was the camera or a specular lobe: no MIS
    float prev_pdf = 0.0; // solid-angle pdf of the diffuse direction that led here
    vec3 prev_p = ray.origin;
    uint from = NONE; // the primitive the ray leaves
    loop_iterations++; // entering: lavapipe counts a loop's final, exiting test too
    for (uint depth = 0u;; ++depth) {
        loop_iterations++;
        Hit hit;
        rays++;
        if (!trace_closest(ray, 0.0, 1e30, from, hit)) {
            L += beta * globals.background.rgb;
            break;
        }
        SurfaceHit sh = surface_at(ray, hit);
        Material m = materials[sh.material];
        bool front = dot(ray.dir, sh.ng) < 0.0;
        vec3 ng = front ? sh.ng : -sh.ng; // facing the incoming ray
        vec3 ns = front ? sh.ns : -sh.ns;

        if (HAS_AREA_LIGHTS && sh.light != NONE &&
            (front || (m.flags & MATERIAL_DOUBLE_SIDED) != 0u)) {
            float w = 1.0;
            if (!specular && LIGHT_SAMPLES > 0u)
                w = power_heuristic(prev_pdf, float(LIGHT_SAMPLES) *
                                                  area_light_pdf(sh.light, hit.prim, prev_p, sh.p,
                                                                 ray.time));
            L += beta * m.emission.rgb * w;
        }
        if (depth >= globals.max_bounces) break;

        uint lobe = choose_lobe(m, next_1d(s));
        vec3 dir;
        vec3 weight;
        if (HAS_GLASS && lobe == LOBE_GLASS) {
            if (!scatter_glass(m, ray.dir, ns, front, s, dir, weight)) break;
            specular = true;
        } else if (HAS_METAL && lobe == LOBE_METAL) {
            if (!scatter_metal(m, ray.dir, ns, s, dir, weight)) break;
            specular = true;
        } else {
            L += beta * direct_light(sh.p, ns, ng, m.base_color.rgb, ray.time, hit.prim, s, rays);
            dir = cosine_hemisphere(ns, next_2d(s));
            float cos_o = dot(dir, ns);
            if (cos_o <= 0.0) break;
            weight = m.base_color.rgb;
            prev_pdf = cos_o / PI;
            specular = false;
        }
        beta *= weight;
        if (depth + 1u >= ROULETTE_DEPTH) {
            float q = min(max3(beta), 0.95);
            if (next_1d(s) >= q) break;
            beta /= q;
        }
        if (max3(beta) <= 0.0) break;
        prev_p = sh.p;
        from = hit.prim;
        // Leave on the side the new direction goes: transmission crosses the surface.
        ray.origin = offset_ray(sh.p, dot(dir, ng) > 0.0 ? ng : -ng);
        ray.dir = dir;
    }
    return L;
}

#endif
