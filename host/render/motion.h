// motion.h — the motion tracks and keys of shaders/motion.glsl, and the bounds of moving
// geometry over the shutter for the BVH.
#pragma once

#include "layout.h"
#include "render/bvh.h"
#include "scene/scene.h"

#include <vector>

namespace drt {

struct MotionTable {
    std::vector<gpu::MotionTrack> tracks; // tracks[i] is Scene::motions[i]
    std::vector<gpu::MotionKey> keys;
};

// Every track's keys, as rows of its relative matrices; empty when nothing moves while the
// shutter is open (then no primitive refers to a track and the kernel drops motion).
MotionTable pack_motion(const Scene& scene);

// The track a primitive, light or camera of Scene motion `motion` uses in the kernel: NONE
// when it is static or nothing moves (`moving` false).
inline uint32_t kernel_track(bool moving, uint32_t motion) {
    return moving && motion != STATIC ? motion : gpu::NONE;
}

// Box enclosing points `p` over their whole motion: between keys each point moves on a
// straight line (the matrices are interpolated linearly), so the keys' boxes bound it exactly.
Aabb moving_points_bounds(const MotionTrack& track, const glm::vec3* p, int count);
// Box enclosing a sphere over its whole motion.
Aabb moving_sphere_bounds(const MotionTrack& track, const glm::vec3& center, float radius);

} // namespace drt
