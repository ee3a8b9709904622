// motion.glsl — moving geometry at a ray's time (motion blur, Cook et al. 1984). A moving
// node's primitives are stored as posed at shutter_open; its MotionTrack gives the pose at
// other times relative to that one, as affine matrices at key times, interpolated linearly in
// between (host/scene/animation.cpp picks the keys). Every access to a primitive's position
// goes through triangle_at / sphere_at, so intersection, shading and light sampling all see
// the scene at the same time. Without FEATURE_MOTION all of this compiles away.
//
// A path keeps the poses of up to MOTION_POSES_MAX tracks at its time (pose_tracks, when its
// camera ray is made): on lavapipe every triangle and sphere test runs the motion code, masked,
// whether or not its primitive moves, and a binary search with its key fetches per test made
// each ray of a scene with one moving sphere 2.3 times slower (tools/race, motion). With the
// poses held, a test picks one with a few selects. Scenes with more tracks search per access.
#ifndef DRT_MOTION_GLSL
#define DRT_MOTION_GLSL

#include "bindings.glsl"

struct Affine {
    vec4 row0;
    vec4 row1;
    vec4 row2;
};

// Tracks whose poses a path holds: all of them (host/render/bindings.cpp), or 0 when the scene
// has more than MOTION_POSES_MAX.
layout(constant_id = SPEC_MOTION_POSES) const uint MOTION_POSES = 0u;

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
    // Invariant: key[lo].time <= time < key[hi].time. Tested at the bottom (bindings.glsl,
    // "Loops on lavapipe").
    if (hi - lo > 1u) do {
        uint mid = (lo + hi) / 2u;
        if (key_time(mid) <= time) lo = mid;
        else hi = mid;
    } while (hi - lo > 1u);
    MotionKey a = key_at(lo);
    MotionKey b = key_at(hi);
    float u = (time - a.time) / (b.time - a.time);
    return Affine(mix(a.row0, b.row0, u), mix(a.row1, b.row1, u), mix(a.row2, b.row2, u));
}

// The poses of tracks 0 .. MOTION_POSES - 1 at the current path's time, and the cube root of
// each one's determinant (a moving sphere's radius scale: uniform scale, as the loader insists).
Affine path_pose[MOTION_POSES_MAX];
float path_scale[MOTION_POSES_MAX];

float scale_of(Affine m) { return pow(abs(dot(m.row0.xyz, cross(m.row1.xyz, m.row2.xyz))), 1.0 / 3.0); }

// Called once a path, with its time, before anything of it is traced.
void pose_tracks(float time) {
    if (!HAS_MOTION || MOTION_POSES == 0u) return;
    // Constant indices only: the poses stay in registers (a dynamically indexed array is memory).
    path_pose[0] = motion_at(0u, time);
    path_scale[0] = scale_of(path_pose[0]);
    if (MOTION_POSES > 1u) {
        path_pose[1] = motion_at(1u, time);
        path_scale[1] = scale_of(path_pose[1]);
    }
    if (MOTION_POSES > 2u) {
        path_pose[2] = motion_at(2u, time);
        path_scale[2] = scale_of(path_pose[2]);
    }
    if (MOTION_POSES > 3u) {
        path_pose[3] = motion_at(3u, time);
        path_scale[3] = scale_of(path_pose[3]);
    }
}

// The pose of `track` at `time`, the current path's.
Affine pose(uint track, float time) {
    if (MOTION_POSES == 0u) return motion_at(track, time);
    Affine m = path_pose[0];
    if (MOTION_POSES > 1u && track == 1u) m = path_pose[1];
    if (MOTION_POSES > 2u && track == 2u) m = path_pose[2];
    if (MOTION_POSES > 3u && track == 3u) m = path_pose[3];
    return m;
}

float pose_scale(uint track, float time) {
    if (MOTION_POSES == 0u) return scale_of(motion_at(track, time));
    float k = path_scale[0];
    if (MOTION_POSES > 1u && track == 1u) k = path_scale[1];
    if (MOTION_POSES > 2u && track == 2u) k = path_scale[2];
    if (MOTION_POSES > 3u && track == 3u) k = path_scale[3];
    return k;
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
        Affine m = pose(tri.motion, time);
        tri.p0 = transform_point(m, tri.p0);
        tri.p1 = transform_point(m, tri.p1);
        tri.p2 = transform_point(m, tri.p2);
    }
    return tri;
}

Sphere sphere_at(uint index, float time) {
    Sphere s = stored_sphere(index);
    if (HAS_MOTION && s.motion != NONE) {
        s.center = transform_point(pose(s.motion, time), s.center);
        s.radius *= pose_scale(s.motion, time);
    }
    return s;
}

#endif
