// lights.glsl — next-event estimation. Area lights (emissive triangles and spheres) are picked
// in proportion to power and sampled for soft shadows: triangles uniformly by area (the course
// notes' r = c + xi1 a + xi2 b, on a triangle: pbrt-v3 13.6.5), the two triangles of a quad
// together by one map of the unit square (quad_barycentrics), spheres by the solid angle they
// subtend (pbrt-v3 14.2.2). Punctual lights (KHR_lights_punctual) give hard shadows.
// All pdfs are per unit solid angle at the shading point and include the pick probability.
#ifndef DRT_LIGHTS_GLSL
#define DRT_LIGHTS_GLSL

#include "bindings.glsl"
#include "intersect.glsl"
#include "motion.glsl"
#include "sampling.glsl"
#include "textures.glsl"

struct LightSample {
    vec3 dir;       // from the shading point towards the light, unit
    float dist;     // to the sampled point (FAR for directional lights)
    vec3 radiance;  // emitted radiance (area) or irradiance-at-unit-cosine (punctual)
    float pdf;      // solid-angle pdf including the pick; 0 marks a delta (punctual) light
    uint prim;      // the emitting primitive (BVH primitive id), NONE for punctual lights
};

// Index of the light whose cdf interval holds u (binary search over AreaLight.cdf), tested at
// the bottom (bindings.glsl, "Loops on lavapipe"): a top-tested search runs its body, a texel
// fetch, once more, masked, after every lane has found its light.
uint pick_light(float u) {
    uint lo = 0u;
    uint hi = globals.num_lights - 1u;
    if (lo < hi) do {
        uint mid = (lo + hi) / 2u;
        if (u < light_at(mid).cdf) hi = mid;
        else lo = mid + 1u;
    } while (lo < hi);
    return lo;
}

// Solid-angle pdf (without the pick) of reaching point q with normal nq on the emitter from p.
float triangle_pdf(Triangle tri, vec3 p, vec3 q) {
    vec3 c = cross(tri.p1 - tri.p0, tri.p2 - tri.p0);
    float area = 0.5 * length(c);
    vec3 w = q - p;
    float d2 = dot(w, w);
    float cos_l = abs(dot(normalize(c), w)) / sqrt(d2);
    return cos_l > 0.0 && area > 0.0 ? d2 / (cos_l * area) : 0.0;
}

float sphere_pdf(Sphere sp, vec3 p, vec3 q) {
    vec3 pc = sp.center - p;
    float dc2 = dot(pc, pc);
    float r2 = sp.radius * sp.radius;
    if (dc2 > r2) return 1.0 / (2.0 * PI * one_minus_cos_cone(r2 / dc2));
    vec3 w = q - p;
    float d2 = dot(w, w);
    float cos_l = abs(dot(normalize(q - sp.center), w)) / sqrt(d2);
    return cos_l > 0.0 ? d2 / (cos_l * 4.0 * PI * r2) : 0.0;
}

// The probability that a light sample lands on a given primitive of `light`: its pick, halved
// for a quad, which places half its samples in each triangle (quad_barycentrics).
float primitive_pick(AreaLight light) {
    return HAS_QUAD_LIGHTS && light.kind == LIGHT_QUAD ? 0.5 * light.pick_probability
                                                       : light.pick_probability;
}

// pdf that next-event estimation would have chosen point q of primitive `prim` from p.
float area_light_pdf(uint light, uint prim, vec3 p, vec3 q, float time) {
    float pick = primitive_pick(light_at(light));
    if (!HAS_SPHERE_LIGHTS || prim < globals.num_triangles)
        return pick * triangle_pdf(triangle_at(prim, time), p, q);
    return pick * sphere_pdf(sphere_at(prim - globals.num_triangles, time), p, q);
}

// Where u of the unit square lands on a quad light: its lower-left half (x + y <= 1) on the
// first triangle, the upper-right half on the second, each by the affine map that sends (0, 0)
// to the triangle's corner (its vertex off the shared edge) and (1, 0), (0, 1) to the next two
// vertices. The second triangle takes 1 - u, so the two maps agree on the diagonal, where both
// give the shared edge: the map is continuous, and affine across the whole square when the
// quad is a parallelogram, so the square's strata become the quad's. The first triangle's
// edge from corner + 1 to corner + 2 is the second's from its corner + 2 to corner + 1 (they
// are wound alike), which is what makes the two ends meet. Returns the barycentrics (weights
// of p1 and p2) on triangle `prim`, which it sets.
vec2 quad_barycentrics(AreaLight light, vec2 u, out uint prim) {
    bool second = u.x + u.y > 1.0;
    prim = second ? light.partner : light.prim;
    uint corner = second ? (light.corners >> 2u) & 3u : light.corners & 3u;
    vec2 xy = second ? 1.0 - u : u;
    float w = max(0.0, 1.0 - xy.x - xy.y); // the corner's weight
    // Weights (w, x, y) on the vertices (corner, corner + 1, corner + 2), as (p1's, p2's).
    return corner == 0u ? xy : corner == 1u ? vec2(w, xy.x) : vec2(xy.y, w);
}

LightSample sample_area_light(vec3 p, float time, inout Sampler s) {
    LightSample ls;
    ls.pdf = 0.0;
    ls.radiance = vec3(0.0);
    ls.dir = vec3(0.0, 0.0, 1.0);
    ls.dist = 0.0;
    ls.prim = NONE;
    // One 2D sample picks the light with u.x and places the point with (u.x rescaled within the
    // light's cdf interval, u.y), as Mitsuba's mesh emitters reuse theirs: the 2D strata of a
    // light made of several triangles (a quad of two) then survive the pick, where a separate
    // 1D pick would hand each triangle a random subset of them.
    vec2 u = next_2d(s);
    uint li = pick_light(u.x);
    AreaLight light = light_at(li);
    if (light.pick_probability <= 0.0) return ls;
    float lo = li > 0u ? light_at(li - 1u).cdf : 0.0;
    u.x = clamp((u.x - lo) / (light.cdf - lo), 0.0, ONE_MINUS_EPSILON);
    ls.prim = light.kind != LIGHT_SPHERE ? light.prim : globals.num_triangles + light.prim;
    if (!HAS_SPHERE_LIGHTS || light.kind != LIGHT_SPHERE) {
        vec2 b = HAS_QUAD_LIGHTS && light.kind == LIGHT_QUAD
                     ? quad_barycentrics(light, u, ls.prim)
                     : uniform_triangle(u);
        Triangle tri = triangle_at(ls.prim, time);
        vec3 q = (1.0 - b.x - b.y) * tri.p0 + b.x * tri.p1 + b.y * tri.p2;
        vec3 c = cross(tri.p1 - tri.p0, tri.p2 - tri.p0);
        vec3 w = q - p;
        float d = length(w);
        if (d <= 0.0) return ls;
        ls.dir = w / d;
        ls.dist = d;
        Material m = material_at(tri.material);
        // A triangle emits from its counter-clockwise front unless double-sided.
        bool front = dot(c, ls.dir) < 0.0;
        if (!front && (m.flags & MATERIAL_DOUBLE_SIDED) == 0u) return ls;
        ls.radiance = m.emission.rgb;
        // A textured emitter: picked and placed by its factor alone, its texture (and alpha
        // coverage) evaluated at the point placed (textures.glsl, emissive_texture_at).
        if (HAS_TEXTURES) ls.radiance *= emissive_texture_at(tri.material, ls.prim, b);
        if (HAS_ALPHA) ls.radiance *= emitter_coverage(tri.material, ls.prim, b);
        ls.pdf = primitive_pick(light) * triangle_pdf(tri, p, q);
    } else {
        Sphere sp = sphere_at(light.prim, time);
        Material m = material_at(sp.material);
        vec3 pc = sp.center - p;
        float dc2 = dot(pc, pc);
        float r2 = sp.radius * sp.radius;
        if (dc2 > r2) {
            // Outside: uniform in the cone of directions that see the sphere.
            float dc = sqrt(dc2);
            float sin2_max = r2 / dc2;
            float cos_max = sqrt(max(0.0, 1.0 - sin2_max));
            ls.dir = uniform_cone(pc / dc, cos_max, u);
            float cos_t = dot(ls.dir, pc / dc);
            // Nearer root of the ray-sphere quadratic; the tangent point at the cone's rim.
            ls.dist = dc * cos_t - sqrt(max(0.0, r2 - dc2 * (1.0 - cos_t * cos_t)));
            ls.radiance = m.emission.rgb;
            if (HAS_ALPHA) ls.radiance *= sphere_coverage(sp.material);
            ls.pdf = light.pick_probability / (2.0 * PI * one_minus_cos_cone(sin2_max));
        } else {
            // Inside: uniform by area; the inside is the back face.
            if ((m.flags & MATERIAL_DOUBLE_SIDED) == 0u) return ls;
            vec3 q = sp.center + sp.radius * uniform_sphere(u);
            vec3 w = q - p;
            float d = length(w);
            if (d <= 0.0) return ls;
            ls.dir = w / d;
            ls.dist = d;
            ls.radiance = m.emission.rgb;
            if (HAS_ALPHA) ls.radiance *= sphere_coverage(sp.material);
            ls.pdf = light.pick_probability * sphere_pdf(sp, p, q);
        }
    }
    return ls;
}

// Punctual light i seen from p: radiance holds the irradiance on a surface facing the light
// (I / d^2 for point and spot, with the spot's smooth cone falloff from the KHR_lights_punctual
// specification; E for directional lights).
LightSample sample_punctual(uint i, vec3 p, float time) {
    PunctualLight l = punctual_at(i);
    LightSample ls;
    ls.prim = NONE;
    if (HAS_MOTION && l.motion != NONE) {
        Affine m = pose(l.motion, time);
        l.position = transform_point(m, l.position);
        l.direction = normalize(transform_vector(m, l.direction));
    }
    ls.pdf = 0.0;
    if (l.kind == PUNCTUAL_DIRECTIONAL) {
        ls.dir = -l.direction;
        ls.dist = FAR;
        ls.radiance = l.intensity;
        return ls;
    }
    vec3 w = l.position - p;
    float d2 = dot(w, w);
    ls.dist = sqrt(d2);
    ls.dir = w / max(ls.dist, 1e-30);
    ls.radiance = d2 > 0.0 ? l.intensity / d2 : vec3(0.0);
    if (l.kind == PUNCTUAL_SPOT) {
        float scale = 1.0 / max(0.001, l.cos_inner - l.cos_outer);
        float a = clamp((dot(l.direction, -ls.dir) - l.cos_outer) * scale, 0.0, 1.0);
        ls.radiance *= a * a;
    }
    return ls;
}

#endif
