// animation.cpp — poses a Rig at a time t: samples each channel (clamped to its key range;
// LINEAR lerp / quaternion slerp, STEP holds the earlier key, CUBICSPLINE approximated as
// LINEAR on its keyframe values), composes local T * R * S and walks parents to world matrices.
#include "scene/animation.h"

#include "scene/scene.h"

#include <algorithm>
#include <cmath>

namespace drt {

glm::quat slerp_shortest(glm::quat a, glm::quat b, float u) {
    float d = glm::dot(a, b);
    // q and -q are the same rotation; flipping one takes the shorter of the two arcs.
    if (d < 0.0f) {
        b = -b;
        d = -d;
    }
    glm::quat q;
    if (d > 0.9995f) {
        // Nearly parallel: sin(theta) ~ 0, so lerp (then normalize) is exact enough and stable.
        q = a * (1.0f - u) + b * u;
    } else {
        float theta = std::acos(std::min(d, 1.0f));
        float s = std::sin(theta);
        q = a * (std::sin((1.0f - u) * theta) / s) + b * (std::sin(u * theta) / s);
    }
    return glm::normalize(q);
}

glm::vec4 sample_channel(const Channel& c, float t) {
    const size_t n = std::min(c.times.size(), c.values.size());
    if (n == 0) return glm::vec4(0.0f);
    if (n == 1 || !(t > c.times.front())) return c.values.front(); // also catches NaN t
    if (t >= c.times[n - 1]) return c.values[n - 1];
    // First key strictly after t: keys k and k + 1 bracket t, times[k] <= t < times[k + 1].
    size_t k1 = size_t(std::upper_bound(c.times.begin(), c.times.begin() + n, t) - c.times.begin());
    size_t k = k1 - 1;
    if (c.interpolation == Interpolation::Step) return c.values[k];
    float span = c.times[k1] - c.times[k];
    float u = span > 0.0f ? (t - c.times[k]) / span : 0.0f;
    if (c.path == ChannelPath::Rotation) {
        const glm::vec4& a = c.values[k];
        const glm::vec4& b = c.values[k1];
        glm::quat q =
            slerp_shortest(glm::quat(a.w, a.x, a.y, a.z), glm::quat(b.w, b.x, b.y, b.z), u);
        return glm::vec4(q.x, q.y, q.z, q.w);
    }
    return glm::mix(c.values[k], c.values[k1], u);
}

std::vector<glm::mat4> pose_local(const Rig& rig, float t) {
    std::vector<NodeRest> posed = rig.rest;
    for (const Channel& c : rig.channels) {
        if (c.node >= posed.size()) continue;
        glm::vec4 v = sample_channel(c, t);
        NodeRest& n = posed[c.node];
        switch (c.path) {
        case ChannelPath::Translation:
            n.translation = glm::vec3(v);
            break;
        case ChannelPath::Scale:
            n.scale = glm::vec3(v);
            break;
        case ChannelPath::Rotation: {
            glm::quat q(v.w, v.x, v.y, v.z);
            float len = glm::length(q);
            // A zero keyframe quaternion has no rotation to offer; keep the rest rotation.
            if (len > 0.0f && std::isfinite(len)) n.rotation = q / len;
            break;
        }
        }
    }
    std::vector<glm::mat4> local(posed.size());
    for (size_t i = 0; i < posed.size(); ++i) {
        const NodeRest& n = posed[i];
        if (n.has_matrix) {
            local[i] = n.matrix;
            continue;
        }
        glm::mat4 m = glm::mat4_cast(n.rotation);
        m[0] *= n.scale.x;
        m[1] *= n.scale.y;
        m[2] *= n.scale.z;
        m[3] = glm::vec4(n.translation, 1.0f);
        local[i] = m;
    }
    return local;
}

std::vector<glm::mat4> pose_nodes(const Rig& rig, float t) {
    std::vector<glm::mat4> world = pose_local(rig, t);
    const size_t n = world.size();
    std::vector<uint8_t> done(n, 0);
    std::vector<size_t> chain;
    // Iterative (no recursion): deep hierarchies must not overflow the stack. Each node walks up
    // to its first finished ancestor, then the chain is finished top-down.
    for (size_t i = 0; i < n; ++i) {
        chain.clear();
        size_t j = i;
        while (!done[j]) {
            chain.push_back(j);
            if (chain.size() > n) throw Error("node hierarchy has a loop");
            int32_t p = j < rig.parent.size() ? rig.parent[j] : -1;
            if (p < 0 || size_t(p) >= n) break;
            j = size_t(p);
        }
        for (size_t k = chain.size(); k-- > 0;) {
            size_t c = chain[k];
            int32_t p = c < rig.parent.size() ? rig.parent[c] : -1;
            if (p >= 0 && size_t(p) < n) world[c] = world[size_t(p)] * world[c];
            done[c] = 1;
        }
    }
    return world;
}

glm::vec2 animation_time_range(const Rig& rig) {
    glm::vec2 r(1e30f, -1e30f);
    for (const Channel& c : rig.channels) {
        if (c.times.empty()) continue;
        r.x = std::min(r.x, c.times.front());
        r.y = std::max(r.y, c.times.back());
    }
    return r;
}

} // namespace drt
