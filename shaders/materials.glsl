// materials.glsl — how a surface scatters (docs/conventions.md, "Materials"):
//  - diffuse: Lambertian, cosine-weighted sampling (pdf cos/pi, weight = albedo);
//  - metal: mirror reflection about the shading normal made fuzzy by roughness, direction =
//    normalize(R + roughness * random point in the unit ball) (Shirley, "Ray Tracing in One
//    Weekend" 9.6; the course notes' fuzzy reflection); below the surface it is absorbed,
//    "the surface" being the shading normal's plane (as in Mitsuba 3, which has no geometric
//    test: tools/crosscheck's smooth-shaded mirror matches it only so);
//  - glass: exact dielectric Fresnel (pbrt-v3 8.2.1), reflection untinted, refraction tinted
//    by the albedo and scaled by (eta_i/eta_t)^2 for radiance (pbrt-v3 8.2.3), total internal
//    reflection, and the same roughness perturbation.
// A material mixes them stochastically: glass with probability `transmission`, else metal
// with probability `metallic`, else diffuse. Each lobe's weight is its own albedo, so the mix
// probabilities cancel and the estimator stays unbiased.
#ifndef DRT_MATERIALS_GLSL
#define DRT_MATERIALS_GLSL

#include "bindings.glsl"
#include "sampling.glsl"

// Unpolarised Fresnel reflectance of a dielectric interface, n_i on the incident side, n_t
// beyond; cos_i > 0. Returns 1 for total internal reflection; cos_t receives the refracted
// cosine.
float fresnel_dielectric(float cos_i, float n_i, float n_t, out float cos_t) {
    float eta = n_i / n_t;
    float sin2_t = eta * eta * max(0.0, 1.0 - cos_i * cos_i);
    cos_t = 0.0;
    if (sin2_t >= 1.0) return 1.0;
    cos_t = sqrt(1.0 - sin2_t);
    float rs = (n_i * cos_i - n_t * cos_t) / (n_i * cos_i + n_t * cos_t);
    float rp = (n_t * cos_i - n_i * cos_t) / (n_t * cos_i + n_i * cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

const uint LOBE_DIFFUSE = 0u;
const uint LOBE_METAL = 1u;
const uint LOBE_GLASS = 2u;

// The lobe for the sample u in [0, 1), and u rescaled to [0, 1) within the lobe's interval:
// uniform again and independent of the choice, so the glass lobe reuses it for its own
// reflect-or-refract decision (as Mitsuba's BSDFs reuse their sample) instead of drawing
// another dimension.
uint choose_lobe(Material m, inout float u) {
    if (HAS_GLASS) {
        if (u < m.transmission) {
            u = min(u / m.transmission, ONE_MINUS_EPSILON);
            return LOBE_GLASS;
        }
        u = min((u - m.transmission) / max(1.0 - m.transmission, 1e-8), ONE_MINUS_EPSILON);
    }
    if (HAS_METAL && u < m.metallic) {
        u = min(u / m.metallic, ONE_MINUS_EPSILON);
        return LOBE_METAL;
    }
    return LOBE_DIFFUSE;
}

// The numbers of one scattering event, drawn once whatever the lobe (integrate.glsl): on
// lavapipe both sides of every branch run, so numbers drawn inside each lobe's code would be
// paid for by every lane, once per lobe.
struct BsdfNumbers {
    float lobe; // choose_lobe's, rescaled within the chosen lobe: glass's Fresnel choice
    vec2 dir;   // the direction: the cosine lobe's disk point, or fuzz's direction in the ball
    float ball; // fuzz's radius in the ball
};

// Fuzzy specular direction: normalize(r + roughness * ball); returns false when the
// perturbation leaves the hemisphere about `side` it must stay in.
bool fuzz(vec3 r, float roughness, vec3 side, BsdfNumbers u, out vec3 dir) {
    dir = r;
    if (HAS_ROUGH_SPECULAR && roughness > 0.0)
        dir = normalize(r + roughness * uniform_ball(u.dir, u.ball));
    return dot(dir, side) > 0.0;
}

// Solid-angle density of fuzz()'s direction d = normalize(r + roughness * ball), r unit:
// the point x is uniform in the ball B(r, roughness) of volume V = 4/3 pi roughness^3, and the
// directions through a solid angle dw collect the ball's volume along that ray, the integral of
// t^2 dt over the chord [t0, t1] where the ray from the origin crosses B, so
// pdf(d) = (t1^3 - t0^3) / (3 V) = (t1^3 - t0^3) / (4 pi roughness^3).
// The chord solves |t d - r|^2 = roughness^2: t = b -+ sqrt(disc), b = d . r,
// disc = roughness^2 - |d x r|^2 (not b^2 - 1 + roughness^2, which cancels for small lobes);
// t0 is clamped at 0 when the origin lies in the ball (roughness >= 1). Directions fuzz()
// absorbs keep this density: absorption is the estimator's zero, not a renormalised pdf.
float fuzz_pdf(vec3 d, vec3 r, float roughness) {
    vec3 c = cross(d, r);
    float disc = roughness * roughness - dot(c, c);
    float b = dot(d, r);
    if (disc <= 0.0) return 0.0;
    float h = sqrt(disc);
    float t1 = b + h;
    float t0 = max(b - h, 0.0);
    if (t1 <= 0.0) return 0.0;
    // t1^3 - t0^3 = (t1 - t0)(t1^2 + t1 t0 + t0^2), without the cancellation.
    return (t1 - t0) * (t1 * t1 + t1 * t0 + t0 * t0) /
           (4.0 * PI * roughness * roughness * roughness);
}

// Metal: wo is the incoming ray direction, ns the shading normal facing it.
bool scatter_metal(Material m, vec3 wo, vec3 ns, BsdfNumbers u, out vec3 dir, out vec3 weight) {
    weight = m.base_color.rgb;
    return fuzz(reflect(wo, ns), m.roughness, ns, u, dir);
}

// The glass lobe at a vertex, for the incoming direction wo and the shading normal ns facing
// it: `entering` says the ray arrives from outside (the geometric normal's side). Reflection
// about ns with Fresnel's probability f, untinted; else refraction along t, weighted by the
// tint times (eta_i/eta_t)^2; `unscale` undoes that factor for Russian roulette (integrate.glsl).
struct GlassLobe {
    float f;
    vec3 r;
    vec3 t;
    vec3 tint;
    float unscale;
};

GlassLobe glass_lobe(Material m, vec3 wo, vec3 ns, bool entering) {
    float n_i = entering ? 1.0 : m.ior;
    float n_t = entering ? m.ior : 1.0;
    float cos_i = clamp(-dot(wo, ns), 0.0, 1.0);
    float cos_t;
    GlassLobe g;
    g.f = fresnel_dielectric(cos_i, n_i, n_t, cos_t);
    float eta = n_i / n_t;
    g.r = reflect(wo, ns);
    g.t = normalize(eta * wo + (eta * cos_i - cos_t) * ns);
    g.tint = m.base_color.rgb * (eta * eta);
    g.unscale = 1.0 / (eta * eta);
    return g;
}

// Glass: reflection with the Fresnel probability, else refraction; one fuzz() for both (one
// copy of its code), kept on the side of ns it goes to.
bool scatter_glass(GlassLobe g, float roughness, vec3 ns, BsdfNumbers u, out vec3 dir,
                   out vec3 weight, out float unscale) {
    bool reflected = u.lobe < g.f;
    weight = reflected ? vec3(1.0) : g.tint;
    unscale = reflected ? 1.0 : g.unscale;
    return fuzz(reflected ? g.r : g.t, roughness, reflected ? ns : -ns, u, dir);
}

// Rough glass toward direction d, for next-event estimation: scatter_glass() reaches a
// direction above ns by reflection alone (density f fuzz_pdf about r, weight 1) and one below
// by refraction alone ((1 - f) fuzz_pdf about t, weight tint), so f cos there is that
// density times the weight, and the density is that branch's (what each branch's samples
// are weighed by; a branch's absorbed directions contribute nothing either way). 0 below
// under total internal reflection (f = 1).
float glass_pdf(GlassLobe g, float roughness, vec3 ns, vec3 d, out vec3 f_cos) {
    bool above = dot(d, ns) > 0.0;
    float pdf = above ? g.f * fuzz_pdf(d, g.r, roughness)
                      : (1.0 - g.f) * fuzz_pdf(d, g.t, roughness);
    f_cos = above ? vec3(pdf) : g.tint * pdf;
    return pdf;
}

#endif
