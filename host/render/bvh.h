// bvh.h — bounding volume hierarchy over triangles and spheres: binned SAH build on the host,
// flattened into the 32-byte nodes of shaders/layout.h that shaders/bvh.glsl traverses.
// Tuning knobs (bins, leaf size, cost constants) live in BvhOptions with their reasons.
#pragma once

#include "layout.h"

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace drt {

struct Aabb {
    glm::vec3 lo{1e30f};
    glm::vec3 hi{-1e30f};

    void grow(const glm::vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void grow(const Aabb& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    // Surface area; 0 for an empty box.
    float area() const {
        if (empty()) return 0.0f;
        glm::vec3 e = hi - lo;
        return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
    }
    glm::vec3 centre() const { return 0.5f * (lo + hi); }
};

enum class BvhSplit {
    Sah,    // binned surface area heuristic (Wald 2007)
    Median, // object median on the widest centroid axis: the baseline SAH is measured against
};

struct BvhOptions {
    BvhSplit split = BvhSplit::Sah;
    int bins = 8;     // SAH bins per axis
    int max_leaf = 4; // a node with at most this many primitives may become a leaf
    // SAH cost constants: cost of one node visit and one primitive test, in the same unit.
    float traversal_cost = 1.0f;
    float intersection_cost = 1.0f;
    // Threads building subtrees of 8192 primitives or more at once (0: one a core). The tree is
    // the same for every count, node for node.
    int threads = 0;
};

struct Bvh {
    std::vector<gpu::BvhNode> nodes; // nodes[0] is the root; children of an inner node adjacent
    std::vector<uint32_t> prim_index; // leaf ranges index this; values are input positions
    uint32_t depth = 0;               // levels, a lone root leaf is depth 1
    float sah_cost = 0.0f;            // of the built tree, with BvhOptions' constants
    double build_seconds = 0.0;
};

// Builds over the primitives' bounds (position i = primitive id i). Degenerate boxes (points,
// flat boxes, many identical boxes) are fine; NaN-free input is assumed (the loader rejects NaN).
//  - Empty input gives one root node with an empty box (lo = +1e30, hi = -1e30), count 0 and
//    left_first 0, and an empty prim_index; depth 1, sah_cost 0. Formally that is an inner node,
//    so traversal must test the root box before reading children: no ray enters an empty box.
//  - Leaves: SAH (Wald 2007) makes a leaf only when count <= max_leaf and the leaf is no costlier
//    than the best split; Median, when count <= max_leaf. max_leaf is clamped to [1, 31], so no
//    leaf ever holds more than min(max(max_leaf, 1), 31) primitives. When no split plane exists
//    (every centroid equal) a larger node is split in half by index range.
//  - Depth never exceeds gpu::BVH_STACK_SIZE: SAH is used at a node of n primitives at depth d
//    only while d + 1 + ceil(log2 n) <= BVH_STACK_SIZE, below that by object-median splits.
//  - bins is clamped to [2, 64]. build_seconds covers the build, not the sah_cost() call.
//  - The result does not depend on options.threads: the parallel build lays the nodes out as
//    the serial one does.
Bvh build_bvh(const std::vector<Aabb>& prims, const BvhOptions& options = {});

// SAH cost of a built tree: sum over inner nodes of C_trav * A(node) / A(root) plus sum over
// leaves of C_isect * count * A(leaf) / A(root). 0 for the empty tree; when the root has zero
// area (points or boxes on one line) every node counts with A(node) / A(root) = 1.
float sah_cost(const Bvh& bvh, const BvhOptions& options = {});

} // namespace drt
