// animation.cpp — poses a Rig at a time t: samples each channel (clamped to its key range;
// LINEAR lerp / quaternion slerp, STEP holds the earlier key, CUBICSPLINE the cubic Hermite
// spline of its values and tangents), composes local T * R * S and walks parents to world
// matrices.
#include "scene/animation.h"

#include "scene/limits.h"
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
    if (c.interpolation == Interpolation::CubicSpline && c.in_tangents.size() >= n &&
        c.out_tangents.size() >= n) {
        // glTF 2.0, Appendix C "Interpolation", cubic spline: the Hermite basis in u, the
        // tangents (per second) scaled by the interval's length. A rotation is the same
        // polynomial in each component, then normalised, with no shorter-arc flip: the
        // spline's own signs are the path.
        const float u2 = u * u, u3 = u2 * u;
        glm::vec4 v = (2.0f * u3 - 3.0f * u2 + 1.0f) * c.values[k] +
                      span * (u3 - 2.0f * u2 + u) * c.out_tangents[k] +
                      (-2.0f * u3 + 3.0f * u2) * c.values[k1] +
                      span * (u3 - u2) * c.in_tangents[k1];
        if (c.path == ChannelPath::Rotation) {
            const float len = glm::length(v);
            // A spline through zero has no rotation there; apply_channel keeps the rest one.
            if (len > 0.0f && std::isfinite(len)) v /= len;
        }
        return v;
    }
    if (c.path == ChannelPath::Rotation) {
        const glm::vec4& a = c.values[k];
        const glm::vec4& b = c.values[k1];
        glm::quat q =
            slerp_shortest(glm::quat(a.w, a.x, a.y, a.z), glm::quat(b.w, b.x, b.y, b.z), u);
        return glm::vec4(q.x, q.y, q.z, q.w);
    }
    return glm::mix(c.values[k], c.values[k1], u);
}

namespace {

// Channel c's value at time t, applied to the node's transform.
void apply_channel(const Channel& c, float t, NodeRest& n) {
    glm::vec4 v = sample_channel(c, t);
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

glm::mat4 local_matrix(const NodeRest& n) {
    if (n.has_matrix) return n.matrix;
    glm::mat4 m = glm::mat4_cast(n.rotation);
    m[0] *= n.scale.x;
    m[1] *= n.scale.y;
    m[2] *= n.scale.z;
    m[3] = glm::vec4(n.translation, 1.0f);
    return m;
}

} // namespace

std::vector<glm::mat4> pose_local(const Rig& rig, float t) {
    std::vector<NodeRest> posed = rig.rest;
    for (const Channel& c : rig.channels)
        if (c.node < posed.size()) apply_channel(c, t, posed[c.node]);
    std::vector<glm::mat4> local(posed.size());
    for (size_t i = 0; i < posed.size(); ++i)
        local[i] = local_matrix(posed[i]);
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

namespace drt {

MovingSet moving_set(const Rig& rig, const std::vector<uint32_t>& targets) {
    const size_t n = rig.rest.size();
    auto parent_of = [&](size_t i) -> int32_t {
        int32_t p = i < rig.parent.size() ? rig.parent[i] : -1;
        return p >= 0 && size_t(p) < n ? p : -1;
    };
    // moves[i]: 1 when node i or an ancestor is animated, 0 when not, 2 not yet known. Each
    // node is settled once, walking up to the first settled ancestor (the hierarchy is a forest,
    // validate_nodes; a loop is refused as pose_nodes refuses it).
    std::vector<uint8_t> moves(n, 2);
    for (const Channel& c : rig.channels)
        if (c.node < n) moves[c.node] = 1;
    std::vector<size_t> chain;
    for (size_t i = 0; i < n; ++i) {
        chain.clear();
        size_t j = i;
        uint8_t known = 0;
        while (moves[j] == 2) {
            chain.push_back(j);
            if (chain.size() > n) throw Error("node hierarchy has a loop");
            const int32_t p = parent_of(j);
            if (p < 0) break;
            j = size_t(p);
        }
        if (moves[j] != 2) known = moves[j];
        for (size_t c : chain)
            moves[c] = known;
    }
    // Each moving target with the ancestors up to the last that moves, parents first.
    MovingSet set;
    std::vector<int32_t> slot(n, -1);
    for (uint32_t target : targets) {
        if (target >= n || moves[target] != 1) continue;
        chain.clear();
        for (int32_t j = int32_t(target); j >= 0 && moves[size_t(j)] == 1 && slot[size_t(j)] < 0;
             j = parent_of(size_t(j)))
            chain.push_back(size_t(j));
        for (size_t k = chain.size(); k-- > 0;) {
            const size_t node = chain[k];
            const int32_t p = parent_of(node);
            slot[node] = int32_t(set.nodes.size());
            set.nodes.push_back(uint32_t(node));
            set.parent.push_back(p >= 0 ? slot[size_t(p)] : -1);
        }
        set.targets.push_back(uint32_t(slot[target]));
    }
    set.channels.resize(set.nodes.size());
    for (size_t c = 0; c < rig.channels.size(); ++c) {
        const uint32_t node = rig.channels[c].node;
        if (node < n && slot[node] >= 0) set.channels[size_t(slot[node])].push_back(uint32_t(c));
    }
    return set;
}

void pose_moving(const Rig& rig, const MovingSet& set, const std::vector<glm::mat4>& fixed, float t,
                 std::vector<glm::mat4>& world) {
    world.resize(set.nodes.size());
    for (size_t k = 0; k < set.nodes.size(); ++k) {
        const uint32_t node = set.nodes[k];
        NodeRest posed = rig.rest[node];
        for (uint32_t c : set.channels[k])
            apply_channel(rig.channels[c], t, posed);
        const glm::mat4 local = local_matrix(posed);
        // As pose_nodes composes them: parent's world matrix times the local one, roots alone.
        const int32_t p = node < rig.parent.size() ? rig.parent[node] : -1;
        if (set.parent[k] >= 0)
            world[k] = world[size_t(set.parent[k])] * local;
        else if (p >= 0 && size_t(p) < fixed.size())
            world[k] = fixed[size_t(p)] * local;
        else
            world[k] = local;
    }
}

namespace {

// Angle in degrees between the rotation parts of two affine matrices (scale removed).
float turn_degrees(const glm::mat4& a, const glm::mat4& b) {
    glm::mat3 ra(a), rb(b);
    for (int c = 0; c < 3; ++c) {
        float la = glm::length(ra[c]), lb = glm::length(rb[c]);
        if (!(la > 0.0f) || !(lb > 0.0f)) return 0.0f;
        ra[c] /= la;
        rb[c] /= lb;
    }
    glm::mat3 r = glm::transpose(ra) * rb;
    float cos_angle = std::clamp((r[0][0] + r[1][1] + r[2][2] - 1.0f) * 0.5f, -1.0f, 1.0f);
    return glm::degrees(std::acos(cos_angle));
}

// Whether the path from a through m to b (a target's world matrices at two sample times and
// halfway between them) strays from the linear interpolation of a and b, which the device
// draws, by more than MOTION_MAX_SAGITTA: the origin by that fraction of `reach` (how far the
// target travels over the shutter), an axis by that fraction of its length. An arc of at most
// MOTION_MAX_STEP_DEGREES strays by 4e-5 of its radius, so rotations split on their angle
// alone; this catches paths that bend (a spline) or change speed (an eased one, which a
// linear interpolation in time misplaces though its points lie on one line). The floor of a
// few float steps of the values keeps rounding from splitting a straight path forever.
bool strays(const glm::mat4& a, const glm::mat4& m, const glm::mat4& b, float reach) {
    for (int c = 0; c < 4; ++c) {
        const glm::vec3 pm(m[c]);
        const float off = glm::length(pm - 0.5f * (glm::vec3(a[c]) + glm::vec3(b[c])));
        const float scale = c == 3 ? reach : glm::length(pm);
        if (off > MOTION_MAX_SAGITTA * scale + 1e-6f * (glm::length(pm) + scale)) return true;
    }
    return false;
}

} // namespace

std::vector<float> motion_sample_times(const Rig& rig, const MovingSet& set,
                                       const std::vector<glm::mat4>& fixed, float open, float close,
                                       std::vector<std::vector<glm::mat4>>& poses) {
    std::vector<float> times = {open, close};
    for (const std::vector<uint32_t>& channels : set.channels) {
        for (uint32_t ci : channels) {
            const Channel& c = rig.channels[ci];
            for (size_t k = 0; k < c.times.size(); ++k) {
                const float key = c.times[k];
                if (key > open && key < close) times.push_back(key);
                if (c.interpolation == Interpolation::Step && key > open && key <= close)
                    times.push_back(std::nextafter(key, -INFINITY));
                // A spline may come back to where it began within one interval, where the
                // midpoint test below sees no bend: its quarters start the search.
                if (c.interpolation == Interpolation::CubicSpline && k + 1 < c.times.size())
                    for (int q = 1; q < 4; ++q) {
                        const float t = key + 0.25f * float(q) * (c.times[k + 1] - key);
                        if (t > open && t < close) times.push_back(t);
                    }
            }
        }
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    const size_t targets = set.targets.size();
    auto keys_fit = [&](size_t n) { return uint64_t(n) * targets <= limits::kMaxMotionKeys; };
    if (!keys_fit(times.size()))
        throw Error("motion blur needs " + std::to_string(uint64_t(times.size()) * targets) +
                    " keys (" + std::to_string(targets) + " moving nodes x " +
                    std::to_string(times.size()) + " sample times), over drt's limit of " +
                    std::to_string(limits::kMaxMotionKeys) + " (" +
                    std::to_string(limits::kMaxMotionKeyBytes >> 20) + " MiB of keys)");
    std::vector<glm::mat4> world;
    auto pose = [&](float t) {
        pose_moving(rig, set, fixed, t, world);
        std::vector<glm::mat4> out(targets);
        for (size_t k = 0; k < targets; ++k)
            out[k] = world[set.targets[k]];
        return out;
    };
    poses.clear();
    for (float t : times)
        poses.push_back(pose(t));

    // Split intervals where a target turns too far or strays, until none does or the budget is
    // spent. An interval that passed stays passed (its ends do not change, and `reach` only
    // grows), so each pass tests only the halves of the last one's splits.
    std::vector<uint8_t> settled(times.size() - 1, 0);
    bool split = true;
    while (split && times.size() < limits::kMaxMotionSamples) {
        split = false;
        // How far each target's origin gets from where it starts, over the samples so far.
        std::vector<float> reach(targets, 0.0f);
        for (const std::vector<glm::mat4>& p : poses)
            for (size_t n = 0; n < targets; ++n)
                reach[n] = std::max(reach[n], glm::length(glm::vec3(p[n][3] - poses[0][n][3])));
        std::vector<float> nt = {times[0]};
        std::vector<std::vector<glm::mat4>> np = {poses[0]};
        std::vector<uint8_t> ns;
        for (size_t i = 0; i + 1 < times.size(); ++i) {
            float mid = 0.5f * (times[i] + times[i + 1]);
            bool wide = mid > times[i] && mid < times[i + 1];
            const size_t total = nt.size() + (times.size() - i);
            bool halved = false;
            if (!settled[i] && wide && total < limits::kMaxMotionSamples &&
                keys_fit(total + 1)) {
                float worst = 0.0f;
                for (size_t n = 0; n < targets; ++n)
                    worst = std::max(worst, turn_degrees(poses[i][n], poses[i + 1][n]));
                std::vector<glm::mat4> at_mid = pose(mid);
                bool stray = false;
                for (size_t n = 0; n < targets && !stray; ++n)
                    stray = strays(poses[i][n], at_mid[n], poses[i + 1][n], reach[n]);
                if (worst > MOTION_MAX_STEP_DEGREES || stray) {
                    nt.push_back(mid);
                    np.push_back(std::move(at_mid));
                    ns.push_back(0);
                    split = halved = true;
                }
            }
            nt.push_back(times[i + 1]);
            np.push_back(poses[i + 1]);
            ns.push_back(halved ? 0 : 1);
        }
        times = std::move(nt);
        poses = std::move(np);
        settled = std::move(ns);
    }
    return times;
}

} // namespace drt
