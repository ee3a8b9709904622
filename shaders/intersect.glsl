// intersect.glsl — ray-primitive intersection.
//  - Triangles: the watertight test of Woop, Benthin & Wald ("Watertight Ray/Triangle
//    Intersection", JCGT 2013). Edge functions are `precise` so no FMA contraction breaks the
//    exact sign symmetry of a shared edge: a closed mesh is never missed from inside.
//  - Spheres: the numerically careful quadratic of Haines et al., "Precision Improvements for
//    Ray/Sphere Intersection" (Ray Tracing Gems, ch. 7).
#ifndef DRT_INTERSECT_GLSL
#define DRT_INTERSECT_GLSL

// Two sentinels, kept apart although equal: a distance beyond any scene (an unbounded ray's
// t_max, a directional light's distance) and the entry t that intersect_box returns for a miss.
const float FAR = 1e30;
const float BOX_MISSED = 1e30;

struct Ray {
    vec3 origin;
    vec3 dir; // unit length
    float time;
};

// Per-ray constants of the watertight test: the axis permutation and the shear.
struct RayShear {
    int kx, ky, kz;
    vec3 s; // (Sx, Sy, Sz)
};

RayShear make_shear(vec3 d) {
    RayShear r;
    vec3 a = abs(d);
    r.kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
    r.kx = (r.kz + 1) % 3;
    r.ky = (r.kx + 1) % 3;
    if (d[r.kz] < 0.0) {
        int t = r.kx;
        r.kx = r.ky;
        r.ky = t;
    }
    r.s = vec3(d[r.kx] / d[r.kz], d[r.ky] / d[r.kz], 1.0 / d[r.kz]);
    return r;
}

// Hit in (t_min, t_max): returns t and the barycentrics (b1, b2) of p1 and p2.
bool intersect_triangle(vec3 org, RayShear sh, vec3 p0, vec3 p1, vec3 p2, float t_min,
                        float t_max, out float t, out vec2 bary) {
    vec3 a = p0 - org;
    vec3 b = p1 - org;
    vec3 c = p2 - org;
    precise float ax = a[sh.kx] - sh.s.x * a[sh.kz];
    precise float ay = a[sh.ky] - sh.s.y * a[sh.kz];
    precise float bx = b[sh.kx] - sh.s.x * b[sh.kz];
    precise float by = b[sh.ky] - sh.s.y * b[sh.kz];
    precise float cx = c[sh.kx] - sh.s.x * c[sh.kz];
    precise float cy = c[sh.ky] - sh.s.y * c[sh.kz];
    precise float u = cx * by - cy * bx;
    precise float v = ax * cy - ay * cx;
    precise float w = bx * ay - by * ax;
    t = 0.0;
    bary = vec2(0.0);
    if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return false;
    float det = u + v + w;
    if (det == 0.0) return false;
    float az = sh.s.z * a[sh.kz];
    float bz = sh.s.z * b[sh.kz];
    float cz = sh.s.z * c[sh.kz];
    float inv_det = 1.0 / det;
    t = (u * az + v * bz + w * cz) * inv_det;
    if (!(t > t_min && t < t_max)) return false;
    bary = vec2(v, w) * inv_det;
    return true;
}

// Nearest hit of the sphere in (t_min, t_max); the ray direction is unit length. far_only: only
// the far root counts (a ray leaving the sphere's surface inwards).
bool intersect_sphere(vec3 org, vec3 dir, vec3 centre, float radius, float t_min, float t_max,
                      bool far_only, out float t) {
    t = 0.0;
    vec3 f = org - centre;
    float b = -dot(f, dir);
    vec3 l = f + b * dir; // the ray's closest approach to the centre, relative to it
    float disc = radius * radius - dot(l, l);
    if (disc < 0.0) return false;
    float c = dot(f, f) - radius * radius;
    float q = b + (b >= 0.0 ? 1.0 : -1.0) * sqrt(disc);
    float t0 = q != 0.0 ? c / q : 0.0;
    float t1 = q;
    if (t0 > t1) {
        float tmp = t0;
        t0 = t1;
        t1 = tmp;
    }
    if (!far_only && t0 > t_min && t0 < t_max) {
        t = t0;
        return true;
    }
    if (t1 > t_min && t1 < t_max) {
        t = t1;
        return true;
    }
    return false;
}

// Slab test (Kay & Kajiya) made conservative: t_far grows by 1 + 2 gamma(3) (Ize, "Robust BVH
// Ray Traversal", JCGT 2013) so that rounding never culls a box whose contents the watertight
// triangle test would hit, e.g. a ray through the shared edge of two leaves' triangles.
// inv_dir has no zero-division NaNs (see safe_inverse). Returns the entry t, or BOX_MISSED.
// The interval must be open at its far end: a ray that leaves exactly through a face (t_far
// 0) has nothing of the box ahead of it. That is every ray leaving a flat surface in a plane
// x, y or z = 0, such as a floor at y = 0: its origin is not moved (the rounding bound of a
// coordinate 0 is 0, integrate.glsl offset_ray), so it lies on the face of every flat box of
// the floor around it, and a closed interval would walk it down the floor's subtree to its
// own leaf. Equality elsewhere is a box entered exactly at t_max, whose contents cannot be
// nearer than t_max either.
// Written with selects rather than min/max: no operand can be NaN here, but the compiler cannot
// know, and lavapipe's NaN-correct float min/max cost a compare and a blend each on top.
float intersect_box(vec3 org, vec3 inv_dir, vec3 lo, vec3 hi, float t_max) {
    vec3 t0 = (lo - org) * inv_dir;
    vec3 t1 = (hi - org) * inv_dir;
    bvec3 lt = lessThan(t0, t1);
    vec3 tn = mix(t1, t0, lt);
    vec3 tf = mix(t0, t1, lt);
    float t_near = tn.x > tn.y ? tn.x : tn.y;
    t_near = t_near > tn.z ? t_near : tn.z;
    t_near = max(t_near, 0.0);
    float t_far = tf.x < tf.y ? tf.x : tf.y;
    t_far = (t_far < tf.z ? t_far : tf.z) * 1.0000004;
    t_far = t_far < t_max ? t_far : t_max;
    return t_near < t_far ? t_near : BOX_MISSED;
}

// 1/d with zero components replaced by a huge finite value of the right sign, so that
// 0 * inf never makes a NaN in the slab test.
vec3 safe_inverse(vec3 d) {
    const float tiny = 1e-30;
    return vec3(1.0) / vec3(abs(d.x) > tiny ? d.x : (d.x >= 0.0 ? tiny : -tiny),
                            abs(d.y) > tiny ? d.y : (d.y >= 0.0 ? tiny : -tiny),
                            abs(d.z) > tiny ? d.z : (d.z >= 0.0 ? tiny : -tiny));
}

#endif
