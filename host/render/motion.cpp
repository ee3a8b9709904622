// motion.cpp — motion blur's data (Cook et al. 1984): each moving node's track of relative
// poses (host/scene/animation.cpp chooses the keys) packed as matrix rows for
// shaders/motion.glsl, which interpolates them linearly at a ray's time, and the bounds of
// moving primitives over the shutter, which the BVH is built from.
#include "render/motion.h"

#include <cmath>

namespace drt {

MotionTable pack_motion(const Scene& scene) {
    MotionTable table;
    const bool shutter_open = scene.camera.shutter_close > scene.camera.shutter_open;
    if (!shutter_open) return table;
    for (const MotionTrack& t : scene.motions) {
        table.tracks.push_back({static_cast<uint32_t>(table.keys.size()),
                                static_cast<uint32_t>(t.times.size()), 0, 0});
        for (size_t k = 0; k < t.times.size(); ++k) {
            const glm::mat4& m = t.relative[k];
            gpu::MotionKey key{};
            key.row0 = glm::vec4(m[0][0], m[1][0], m[2][0], m[3][0]);
            key.row1 = glm::vec4(m[0][1], m[1][1], m[2][1], m[3][1]);
            key.row2 = glm::vec4(m[0][2], m[1][2], m[2][2], m[3][2]);
            key.time = t.times[k];
            table.keys.push_back(key);
        }
    }
    return table;
}

Aabb moving_points_bounds(const MotionTrack& track, const glm::vec3* p, int count) {
    Aabb box;
    for (const glm::mat4& m : track.relative)
        for (int i = 0; i < count; ++i) box.grow(glm::vec3(m * glm::vec4(p[i], 1.0f)));
    return box;
}

Aabb moving_sphere_bounds(const MotionTrack& track, const glm::vec3& center, float radius) {
    Aabb box;
    // The radius grows at most by the matrix's largest singular value, which its Frobenius
    // norm bounds (loosely, by sqrt(3) for a uniform scale: safe, and only moving spheres).
    for (const glm::mat4& m : track.relative) {
        glm::mat3 a(m);
        float scale =
            std::sqrt(glm::dot(a[0], a[0]) + glm::dot(a[1], a[1]) + glm::dot(a[2], a[2]));
        glm::vec3 c(m * glm::vec4(center, 1.0f));
        box.grow(c - glm::vec3(radius * scale));
        box.grow(c + glm::vec3(radius * scale));
    }
    return box;
}

} // namespace drt
