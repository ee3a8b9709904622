// nodes.cpp — the node hierarchy (glTF 2.0 spec 3.5): rest transforms (matrix or TRS), references
// and the forest check (no loops, one parent each), the scene's roots and the depth-first
// traversal; the animation channels (spec 3.11) read into a Rig, and the motion tracks of the
// nodes that move while the shutter is open. animation.cpp poses the Rig at a time.
#include "scene/gltf_internal.h"

#include <set>

namespace drt::gltf {

namespace {

NodeRest node_rest(const Model& m, size_t i) {
    const tinygltf::Node& n = m.nodes[i];
    auto where = [&] { return node_label(m, i); }; // built only for a message
    if (!(n.matrix.empty() || n.matrix.size() == 16) ||
        !(n.translation.empty() || n.translation.size() == 3) ||
        !(n.rotation.empty() || n.rotation.size() == 4) ||
        !(n.scale.empty() || n.scale.size() == 3))
        fail(where() + ": matrix/translation/rotation/scale has the wrong number of values");
    if (!all_finite(n.matrix) || !all_finite(n.translation) || !all_finite(n.rotation) ||
        !all_finite(n.scale))
        fail(where() + ": transform contains NaN or infinite values");
    NodeRest r;
    if (!n.matrix.empty()) {
        r.has_matrix = true;
        for (int c = 0; c < 4; ++c)
            for (int k = 0; k < 4; ++k)
                r.matrix[c][k] = float(n.matrix[size_t(c * 4 + k)]);
    }
    if (!n.translation.empty())
        r.translation = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
    if (!n.scale.empty()) r.scale = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
    if (!n.rotation.empty()) {
        glm::quat q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]),
                    float(n.rotation[2]));
        float len = glm::length(q);
        if (!(len > 0.0f) || !std::isfinite(len))
            fail(where() + ": rotation is not a unit quaternion");
        r.rotation = q / len;
    }
    return r;
}

Channel read_channel(const Model& m, size_t ai, const tinygltf::AnimationChannel& ch,
                     const std::set<int>& unknown, const std::vector<NodeRest>& rest,
                     uint64_t& keys_so_far) {
    const tinygltf::Animation& anim = m.animations[ai];
    const std::string where = label("animation", anim.name, ai);
    if (ch.sampler < 0 || size_t(ch.sampler) >= anim.samplers.size())
        fail(where + ": sampler " + std::to_string(ch.sampler) + " does not exist");
    const tinygltf::AnimationSampler& s = anim.samplers[size_t(ch.sampler)];
    Channel c;
    c.node = uint32_t(ch.target_node);
    c.path = ch.target_path == "translation" ? ChannelPath::Translation
             : ch.target_path == "rotation"  ? ChannelPath::Rotation
                                             : ChannelPath::Scale;
    if (s.interpolation == "LINEAR")
        c.interpolation = Interpolation::Linear;
    else if (s.interpolation == "STEP")
        c.interpolation = Interpolation::Step;
    else if (s.interpolation == "CUBICSPLINE")
        c.interpolation = Interpolation::CubicSpline;
    else
        fail(where + ": unknown interpolation \"" + s.interpolation + "\"");
    if (rest[c.node].has_matrix)
        fail(node_label(m, c.node) + " is animated but has a matrix (glTF requires TRS)");

    const auto& in = accessor_ref(m, s.input, unknown, where + " sampler input");
    if (in.type != TINYGLTF_TYPE_SCALAR || in.componentType != kFloat)
        fail(where + ": sampler input must be SCALAR FLOAT");
    keys_so_far += in.count;
    if (keys_so_far > limits::kMaxAnimationKeys)
        fail(where + ": the channels up to here have " + str(keys_so_far) +
             " keys in all, over drt's " + "limit of " + str(limits::kMaxAnimationKeys) +
             " (channels that share an accessor " + "count it again)");
    c.times = read_floats(m, size_t(s.input));
    // glTF 2.0 spec, animation.sampler.input: "time[0] >= 0.0, and strictly increasing".
    const std::string keys = where + " sampler " + str(size_t(ch.sampler)) + ": key time ";
    for (size_t k = 0; k < c.times.size(); ++k) {
        const float t = c.times[k];
        if (!std::isfinite(t)) fail(keys + str(k) + " is not finite");
        if (k == 0 && t < 0.0f) fail(keys + "0 is " + std::to_string(t) + ", below 0");
        if (k > 0 && !(t > c.times[k - 1]))
            fail(keys + str(k) + " (" + std::to_string(t) + " s) does not come after key " +
                 str(k - 1) + " (" + std::to_string(c.times[k - 1]) +
                 " s): times must increase strictly");
    }

    const auto& out = accessor_ref(m, s.output, unknown, where + " sampler output");
    const bool rotation = c.path == ChannelPath::Rotation;
    const bool format_ok = rotation ? out.type == TINYGLTF_TYPE_VEC4 &&
                                          (out.componentType == kFloat ||
                                           (out.normalized && out.componentType != kUInt))
                                    : out.type == TINYGLTF_TYPE_VEC3 && out.componentType == kFloat;
    if (!format_ok)
        fail(where + ": " + ch.target_path + " output must be " +
             (rotation ? "VEC4 FLOAT or normalized integers" : "VEC3 FLOAT"));
    const size_t per_key = c.interpolation == Interpolation::CubicSpline ? 3 : 1;
    if (per_key == 3 && in.count < 2)
        fail(where + ": a CUBICSPLINE sampler needs at least two keys (it has " + str(in.count) +
             ")");
    if (out.count != in.count * per_key)
        fail(where + ": sampler output has " + str(out.count) + " values for " + str(in.count) +
             " keys");
    std::vector<float> v = read_floats(m, size_t(s.output));
    const size_t n = rotation ? 4 : 3;
    // Element j of key k: LINEAR and STEP store one value a key, CUBICSPLINE (in-tangent,
    // value, out-tangent).
    auto element = [&](size_t k, size_t j) {
        const float* p = &v[(k * per_key + j) * n];
        glm::vec4 e(p[0], p[1], p[2], rotation ? p[3] : 0.0f);
        if (!all_finite(glm::vec3(e)) || !std::isfinite(e.w))
            fail(where + ": keyframe values contain NaN or infinite values");
        return e;
    };
    for (size_t k = 0; k < in.count; ++k) {
        glm::vec4 value = element(k, per_key == 3 ? 1 : 0);
        if (rotation) {
            float len = glm::length(value);
            if (!(len > 0.0f)) fail(where + ": a rotation keyframe is not a unit quaternion");
            // The file's unit quaternions, rounded; the tangents are rates and keep their size.
            value /= len;
        }
        c.values.push_back(value);
        if (per_key == 3) {
            c.in_tangents.push_back(element(k, 0));
            c.out_tangents.push_back(element(k, 2));
        }
    }
    return c;
}

} // namespace

// Validates node references and that the hierarchy is a forest; returns each node's parent.
std::vector<int32_t> validate_nodes(const Model& m) {
    const size_t n = m.nodes.size();
    std::vector<int32_t> parent(n, -1);
    for (size_t i = 0; i < n; ++i) {
        const tinygltf::Node& node = m.nodes[i];
        auto where = [&] { return node_label(m, i); }; // built only for a message
        if (node.mesh >= int(m.meshes.size()) || node.mesh < -1)
            fail(where() + ": mesh " + std::to_string(node.mesh) + " does not exist");
        if (node.camera >= int(m.cameras.size()) || node.camera < -1)
            fail(where() + ": camera " + std::to_string(node.camera) + " does not exist");
        if (node.skin >= int(m.skins.size()) || node.skin < -1)
            fail(where() + ": skin " + std::to_string(node.skin) + " does not exist");
        node_light(m, i);
        for (int c : node.children) {
            if (c < 0 || size_t(c) >= n)
                fail(where() + ": child node " + std::to_string(c) + " does not exist");
            if (size_t(c) == i) fail(where() + " is its own child (a loop in the node hierarchy)");
            if (parent[size_t(c)] >= 0)
                fail(node_label(m, size_t(c)) + " has two parents (" +
                     node_label(m, size_t(parent[size_t(c)])) + " and " + where() + ")");
            parent[size_t(c)] = int32_t(i);
        }
    }
    // With at most one parent each, a node that no root reaches sits on a loop.
    std::vector<uint8_t> reached(n, 0);
    std::vector<size_t> stack;
    for (size_t i = 0; i < n; ++i)
        if (parent[i] < 0) stack.push_back(i);
    while (!stack.empty()) {
        size_t i = stack.back();
        stack.pop_back();
        reached[i] = 1;
        for (int c : m.nodes[i].children)
            stack.push_back(size_t(c));
    }
    for (size_t i = 0; i < n; ++i)
        if (!reached[i]) fail(node_label(m, i) + " is part of a loop in the node hierarchy");
    return parent;
}

// The roots drt renders: the default scene's, scenes[0]'s, or (no scenes) every root node.
// Returns the index of the scene used, -1 for none.
int scene_roots(const Model& m, const std::vector<int32_t>& parent, std::vector<int>& roots) {
    if (m.defaultScene >= int(m.scenes.size()) || m.defaultScene < -1)
        fail("scene " + std::to_string(m.defaultScene) + " does not exist");
    // Duplicates by a mark per node, cleared after each scene by its own list: the cost is the
    // scenes' lists, not scenes x nodes.
    std::vector<uint8_t> seen(m.nodes.size());
    for (size_t s = 0; s < m.scenes.size(); ++s) {
        for (int r : m.scenes[s].nodes) {
            auto where = [&] { return "scenes[" + str(s) + "]"; };
            if (r < 0 || size_t(r) >= m.nodes.size())
                fail(where() + ": node " + std::to_string(r) + " does not exist");
            if (parent[size_t(r)] >= 0)
                fail(where() + " lists " + node_label(m, size_t(r)) + ", which is not a root node");
            if (seen[size_t(r)]++) fail(where() + " lists " + node_label(m, size_t(r)) + " twice");
        }
        for (int r : m.scenes[s].nodes)
            seen[size_t(r)] = 0;
    }
    if (m.scenes.empty()) {
        for (size_t i = 0; i < m.nodes.size(); ++i)
            if (parent[i] < 0) roots.push_back(int(i));
        return -1;
    }
    int s = m.defaultScene >= 0 ? m.defaultScene : 0;
    roots = m.scenes[size_t(s)].nodes;
    return s;
}

// Depth-first pre-order from the roots, in list order: the order cameras are found in.
std::vector<size_t> traverse(const Model& m, const std::vector<int>& roots) {
    std::vector<size_t> order;
    std::vector<size_t> stack(roots.rbegin(), roots.rend());
    while (!stack.empty()) {
        size_t i = stack.back();
        stack.pop_back();
        order.push_back(i);
        const auto& ch = m.nodes[i].children;
        for (auto it = ch.rbegin(); it != ch.rend(); ++it)
            stack.push_back(size_t(*it));
    }
    return order;
}

Rig build_rig(const Model& m, const std::vector<int32_t>& parent, const std::set<int>& unknown,
              Scene& scene, Warnings& warnings) {
    Rig rig;
    rig.parent = parent;
    rig.rest.reserve(m.nodes.size());
    for (size_t i = 0; i < m.nodes.size(); ++i)
        rig.rest.push_back(node_rest(m, i));
    std::set<uint32_t> moved;
    uint64_t keys = 0;
    for (size_t ai = 0; ai < m.animations.size(); ++ai) {
        bool moves = false;
        for (const auto& ch : m.animations[ai].channels) {
            if (ch.target_node < 0 || size_t(ch.target_node) >= m.nodes.size())
                fail(label("animation", m.animations[ai].name, ai) + ": target node " +
                     std::to_string(ch.target_node) + " does not exist");
            if (ch.target_path == "weights") {
                warnings.add("morph target weight animations ignored");
                continue;
            }
            if (ch.target_path != "translation" && ch.target_path != "rotation" &&
                ch.target_path != "scale")
                fail(label("animation", m.animations[ai].name, ai) + ": unknown target path \"" +
                     ch.target_path + "\"");
            rig.channels.push_back(read_channel(m, ai, ch, unknown, rig.rest, keys));
            moved.insert(rig.channels.back().node);
            moves = true;
        }
        if (moves) ++scene.animation_count;
    }
    scene.animated_nodes = uint32_t(moved.size());
    return rig;
}

// Motion tracks of the nodes (in `order`) whose world matrix changes while the shutter is open;
// returns each node's track index or STATIC. Nothing moves when the shutter is closed.
std::vector<uint32_t> motion_tracks(const Model& m, const Rig& rig,
                                    const std::vector<glm::mat4>& world_open,
                                    const std::vector<uint32_t>& targets, Scene& scene) {
    std::vector<uint32_t> track(rig.rest.size(), STATIC);
    const float open = scene.camera.shutter_open, close = scene.camera.shutter_close;
    if (!(close > open) || rig.channels.empty()) return track;
    const MovingSet set = moving_set(rig, targets);
    if (set.targets.empty()) return track;
    std::vector<std::vector<glm::mat4>> poses;
    std::vector<float> times = motion_sample_times(rig, set, world_open, open, close, poses);
    for (size_t k = 0; k < set.targets.size(); ++k) {
        const uint32_t i = set.nodes[set.targets[k]];
        const glm::mat4 inverse_open = glm::inverse(world_open[i]);
        MotionTrack t;
        bool moves = false;
        for (size_t j = 0; j < times.size(); ++j) {
            if (!all_finite(poses[j][k]))
                fail(node_label(m, i) + ": animated transform is not finite");
            moves = moves || poses[j][k] != world_open[i];
        }
        if (!moves) continue;
        t.times = times;
        t.relative.reserve(times.size());
        for (size_t j = 0; j < times.size(); ++j)
            t.relative.push_back(poses[j][k] * inverse_open);
        t.relative[0] = glm::mat4(1.0f); // exactly: the scene is posed at shutter_open
        track[i] = uint32_t(scene.motions.size());
        scene.motions.push_back(std::move(t));
    }
    return track;
}

} // namespace drt::gltf
