// motion.glsl — moving geometry at a ray's time (motion blur, Cook et al. 1984). A moving
// node's primitives are stored as posed at shutter_open; its MotionTrack gives the pose at
// other times relative to that one, as affine matrices at key times, interpolated linearly in
// between (host/scene/animation.cpp picks the keys). Every access to a primitive's position
// goes through triangle_at / sphere_at, so intersection, shading and light sampling all see
// the scene at the same time. Without FEATURE_MOTION all of this compiles away.
#ifndef DRT_MOTION_GLSL
#define DRT_MOTION_GLSL

#include "bindings.glsl"

struct Affine {
    vec4 row0;
    vec4 row1;
    vec4 row2;
};

// The track's pose at `time` (clamped to its keys): binary search, then a linear blend.
Affine motion_at(uint track, float time) {
    MotionTrack tr = track_at(track);
    uint lo = tr.first;
    uint hi = tr.first + tr.count - 1u;
    if (time <= key_time(lo)) {
        MotionKey k = key_at(lo);
        return Affine(k.row0, k.row1, k.row2);
    }
    if (time >= key_time(hi)) {
        MotionKey k = key_at(hi);
        return Affine(k.row0, k.row1, k.row2);
    }
    while (hi - lo > 1u) { // invariant: key[lo].time <= time < key[hi].time
        uint mid = (lo + hi) / 2u;
        if (key_time(mid) <= time) lo = mid;
        else hi = mid;
    }
    MotionKey a = key_at(lo);
    MotionKey b = key_at(hi);
    float u = (time - a.time) / (b.time - a.time);
    return Affine(mix(a.row0, b.row0, u), mix(a.row1, b.row1, u), mix(a.row2, b.row2, u));
}

vec3 transform_point(Affine m, vec3 p) {
    vec4 q = vec4(p, 1.0);
    return vec3(dot(m.row0, q), dot(m.row1, q), dot(m.row2, q));
}

vec3 transform_vector(Affine m, vec3 v) {
    return vec3(dot(m.row0.xyz, v), dot(m.row1.xyz, v), dot(m.row2.xyz, v));
}

// Normals transform by the inverse transpose; the cofactor matrix is that up to a positive
// factor for orientation-preserving motion, and normals are renormalised anyway.
vec3 transform_normal(Affine m, vec3 n) {
    vec3 c0 = vec3(m.row0.x, m.row1.x, m.row2.x);
    vec3 c1 = vec3(m.row0.y, m.row1.y, m.row2.y);
    vec3 c2 = vec3(m.row0.z, m.row1.z, m.row2.z);
    mat3 cof = mat3(cross(c1, c2), cross(c2, c0), cross(c0, c1));
    return cof * n;
}

Triangle triangle_at(uint prim, float time) {
    Triangle tri = stored_triangle(prim);
    if (HAS_MOTION && tri.motion != NONE) {
        Affine m = motion_at(tri.motion, time);
        tri.p0 = transform_point(m, tri.p0);
        tri.p1 = transform_point(m, tri.p1);
        tri.p2 = transform_point(m, tri.p2);
    }
    return tri;
}

Sphere sphere_at(uint index, float time) {
    Sphere s = stored_sphere(index);
    if (HAS_MOTION && s.motion != NONE) {
        Affine m = motion_at(s.motion, time);
        s.center = transform_point(m, s.center);
        // Uniform scale (the loader insists): the cube root of the determinant's size.
        float det = dot(m.row0.xyz, cross(m.row1.xyz, m.row2.xyz));
        s.radius *= pow(abs(det), 1.0 / 3.0);
    }
    return s;
}

#endif
