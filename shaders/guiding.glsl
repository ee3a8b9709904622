// guiding.glsl — diffuse bounces guided toward mirror balls, the targets that
// host/render/guiding.cpp picks. The light such a ball reflects onto a diffuse surface (a
// caustic) arrives only along the directions that hit the ball. Next-event estimation cannot
// aim at it (a specular chain has no density towards the light), so only the bounce finds it,
// and the cosine lobe sends few rays into a small ball's cone: those few carry the caustic,
// hence its noise (95 % of the Cornell box's variance, docs/race.md).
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
#include "sampling.glsl"

const bool HAS_GUIDING = GUIDE_TARGETS > 0u;
// Share of a guided vertex's bounces that aim at a target. tools/race's Cornell box, relMSE
// against Mitsuba's: 0.993 unguided, 0.545 at 0.3, 0.609 at 1/8, 0.639 at 0.1; its checker
// scene, where the mirror's caustic is a smaller part of the noise, lost at 0.3 (1.06 against
// 0.948) and gained at 1/8 (0.861) and 0.1 (0.866). A power of two keeps the strata of a
// Sobol' net in the guided part of the first number (sobol at 1/8 against 0.1: cornell 0.624
// against 0.645, checker 0.867 against 0.891; README "Guided bounces").
const float GUIDE_FRACTION = 0.125;
// A target whose cone is narrower than this (1 - cos of its half-angle, about 0.8 degrees) is
// not guided toward: its caustic is faint, and float rounding at the rim of so thin a cone
// would judge a fair share of its own samples outside it (a density that no longer matches).
const float GUIDE_MIN_ONE_MINUS_COS = 1e-4;

// The targets as seen from one point: each one's cone (xyz its axis, w the cos of its
// half-angle) and the uniform density in it, 0 where this point does not guide towards it.
// Four named cones, not an array, and each step below written once per target under a
// constant test, with no loop: on lavapipe a local array indexed in a loop is a scalar load
// or store per lane, and every loop counts towards Mesa 22's loop limit (bindings.glsl).
struct GuideCones {
    vec4 cone0, cone1, cone2, cone3; // GUIDE_TARGETS_MAX of them
    vec4 pdf;
    uint count; // targets with pdf > 0
};

GuideCones no_guide() {
    const vec4 none = vec4(0.0, 0.0, 1.0, 1.0);
    return GuideCones(none, none, none, none, vec4(0.0), 0u);
}

// Target k's cone from p, whose shading normal is n, and its density: 0 where p is inside it,
// where its whole cone is below p's tangent plane, or where the cone is too thin.
float target_cone(uint k, vec3 p, vec3 n, out vec4 cone) {
    cone = vec4(0.0, 0.0, 1.0, 1.0);
    vec4 sphere = globals.guide_spheres[k];
    vec3 pc = sphere.xyz - p;
    float dc2 = dot(pc, pc);
    float r2 = sphere.w * sphere.w;
    if (!(dc2 > r2)) return 0.0;
    float dc = sqrt(dc2);
    float sin2_max = r2 / dc2;
    float one_minus_cos = one_minus_cos_cone(sin2_max);
    vec3 axis = pc / dc;
    // Below the plane when the axis is more than 90 degrees + the half-angle from n.
    if (one_minus_cos < GUIDE_MIN_ONE_MINUS_COS || dot(axis, n) <= -sqrt(sin2_max)) return 0.0;
    cone = vec4(axis, 1.0 - one_minus_cos);
    return 1.0 / (2.0 * PI * one_minus_cos);
}

GuideCones guide_cones(vec3 p, vec3 n) {
    GuideCones g = no_guide();
    if (GUIDE_TARGETS > 0u) g.pdf.x = target_cone(0u, p, n, g.cone0);
    if (GUIDE_TARGETS > 1u) g.pdf.y = target_cone(1u, p, n, g.cone1);
    if (GUIDE_TARGETS > 2u) g.pdf.z = target_cone(2u, p, n, g.cone2);
    if (GUIDE_TARGETS > 3u) g.pdf.w = target_cone(3u, p, n, g.cone3);
    g.count = uint(g.pdf.x > 0.0) + uint(g.pdf.y > 0.0) + uint(g.pdf.z > 0.0) +
              uint(g.pdf.w > 0.0);
    return g;
}

// The pick-th target with a density, counting them in `seen`.
void take_if_picked(vec4 cone, float pdf, uint pick, inout uint seen, inout vec4 picked) {
    if (pdf > 0.0) {
        if (seen == pick) picked = cone;
        seen++;
    }
}

// A direction from the mixture about the shading normal n for the 2D number u (the first
// number picks the strategy and is stretched back to [0, 1) for it, so each keeps its strata).
// Both strategies give a point r (cos phi, sin phi) in the plane of an axis and a height z
// over it: Malley's cosine lobe about n (sampling.glsl, cosine_hemisphere), or uniform in the
// cone about the target's axis (uniform_cone). The two sides of the choice only set those
// numbers, and one sine, cosine and frame (about_axis) serve both: on lavapipe every lane runs both sides
// of a branch, and written as the two functions, the mixture cost 1.10x a scene's render
// time with the cone never chosen.
vec3 guided_bounce(GuideCones g, vec3 n, vec2 u) {
    if (g.count == 0u) return cosine_hemisphere(n, u);
    vec3 axis = n;
    float r, phi, z;
    if (u.x < GUIDE_FRACTION) {
        float x = u.x / GUIDE_FRACTION * float(g.count);
        uint pick = min(uint(x), g.count - 1u);
        x = min(x - float(pick), ONE_MINUS_EPSILON);
        vec4 cone = g.cone0;
        uint seen = 0u;
        if (GUIDE_TARGETS > 0u) take_if_picked(g.cone0, g.pdf.x, pick, seen, cone);
        if (GUIDE_TARGETS > 1u) take_if_picked(g.cone1, g.pdf.y, pick, seen, cone);
        if (GUIDE_TARGETS > 2u) take_if_picked(g.cone2, g.pdf.z, pick, seen, cone);
        if (GUIDE_TARGETS > 3u) take_if_picked(g.cone3, g.pdf.w, pick, seen, cone);
        axis = cone.xyz;
        z = (1.0 - x) + x * cone.w; // uniform in cos theta over [cos_max, 1]
        r = sqrt(max(0.0, 1.0 - z * z));
        phi = 2.0 * PI * u.y;
    } else {
        u.x = min((u.x - GUIDE_FRACTION) / (1.0 - GUIDE_FRACTION), ONE_MINUS_EPSILON);
        vec2 p = concentric_polar(u);
        r = p.x;
        phi = p.y;
        z = sqrt(max(0.0, 1.0 - r * r));
    }
    return about_axis(axis, r * vec2(cos(phi), sin(phi)), z);
}

// pdf where dir lies in the cone, else 0.
float cone_density(vec4 cone, float pdf, vec3 dir) {
    return pdf > 0.0 && dot(dir, cone.xyz) >= cone.w ? pdf : 0.0;
}

// The mixture's solid-angle density of dir: cos / pi where no target is guided toward.
float guided_pdf(GuideCones g, vec3 n, vec3 dir) {
    float cosine = max(dot(dir, n), 0.0) / PI;
    if (g.count == 0u) return cosine;
    float cones = 0.0;
    if (GUIDE_TARGETS > 0u) cones += cone_density(g.cone0, g.pdf.x, dir);
    if (GUIDE_TARGETS > 1u) cones += cone_density(g.cone1, g.pdf.y, dir);
    if (GUIDE_TARGETS > 2u) cones += cone_density(g.cone2, g.pdf.z, dir);
    if (GUIDE_TARGETS > 3u) cones += cone_density(g.cone3, g.pdf.w, dir);
    return (1.0 - GUIDE_FRACTION) * cosine + GUIDE_FRACTION / float(g.count) * cones;
}

#endif
