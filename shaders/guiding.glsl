// guiding.glsl — diffuse bounces guided toward the spheres that focus light: perfect mirrors
// and smooth glass, which host/render/guiding.cpp picks as the targets. The light such a
// sphere reflects or refracts onto a diffuse surface (a caustic) arrives only along the
// directions that hit the sphere. Next-event estimation cannot aim at it (a specular chain
// has no density towards the light), so only the bounce finds it, and the cosine lobe sends
// few rays into a small sphere's cone: those few carry the caustic, hence its noise.
//
// The bounce is drawn from a mixture instead (one-sample MIS, Veach 1997 9.2.4): with
// probability GUIDE_FRACTION uniform in the cone that one target subtends (Shirley et al.
// 1996, "Monte Carlo techniques for direct lighting calculations": the cone of a sphere),
// picked uniformly among the targets worth guiding toward from here, otherwise cosine-weighted.
// The path weighs the direction by the mixture's density, in the bounce and in the MIS of
// next-event estimation alike, so the estimator is unbiased whichever spheres are targets:
// the choice only moves the noise.
#ifndef DRT_GUIDING_GLSL
#define DRT_GUIDING_GLSL

#include "bindings.glsl"
#include "motion.glsl"
#include "sampling.glsl"

const bool HAS_GUIDING = GUIDE_TARGETS > 0u;
// Share of a guided vertex's bounces that aim at a target. tools/race's Cornell box (its
// mirror sphere's caustic): at 0.3 the error fell to 0.55 of unguided, at 0.1 to 0.64, while a
// scene whose caustic is faint lost 1.6x at 0.3 and 1.0x at 0.1 (README "Guided bounces").
const float GUIDE_FRACTION = 0.1;
// A target whose cone is narrower than this (1 - cos of its half-angle, about 0.8 degrees) is
// not guided toward: its caustic is faint, and float rounding at the rim of so thin a cone
// would judge a fair share of its own samples outside it (a density that no longer matches).
const float GUIDE_MIN_ONE_MINUS_COS = 1e-4;

// The targets as seen from one point: each one's cone (xyz its axis, w the cos of its
// half-angle) and the uniform density in it, 0 where this point does not guide towards it.
struct GuideCones {
    vec4 cone[GUIDE_TARGETS_MAX];
    vec4 pdf;
    uint count; // targets with pdf > 0
};

GuideCones no_guide() {
    GuideCones g;
    for (uint i = 0u; i < GUIDE_TARGETS_MAX; ++i) g.cone[i] = vec4(0.0, 0.0, 1.0, 1.0);
    g.pdf = vec4(0.0);
    g.count = 0u;
    return g;
}

// The cones from p, whose shading normal is n, at `time` (a target may move). A target is
// left out where p is inside it or where its whole cone is below p's tangent plane.
GuideCones guide_cones(vec3 p, vec3 n, float time) {
    GuideCones g = no_guide();
    for (uint i = 0u; i < GUIDE_TARGETS; ++i) {
        Sphere sp = sphere_at(globals.guide_spheres[i], time);
        vec3 pc = sp.center - p;
        float dc2 = dot(pc, pc);
        float r2 = sp.radius * sp.radius;
        if (!(dc2 > r2)) continue;
        float dc = sqrt(dc2);
        float sin2_max = r2 / dc2;
        float one_minus_cos = one_minus_cos_cone(sin2_max);
        vec3 axis = pc / dc;
        // Below the plane when the axis is more than 90 degrees + the half-angle from n.
        if (one_minus_cos < GUIDE_MIN_ONE_MINUS_COS || dot(axis, n) <= -sqrt(sin2_max))
            continue;
        g.cone[i] = vec4(axis, 1.0 - one_minus_cos);
        g.pdf[i] = 1.0 / (2.0 * PI * one_minus_cos);
        g.count++;
    }
    return g;
}

// A direction from the mixture about the shading normal n for the 2D number u (the first
// number picks the strategy and is stretched back to [0, 1) for it, so each keeps its strata).
vec3 guided_bounce(GuideCones g, vec3 n, vec2 u) {
    if (g.count == 0u) return cosine_hemisphere(n, u);
    if (u.x < GUIDE_FRACTION) {
        float x = u.x / GUIDE_FRACTION * float(g.count);
        uint pick = min(uint(x), g.count - 1u);
        x = min(x - float(pick), ONE_MINUS_EPSILON);
        vec4 cone = g.cone[0];
        uint seen = 0u;
        for (uint i = 0u; i < GUIDE_TARGETS; ++i) {
            if (g.pdf[i] > 0.0) {
                if (seen == pick) cone = g.cone[i];
                seen++;
            }
        }
        return uniform_cone(cone.xyz, cone.w, vec2(x, u.y));
    }
    u.x = min((u.x - GUIDE_FRACTION) / (1.0 - GUIDE_FRACTION), ONE_MINUS_EPSILON);
    return cosine_hemisphere(n, u);
}

// The mixture's solid-angle density of dir: cos / pi where no target is guided toward.
float guided_pdf(GuideCones g, vec3 n, vec3 dir) {
    float cosine = max(dot(dir, n), 0.0) / PI;
    if (g.count == 0u) return cosine;
    float cones = 0.0;
    for (uint i = 0u; i < GUIDE_TARGETS; ++i)
        if (g.pdf[i] > 0.0 && dot(dir, g.cone[i].xyz) >= g.cone[i].w) cones += g.pdf[i];
    return (1.0 - GUIDE_FRACTION) * cosine + GUIDE_FRACTION / float(g.count) * cones;
}

#endif
