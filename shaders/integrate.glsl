// integrate.glsl — the path tracer: radiance along one camera ray (Kajiya 1986), with
// next-event estimation (area lights, punctual lights, the environment: environment.glsl) at
// diffuse and rough-metal vertices combined with BSDF sampling by
// multiple importance sampling (Veach 1997, power heuristic), perfect mirrors and glass
// followed by their sampled direction only, and Russian roulette (unbiased: survivors are
// divided by the survival probability). `max_bounces` counts scattering events (docs/conventions.md,
// --max-bounces).
#ifndef DRT_INTEGRATE_GLSL
#define DRT_INTEGRATE_GLSL

#include "bindings.glsl"
#include "bvh.glsl"
#include "environment.glsl"
#include "guiding.glsl"
#include "lights.glsl"
#include "materials.glsl"

// Paths roulette from this many scattering events on, as Mitsuba 3 does (rr_depth 5): from
// 3 (pbrt-v3) the Cornell box's error at equal samples was 1.34x higher for 0.7x the time,
// the glass scene's 1.6x for 0.85x (tools/race).
const uint ROULETTE_DEPTH = 5u;

// Spawn point off a surface (pbrt-v4 6.8.6, "Robust Spawned Ray Origins"): surface_at()
// bounds the rounding error of the hit point per axis (p_err); the origin moves along the
// geometric normal by that bound's extent along n, then each moved axis one float further, so
// the true surface is certainly behind the new origin. The bound scales with |p| (one float
// step 10^5 units away is 0.0078), so this holds near the origin and far away alike while
// staying one or two float steps: a fixed count of ULPs along n (Waechter & Binder, Ray
// Tracing Gems ch. 6) either vanishes on tilted normals (ivec3(k n) truncates) or, at the
// 4 ULPs that avoid that, lifts shadow rays by 0.03 units at 10^5, over the penumbrae of a
// unit-sized scene. A ray is never tested against the primitive it leaves (bvh.glsl, `from`);
// the offset keeps it from the neighbours it shares an edge with.
// Higham's gamma_n = n u / (1 - n u) with u = 2^-24, float's unit roundoff (pbrt-v4 6.8.1).
const float GAMMA_1 = 5.9604648e-08;
const float GAMMA_3 = 1.7881396e-07;
const float GAMMA_7 = 4.1723269e-07;

float next_float_away(float x, float dir) {
    if (dir == 0.0) return x;
    // The smallest normal float either side: devices may flush denormals to zero.
    if (x == 0.0) return dir > 0.0 ? 1.17549435e-38 : -1.17549435e-38;
    int step = (x > 0.0) == (dir > 0.0) ? 1 : -1;
    return intBitsToFloat(floatBitsToInt(x) + step);
}

vec3 offset_ray(vec3 p, vec3 p_err, vec3 n) {
    vec3 offset = dot(abs(n), p_err) * n;
    vec3 o = p + offset;
    return vec3(next_float_away(o.x, offset.x), next_float_away(o.y, offset.y),
                next_float_away(o.z, offset.z));
}

// a^2 / (a^2 + b^2) for densities a, b >= 0, written with their ratio so that a huge density
// (a nearly mirror-like metal lobe) cannot overflow its square into inf / inf.
float power_heuristic(float a, float b) {
    if (a >= b) {
        if (a <= 0.0) return 0.0;
        float r = b / a;
        return 1.0 / (1.0 + r * r);
    }
    float r = a / b;
    return r * r / (1.0 + r * r);
}

float max3(vec3 v) { return max(v.x, max(v.y, v.z)); }

// The shadow ray from the offset origin to the point `dist` along `dir` from p, stopping just
// short of it. Aiming from the ray's real origin matters: the offset grows with |p| (far from
// the origin it is a good fraction of a unit), and a ray from there that kept p's distance
// would reach the light's own surface and call it an occluder. dist FAR: a direction only.
// False when the light's point is the origin itself: nothing can lie between them.
bool shadow_ray(vec3 origin, vec3 p, LightSample ls, float time, uint from, out TraceRay r) {
    r = TraceRay(Ray(origin, ls.dir, time), FAR, from, NONE);
    if (ls.dist < FAR) {
        vec3 v = (p + ls.dir * ls.dist) - origin;
        float d = length(v);
        if (!(d > 0.0)) return false;
        r.ray.dir = v / d;
        r.t_max = d * (1.0 - 1e-4);
        r.to = ls.prim;
    }
    return true;
}

// A shadow ray whose verdict comes later: traced with the path's next ray (trace_pair), its
// light `L` (the path's throughput included) added to the path if nothing blocks it.
struct PendingShadow {
    TraceRay r;
    vec3 L;
    bool pending;
};

// Where the scene has no tree (its primitives all listed: bvh.glsl) and a vertex takes one
// light sample (FEATURE_SHADOW_PAIRS, host/render/features.cpp), its shadow ray waits and is
// traced with the path's next ray (trace_pair): the two rays then read each listed primitive
// once, in one loop. With a tree, or more light samples a vertex, shadow rays are traced at
// once: paired through a tree they cost as much, and a second place that traces costs every
// vertex its masked pass (README "Speed").
const bool PAIR_SHADOWS = (FEATURES & FEATURE_SHADOW_PAIRS) != 0u && LIGHT_SAMPLES == 1u;

struct SurfaceHit {
    vec3 p;        // position, recomputed from the primitive for precision
    vec3 p_err;    // bound on p's rounding error per axis (offset_ray)
    vec3 ng;       // unit geometric normal (triangle: counter-clockwise front; sphere: outward)
    vec3 ns;       // unit shading normal (same side as ng)
    uint material;
    uint light;    // AreaLight index or NONE
};

SurfaceHit surface_at(Ray ray, Hit hit) {
    SurfaceHit sh;
    if (!HAS_SPHERES || (HAS_TRIANGLES && hit.prim < globals.num_triangles)) {
        Triangle tri = triangle_at(hit.prim, ray.time);
        float b0 = 1.0 - hit.bary.x - hit.bary.y;
        // From p0 along the edges rather than b0 p0 + b1 p1 + b2 p2: far from the origin
        // the edges are short next to |p|, so the point is off by about one rounding of p
        // (Higham's gamma_n = n u / (1 - n u), u = 2^-24: the edges, products and sums).
        // `precise`: the bound below holds for this order of operations, not a reassociated one.
        precise vec3 e1 = tri.p1 - tri.p0;
        precise vec3 e2 = tri.p2 - tri.p0;
        precise vec3 along = hit.bary.x * e1 + hit.bary.y * e2;
        precise vec3 p = tri.p0 + along;
        sh.p = p;
        sh.p_err = GAMMA_1 * abs(sh.p) + GAMMA_3 * (abs(hit.bary.x * e1) + abs(hit.bary.y * e2));
        sh.ng = normalize(cross(e1, e2));
        sh.ns = sh.ng;
        bool flipped = false;
        if (HAS_SHADING_NORMALS) {
            TriangleNormals tn = normals_at(hit.prim);
            vec3 n = b0 * tn.n0.xyz + hit.bary.x * tn.n1.xyz + hit.bary.y * tn.n2.xyz;
            if (HAS_MOTION && tri.motion != NONE)
                n = transform_normal(pose(tri.motion, ray.time), n);
            if (dot(n, n) > 0.0) sh.ns = normalize(n);
            flipped = dot(sh.ns, sh.ng) < 0.0;
            if (flipped) sh.ns = -sh.ns;
        }
        if (HAS_NORMAL_MAPS) {
            // The normal map perturbs the file's own normal (before the turn to ng's side
            // above), in the frame of the file's or the generated tangents. A perturbed normal
            // below the geometric surface is dropped: it would face away from the side it shades.
            TextureSlot slot = texture_slot(tri.material, SLOT_NORMAL);
            if (slot.texture != NONE) {
                vec4 tangent = tangent_at(hit.prim, hit.bary);
                if (HAS_MOTION && tri.motion != NONE)
                    tangent.xyz = transform_vector(pose(tri.motion, ray.time), tangent.xyz);
                vec3 texel = sample_slot(slot, interpolate_attribute(hit.prim, ATTRIBUTE_UV,
                                                                     hit.bary), false).rgb;
                float scale = uintBitsToFloat(
                    DRT_TEXEL(material_texels, MATERIAL_TEXELS, tri.material, 3u).z);
                vec3 n = flipped ? -sh.ns : sh.ns;
                vec3 mapped = mapped_normal(n, tangent, texel, scale);
                if (flipped) mapped = -mapped;
                if (dot(mapped, sh.ng) > 0.0) sh.ns = mapped;
            }
        }
        sh.material = tri.material;
        sh.light = tri.light;
    } else {
        Sphere s = sphere_at(hit.prim - globals.num_triangles, ray.time);
        vec3 p = ray.origin + hit.t * ray.dir;
        sh.ng = s.radius > 0.0 ? normalize(p - s.center) : -ray.dir;
        sh.p = s.center + s.radius * sh.ng;
        // The center, plus the radius along a normalised direction (a few roundings of r, and
        // normalize() may be off by a few ULPs on a device: gamma_7, with room).
        sh.p_err = GAMMA_1 * abs(sh.p) + GAMMA_7 * (abs(s.center) + s.radius);
        sh.ns = sh.ng;
        sh.material = s.material;
        sh.light = s.light;
    }
    return sh;
}

// Direct light at a vertex whose lobe is diffuse, fuzzy metal or rough glass: LIGHT_SAMPLES
// area-light samples, one environment sample (when the environment emits) and every punctual
// light, each with a shadow ray. Diffuse and metal sample their directions with weight =
// albedo, so f cos = albedo * pdf_b for the lobe's own density pdf_b: cos / pi for
// diffuse, fuzz_pdf about the mirror direction for metal (materials.glsl); rough glass says
// its own (glass_pdf: either side of the surface, by reflection or refraction). n is the shading
// normal and ng the geometric normal, both facing the viewer. With n light samples, MIS weighs
// the light strategy by n * pdf (Veach 9.2.4). Directions are judged against the shading
// normal alone, as Mitsuba 3 does (no geometric test; a metal direction below it is absorbed
// as fuzz() absorbs it); a shadow ray leaves from the side of the surface it goes to. Where
// diffuse bounces are guided (guiding.glsl), the BSDF strategy's density is the mixture's,
// `guide`, while f cos stays albedo cos / pi. Returns the light found, before the path's
// throughput; with PAIR_SHADOWS the (only) sample's shadow ray is not traced here but left in
// `later`, its light likewise before the throughput, which the caller applies to both.
vec3 direct_light(vec3 p, vec3 p_err, vec3 n, vec3 ng, vec3 albedo, bool metal, vec3 mirror,
                  bool glass, GlassLobe g, float roughness, GuideCones guide, float time,
                  uint from, inout Sampler s, inout uint rays, inout PendingShadow later) {
    vec3 result = vec3(0.0);
    vec3 above = offset_ray(p, p_err, ng);
    vec3 below = offset_ray(p, p_err, -ng);
    // LIGHT_SAMPLES area-light samples, the environment's sample, then every punctual light,
    // through one loop with one shadow ray call site, tested at the bottom (bindings.glsl,
    // "Loops on lavapipe"). --light-samples 0 turns the environment's off too (BSDF only).
    uint area = HAS_AREA_LIGHTS && globals.num_lights > 0u ? LIGHT_SAMPLES : 0u;
    uint lit = area + (HAS_ENV_LIGHT && LIGHT_SAMPLES > 0u ? 1u : 0u); // MIS'd samples
    uint count = lit + (HAS_PUNCTUAL_LIGHTS ? globals.num_punctual : 0u);
    if (count > 0u) {
        uint k = 0u;
        do {
            LightSample ls;
            if (k < area) ls = sample_area_light(p, time, s);
            else if (k < lit) ls = sample_environment(n, s);
            else ls = sample_punctual(k - lit, p, time);
            float cos_s = dot(n, ls.dir);
            vec3 f_cos;     // toward the light
            float bsdf_pdf; // of the lobe's own sampling, toward the light
            bool side;      // whether the lobe scatters to the light's side of the surface
            if (HAS_GLASS && HAS_ROUGH_SPECULAR && glass) {
                // Rough glass reaches both sides, by reflection or refraction (materials.glsl).
                bsdf_pdf = glass_pdf(g, roughness, n, ls.dir, f_cos);
                side = true;
            } else {
                bsdf_pdf = HAS_ROUGH_SPECULAR && metal ? fuzz_pdf(ls.dir, mirror, roughness)
                                                       : max(cos_s, 0.0) / PI;
                f_cos = albedo * bsdf_pdf;
                if (HAS_GUIDING && !metal) bsdf_pdf = guided_pdf(guide, n, ls.dir);
                side = cos_s > 0.0;
            }
            float weight = 1.0; // punctual: a delta light, no MIS
            if (k < area)
                weight = power_heuristic(float(LIGHT_SAMPLES) * ls.pdf, bsdf_pdf) /
                         (float(LIGHT_SAMPLES) * ls.pdf);
            else if (k < lit) // path_vertex's miss takes the complementary weight
                weight = power_heuristic(ls.pdf, bsdf_pdf) / ls.pdf;
            bool usable = k < area ? ls.pdf > 0.0
                          : k < lit ? ls.pdf > 0.0 && max3(ls.radiance) > 0.0
                                    : max3(ls.radiance) > 0.0;
            if (usable && side && bsdf_pdf > 0.0) {
                rays++;
                vec3 L = f_cos * ls.radiance * weight;
                TraceRay r;
                if (!shadow_ray(dot(ng, ls.dir) > 0.0 ? above : below, p, ls, time, from, r)) {
                    result += L;
                } else if (PAIR_SHADOWS) {
                    later = PendingShadow(r, L, true);
                } else if (!occluded(r)) {
                    result += L;
                }
            }
        } while (++k < count);
    }
    return result;
}

// A path being traced: the ray to follow next and what the path has gathered so far.
struct Path {
    Ray ray;
    vec3 L;         // radiance gathered so far
    vec3 beta;      // throughput from the camera to the ray's origin
    float prev_pdf; // solid-angle pdf of the non-specular direction that led here
    vec3 prev_p;    // where the ray left from (the MIS of an emitter it hits)
    vec3 prev_n;    // the shading normal there (the MIS of a uniform environment it reaches)
    uint from;      // the primitive the ray leaves (NONE: the camera)
    float eta_scale; // the product of (eta_t/eta_i)^2 over the refractions so far (roulette)
    uint depth;     // scattering events so far
    bool specular;  // the previous vertex was the camera or a specular lobe: no MIS
    PendingShadow shadow; // the last vertex's light sample, traced with `ray`
    bool ending;    // no next vertex: only `shadow` is left to trace
    bool alive;     // false once the path has ended; L is then its radiance
};

Path begin_path(Ray ray) {
    PendingShadow none = PendingShadow(TraceRay(ray, 0.0, NONE, NONE), vec3(0.0), false);
    return Path(ray, vec3(0.0), vec3(1.0), 0.0, ray.origin, vec3(0.0), NONE, 1.0, 0u, true, none,
                false, true);
}

// One vertex of the path: the ray's nearest hit, what it emits, next-event estimation there,
// then the next direction (or the end of the path). `rays` counts every ray traced (shadow
// rays included). A kernel calls this in its loop until the path ends, so that on lavapipe a
// lane whose path has ended can start its next sample at once (render.comp) instead of waiting,
// masked, for the longest path of its subgroup.
void path_vertex(inout Path path, inout Sampler s, inout uint rays) {
    Ray ray = path.ray;
    Hit hit;
    bool follow = !path.ending;
    if (follow) rays++;
    // The previous vertex's shadow ray, where it waited (PAIR_SHADOWS), and this vertex's ray.
    bool blocked;
    trace_pair(PAIR_SHADOWS && path.shadow.pending, path.shadow.r, follow,
               TraceRay(ray, FAR, path.from, NONE), blocked, hit);
    if (PAIR_SHADOWS && path.shadow.pending && !blocked) path.L += path.shadow.L;
    path.shadow.pending = false;
    if (!follow) {
        path.alive = false;
        return;
    }
    if (hit.prim == NONE) {
        if (HAS_ENV_LIGHT) {
            // The environment, weighed against the sample direct_light() would have taken
            // (environment_pdf at the previous vertex's normal). The two weights sum to 1
            // wherever both densities are positive; where only one is (a metal's fuzz lobe
            // misses part of the cosine lobe, a black pixel of a map), that strategy alone
            // counts with weight 1, so the sum stays unbiased (Veach 9.2).
            vec3 Le = env_radiance(ray.dir);
            if (!path.specular && LIGHT_SAMPLES > 0u)
                Le *= power_heuristic(path.prev_pdf, environment_pdf(path.prev_n, ray.dir));
            path.L += path.beta * Le;
        } else {
            path.L += path.beta * globals.background.rgb;
        }
        path.alive = false;
        return;
    }
    SurfaceHit sh = surface_at(ray, hit);
    Material m = material_at(sh.material);
    // Textures apply to triangles (drt's spheres have no texture coordinates).
    if (HAS_TEXTURES && (!HAS_SPHERES || hit.prim < globals.num_triangles))
        apply_textures(m, sh.material, attributes_at(hit.prim, hit.bary));
    bool front = dot(ray.dir, sh.ng) < 0.0;
    vec3 ng = front ? sh.ng : -sh.ng; // facing the incoming ray
    vec3 ns = front ? sh.ns : -sh.ns; // on ng's side: glass's inside and outside
    // Diffuse and metal: the shading normal turned to face the incoming ray (docs/conventions.md).
    // It differs from ns only where the ray passes between the shading and the geometric
    // tangent planes (grazing, near the silhouette of a smooth mesh).
    vec3 nv = dot(sh.ns, ray.dir) < 0.0 ? sh.ns : -sh.ns;

    if (HAS_AREA_LIGHTS && sh.light != NONE &&
        (front || (m.flags & MATERIAL_DOUBLE_SIDED) != 0u)) {
        float w = 1.0;
        if (!path.specular && LIGHT_SAMPLES > 0u)
            w = power_heuristic(path.prev_pdf,
                                float(LIGHT_SAMPLES) * area_light_pdf(sh.light, hit.prim,
                                                                      path.prev_p, sh.p, ray.time));
        path.L += path.beta * m.emission.rgb * w;
    }
    if (EMISSION_ONLY || path.depth >= globals.max_bounces) {
        path.alive = false;
        return;
    }

    // The lobe's number, drawn only where there is a choice to make (materials.glsl).
    BsdfNumbers u;
    u.lobe = HAS_METAL || HAS_GLASS ? next_1d(s) : 0.0;
    uint lobe = choose_lobe(m, u.lobe);
    bool glass = HAS_GLASS && lobe == LOBE_GLASS;
    bool metal = HAS_METAL && lobe == LOBE_METAL;
    vec3 mirror = reflect(ray.dir, nv);
    // The targets' cones, for next-event estimation's MIS and for the bounce alike.
    GuideCones guide = no_guide();
    if (HAS_GUIDING && !glass && !metal) guide = guide_cones(sh.p, nv);
    // Glass's reflection and refraction at the shading normal on the incoming side.
    GlassLobe g = GlassLobe(0.0, vec3(0.0), vec3(0.0), vec3(0.0), 1.0);
    if (glass) g = glass_lobe(m, ray.dir, ns, front);
    bool rough_glass = HAS_GLASS && HAS_ROUGH_SPECULAR && glass && m.roughness > 0.0;
    // Next-event estimation wherever the lobe has a density: diffuse, rough metal and rough
    // glass (a point light is reached by nothing else). A perfect mirror and smooth glass are
    // followed along their sampled direction only. One call site for every lobe
    // (bindings.glsl, "Loops on lavapipe").
    vec3 n_lobe = rough_glass ? ns : nv;
    if ((!glass && (!metal || m.roughness > 0.0)) || rough_glass) {
        path.L += path.beta * direct_light(sh.p, sh.p_err, n_lobe, ng, m.base_color.rgb, metal,
                                           mirror, rough_glass, g, m.roughness, guide,
                                           ray.time, hit.prim, s, rays, path.shadow);
        path.shadow.L *= path.beta;
    }
    // The direction's numbers, after next-event estimation's, for whichever lobe.
    u.dir = next_2d(s);
    u.ball = HAS_ROUGH_SPECULAR ? next_1d(s) : 0.0;
    vec3 dir = vec3(0.0);
    vec3 weight = vec3(0.0);
    bool scattered;
    if (glass) {
        float unscale;
        scattered = scatter_glass(g, m.roughness, ns, u, dir, weight, unscale);
        path.eta_scale *= unscale;
        path.specular = !rough_glass;
        vec3 f_cos;
        if (rough_glass) path.prev_pdf = glass_pdf(g, m.roughness, ns, dir, f_cos);
    } else if (metal) {
        scattered = scatter_metal(m, ray.dir, nv, u, dir, weight);
        path.specular = m.roughness <= 0.0;
        path.prev_pdf = !HAS_ROUGH_SPECULAR || path.specular ? 0.0
                                                              : fuzz_pdf(dir, mirror, m.roughness);
    } else {
        dir = guided_bounce(guide, nv, u.dir);
        float cos_o = dot(dir, nv);
        scattered = cos_o > 0.0;
        weight = m.base_color.rgb;
        path.prev_pdf = cos_o / PI;
        if (HAS_GUIDING) {
            // f cos / pdf with the mixture's pdf; a guided direction below the surface ends
            // the path (f = 0 there).
            path.prev_pdf = guided_pdf(guide, nv, dir);
            scattered = scattered && path.prev_pdf > 0.0;
            weight = scattered ? m.base_color.rgb * (cos_o / PI) / path.prev_pdf : vec3(0.0);
        }
        path.specular = false;
    }
    path.beta *= weight;
    path.depth++;
    // Roulette judges the throughput without the radiance scaling of refraction, as Mitsuba 3
    // and pbrt-v3 (etaScale) do: inside glass the scaled throughput is (1/1.5)^2 = 0.44 of the
    // energy the path carries, and culling on it would kill paths that leave the glass again at
    // full strength, then divide the survivors into fireflies (tools/race, checker).
    if (path.depth >= ROULETTE_DEPTH) {
        float q = min(max3(path.beta) * path.eta_scale, 0.95);
        scattered = scattered && next_1d(s) < q;
        path.beta /= q;
    }
    if (!scattered || !(max3(path.beta) > 0.0)) {
        // A light sample still waiting is traced by the next call, alone.
        path.ending = path.shadow.pending;
        path.alive = path.ending;
        return;
    }
    path.prev_p = sh.p;
    path.prev_n = n_lobe;
    path.from = hit.prim;
    // Leave on the side the new direction goes: transmission crosses the surface.
    path.ray.origin = offset_ray(sh.p, sh.p_err, dot(dir, ng) > 0.0 ? ng : -ng);
    path.ray.dir = dir;
}

// Radiance arriving along `ray`: one path, traced to its end.
vec3 radiance(Ray ray, inout Sampler s, inout uint rays) {
    Path path = begin_path(ray);
    do {
        path_vertex(path, s, rays);
    } while (path.alive);
    return path.L;
}

#endif
