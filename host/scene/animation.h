// animation.h — a glTF node hierarchy with its rest transforms and animation channels, free of
// tinygltf, and the functions that pose it at a time t: channel sampling (LINEAR with quaternion
// slerp, STEP, CUBICSPLINE's Hermite spline) and every node's world matrix. The loader builds
// a Rig from the file; motion blur poses the same Rig at each ray's time.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <vector>

namespace drt {

// A node's local transform as the file gives it: a matrix, or translation-rotation-scale.
struct NodeRest {
    bool has_matrix = false;
    glm::mat4 matrix{1.0f};
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f}; // unit, (w, x, y, z)
    glm::vec3 scale{1.0f};
};

enum class ChannelPath { Translation, Rotation, Scale };

enum class Interpolation { Linear, Step, CubicSpline };

struct Channel {
    uint32_t node = 0;
    ChannelPath path = ChannelPath::Translation;
    Interpolation interpolation = Interpolation::Linear;
    std::vector<float> times;      // key times in seconds, non-decreasing, at least one
    std::vector<glm::vec4> values; // one per key: xyz for translation/scale, quaternion xyzw
    // CubicSpline only, one per key like `values`: the in- and out-tangents, per second.
    std::vector<glm::vec4> in_tangents;
    std::vector<glm::vec4> out_tangents;
};

struct Rig {
    std::vector<NodeRest> rest;    // one per glTF node
    std::vector<int32_t> parent;   // -1 for a root; the hierarchy must be a forest (no loops)
    std::vector<Channel> channels; // node channels only (the loader drops morph weights)
};

// The channel's value at time t, t clamped to the channel's key range.
glm::vec4 sample_channel(const Channel& channel, float t);

// Spherical linear interpolation along the shorter arc; the result is unit length.
glm::quat slerp_shortest(glm::quat a, glm::quat b, float u);

// Local matrix T * R * S (or the rest matrix) of every node at time t.
std::vector<glm::mat4> pose_local(const Rig& rig, float t);

// World matrix of every node at time t: parent's world matrix times the node's local matrix.
// Throws drt::Error if the parent links contain a loop.
std::vector<glm::mat4> pose_nodes(const Rig& rig, float t);

// Key time range [lo, hi] over all channels; lo > hi when there are none.
glm::vec2 animation_time_range(const Rig& rig);

} // namespace drt

namespace drt {

// Motion blur samples a moving node's world matrix often enough that linear interpolation of
// the matrices between samples stays within this rotation of the true path (a chord error of
// at most 1 - cos(0.5 deg) = 4e-5 of the distance from the rotation's centre). At most
// limits::kMaxMotionSamples times are sampled.
inline constexpr float MOTION_MAX_STEP_DEGREES = 1.0f;

// ... and, for paths that bend or change speed (CUBICSPLINE channels), within this fraction of
// how far the node travels over the shutter: wherever its world matrix halfway between two
// samples lies further than that from their average, the interval is split.
inline constexpr float MOTION_MAX_SAGITTA = 0.0025f;

// The part of a Rig that motion blur poses, so that motion costs what moves: the `targets`
// (the nodes that carry geometry, a light or the camera) that an animated node moves (itself
// or an ancestor), and the nodes between them and their animated ancestors. A node outside the
// set never moves, so its world matrix at the shutter's opening holds at every time.
struct MovingSet {
    std::vector<uint32_t> nodes; // rig node indices, each node after its parent
    std::vector<int32_t> parent; // index into `nodes` of each node's parent; -1 outside the set
    std::vector<std::vector<uint32_t>> channels; // per entry of `nodes`: its rig.channels
    std::vector<uint32_t> targets; // indices into `nodes`, in the order the targets were given
};

// `targets` are rig node indices; those that nothing moves are left out.
MovingSet moving_set(const Rig& rig, const std::vector<uint32_t>& targets);

// World matrices of set.nodes at time t, in the set's order. `fixed` holds every node's world
// matrix at one time (pose_nodes): those of the nodes outside the set hold at every time.
void pose_moving(const Rig& rig, const MovingSet& set, const std::vector<glm::mat4>& fixed, float t,
                 std::vector<glm::mat4>& world);

// Sample times over [open, close] for motion blur: the ends, every key time inside of a channel
// of the set, each STEP key also just before it (so a jump is kept), and midpoints wherever a
// target turns by more than MOTION_MAX_STEP_DEGREES between neighbours or strays from their
// linear interpolation by more than MOTION_MAX_SAGITTA (a spline's quarter points seed the
// search). `poses[k]` receives the targets' world matrices at times[k]. Throws drt::Error,
// before allocating them, when targets x times would pass limits::kMaxMotionKeys.
std::vector<float> motion_sample_times(const Rig& rig, const MovingSet& set,
                                       const std::vector<glm::mat4>& fixed, float open, float close,
                                       std::vector<std::vector<glm::mat4>>& poses);

} // namespace drt
