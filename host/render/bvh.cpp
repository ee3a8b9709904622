// bvh.cpp — BVH construction: binned SAH over primitive centroids (Wald 2007, "On fast
// construction of SAH-based bounding volume hierarchies"), an object-median baseline, a depth
// guard that keeps every tree within the GPU traversal stack, and the SAH cost of a built tree.
// Nodes are written depth-first into the 32-byte layout of shaders/layout.h, large subtrees on
// threads of their own (Builder, below) in the same order.
#include "render/bvh.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <future>
#include <thread>

namespace drt {
namespace {

// Upper bound on options.bins. The bins live on the stack; Wald reports 8-16 bins within a few
// percent of a full SAH sweep, so more than 64 only costs time.
constexpr int kMaxBins = 64;
// Upper bound on options.max_leaf, and so on any leaf (see build_bvh in bvh.h): the GPU tests a
// leaf's primitives one after another, so a huge max_leaf would trade a few nodes for long
// serial loops; the fixed cap is also a bound that callers and tests can rely on, and traversal
// packs a leaf's count into 5 bits (layout.h, BVH_MAX_LEAF).
constexpr int kMaxLeafLimit = int(gpu::BVH_MAX_LEAF);
// Wald's k1 = bins * (1 - eps) / extent: the eps keeps the largest centroid inside the last bin
// despite rounding (the bin index is clamped as well, so this only has to be small).
constexpr float kBinEpsilon = 1e-5f;
// Deepest tree the GPU can traverse: its stack holds one node per level.
constexpr uint32_t kMaxDepth = gpu::BVH_STACK_SIZE;

// A primitive during the build: its box and input position, 32 bytes. The build partitions an
// array of these in place, so each node's primitives are contiguous in memory, which is far
// faster than chasing prim_index into the input in a random order.
struct Ref {
    glm::vec3 lo;
    uint32_t id;
    glm::vec3 hi;
    uint32_t pad;
};
static_assert(sizeof(Ref) == 32);

glm::vec3 centre(const Ref& r) { return 0.5f * (r.lo + r.hi); }

// A node's box and its primitives' centroid box, gathered together in one pass.
struct Bounds {
    Aabb box;
    Aabb cbox;
    void add(const Ref& r) {
        box.lo = glm::min(box.lo, r.lo);
        box.hi = glm::max(box.hi, r.hi);
        cbox.grow(centre(r));
    }
};

Bounds bounds_of(const Ref* refs, uint32_t count) {
    Bounds b;
    for (uint32_t i = 0; i < count; ++i) b.add(refs[i]);
    return b;
}

// Bin of centroid coordinate c; both the binning and the partition call this, so they agree.
int bin_index(float c, float cmin, float k, int bins) {
    return std::min(static_cast<int>((c - cmin) * k), bins - 1);
}

// Aabb::area() without its emptiness test, for boxes known to be non-empty.
float surface_area(glm::vec3 lo, glm::vec3 hi) {
    glm::vec3 e = hi - lo;
    return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
}

// ceil(log2(n)) for n >= 1: the most levels below a node of n primitives that median splits need.
uint32_t ceil_log2(uint32_t n) { return static_cast<uint32_t>(std::bit_width(n - 1)); }

// Deliberately without member initialisers (unlike Aabb), so a node's bins start as raw stack
// space: constructing all 3 x 64 empty bins per node cost more than binning most nodes.
struct Bin {
    glm::vec3 lo;
    glm::vec3 hi;
    uint32_t count;
};

struct SahSplit {
    bool valid = false;
    int axis = 0;
    int bin = 0;        // primitives in bins < bin go left
    float cost = 0.0f;  // A_L * N_L + A_R * N_R (not yet divided by A_parent)
};

// Bins the centroids of refs[0, count) on every axis of the centroid bounds and sweeps for the
// cheapest split plane between bins. Axes with a zero (or unusable) centroid extent are skipped;
// no valid split means every centroid coincides.
SahSplit find_sah_split(const Ref* refs, uint32_t count, const Aabb& cbox, int bins,
                        float k[3]) {
    // Only the bins in use are cleared.
    const Bin empty{glm::vec3(1e30f), glm::vec3(-1e30f), 0};
    std::array<std::array<Bin, kMaxBins>, 3> bin;
    for (auto& axis : bin) std::fill_n(axis.begin(), bins, empty);
    for (int a = 0; a < 3; ++a) {
        float extent = cbox.hi[a] - cbox.lo[a];
        k[a] = extent > 0.0f ? static_cast<float>(bins) * (1.0f - kBinEpsilon) / extent : 0.0f;
        if (!std::isfinite(k[a])) k[a] = 0.0f; // a denormal extent: treat the axis as flat
    }
    for (uint32_t i = 0; i < count; ++i) {
        const Ref& r = refs[i];
        glm::vec3 c = centre(r);
        for (int a = 0; a < 3; ++a) {
            Bin& b = bin[a][bin_index(c[a], cbox.lo[a], k[a], bins)];
            b.lo = glm::min(b.lo, r.lo);
            b.hi = glm::max(b.hi, r.hi);
            b.count++;
        }
    }

    SahSplit best;
    for (int a = 0; a < 3; ++a) {
        if (k[a] == 0.0f) continue;
        // Left sweep: area and count of bins [0, i], for the plane after bin i. Empty bins hold
        // an empty box, so growing by them is a no-op; planes with an empty side are skipped
        // before their (meaningless) area is used, so the sweep needs no emptiness tests.
        std::array<float, kMaxBins> left_area;
        std::array<uint32_t, kMaxBins> left_count;
        glm::vec3 lo(1e30f), hi(-1e30f);
        uint32_t n = 0;
        for (int i = 0; i < bins - 1; ++i) {
            lo = glm::min(lo, bin[a][i].lo);
            hi = glm::max(hi, bin[a][i].hi);
            n += bin[a][i].count;
            left_area[i] = surface_area(lo, hi);
            left_count[i] = n;
        }
        // Right sweep, pricing each plane as it goes.
        lo = glm::vec3(1e30f);
        hi = glm::vec3(-1e30f);
        n = 0;
        for (int i = bins - 1; i > 0; --i) {
            lo = glm::min(lo, bin[a][i].lo);
            hi = glm::max(hi, bin[a][i].hi);
            n += bin[a][i].count;
            if (n == 0 || left_count[i - 1] == 0) continue;
            float cost = left_area[i - 1] * static_cast<float>(left_count[i - 1]) +
                         surface_area(lo, hi) * static_cast<float>(n);
            if (!best.valid || cost < best.cost) best = {true, a, i, cost};
        }
    }
    return best;
}

// Object median on the widest centroid axis; with all centroids equal, half the index range.
// Returns how many go left: count / 2, so both sides are non-empty for count >= 2.
uint32_t median_split(Ref* refs, uint32_t count, const Aabb& cbox) {
    glm::vec3 e = cbox.hi - cbox.lo;
    int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
    uint32_t mid = count / 2;
    if (e[axis] > 0.0f) {
        std::nth_element(refs, refs + mid, refs + count, [axis](const Ref& a, const Ref& b) {
            return centre(a)[axis] < centre(b)[axis];
        });
    }
    return mid;
}

struct Task {
    uint32_t node;
    uint32_t first;
    uint32_t count;
    uint32_t depth; // root is 1
    Bounds bounds;  // of refs[first, first + count), found while the parent partitioned them
};

// What becomes of a node: a leaf, or children of refs[0, left) and refs[left, count).
struct Split {
    bool leaf = false;
    uint32_t left = 0;
    Bounds lb, rb; // the children's
};

// Subtrees of at least this many primitives may be built on a thread of their own: below it a
// thread's start costs more than the subtree (a 330k-triangle tree builds in 0.2 s on one core).
constexpr uint32_t kParallelMin = 8192;
// A node slot the parallel build reserved and left unused (compact() removes it).
constexpr uint32_t kUnusedSlot = 0xffffffffu;

// The build, top-down and depth-first. A subtree of c primitives has at most 2c - 1 nodes: its
// root, written by its parent, and at most 2c - 2 below it, which the build writes from a slot
// `desc` on in depth-first order, left child first. Run on one thread that is exactly the order
// of one depth-first walk. Run in parallel, a node's two subtrees are built at the same time
// into regions reserved by that bound, the left's before the right's, and compact() then closes
// the gaps in order: the same nodes in the same order, so the tree, and the images, do not
// depend on the thread count or on which thread finished first.
class Builder {
  public:
    Builder(std::vector<Ref>& refs, std::vector<gpu::BvhNode>& nodes, const BvhOptions& options,
            int threads)
        : refs_(refs), nodes_(nodes), bins_(std::clamp(options.bins, 2, kMaxBins)),
          max_leaf_(static_cast<uint32_t>(std::clamp(options.max_leaf, 1, kMaxLeafLimit))),
          use_sah_(options.split == BvhSplit::Sah), options_(options), threads_(threads),
          spare_(threads - 1) {}

    // Builds the subtree of t (root nodes_[t.node]) with its other nodes from slot desc on;
    // returns its depth, and in `end` one past the last slot it wrote (serially) or reserved.
    uint32_t build(const Task& t, uint32_t desc, uint32_t& end) {
        if (threads_ == 1 || t.count < kParallelMin) return serial(t, desc, end);
        parallel_ = true;
        const Split s = split(t);
        write(t, s, desc);
        if (s.leaf) { // a large node is never a leaf (max_leaf <= 31), but the rule is split's
            end = desc;
            return t.depth;
        }
        const Task lt{desc, t.first, s.left, t.depth + 1, s.lb};
        const Task rt{desc + 1, t.first + s.left, t.count - s.left, t.depth + 1, s.rb};
        const uint32_t l_desc = desc + 2, r_desc = l_desc + 2 * s.left - 2;
        uint32_t l_end = 0, r_end = 0, r_depth = 0;
        std::future<uint32_t> right;
        if (take_thread())
            right = std::async(std::launch::async, [&] {
                const uint32_t d = build(rt, r_desc, r_end);
                spare_.fetch_add(1);
                return d;
            });
        const uint32_t l_depth = build(lt, l_desc, l_end);
        r_depth = right.valid() ? right.get() : build(rt, r_desc, r_end);
        end = r_desc + 2 * rt.count - 2;
        return std::max(l_depth, r_depth);
    }

    bool parallel() const { return parallel_; }

  private:
    // One thread's walk with an explicit stack; it never holds more than one pending sibling
    // per level. Children get the next two free slots.
    uint32_t serial(const Task& root, uint32_t used, uint32_t& end) {
        uint32_t depth = 0;
        std::vector<Task> stack;
        stack.reserve(2 * kMaxDepth);
        stack.push_back(root);
        while (!stack.empty()) {
            Task t = stack.back();
            stack.pop_back();
            depth = std::max(depth, t.depth);
            const Split s = split(t);
            write(t, s, used);
            if (s.leaf) continue;
            stack.push_back({used + 1, t.first + s.left, t.count - s.left, t.depth + 1, s.rb});
            stack.push_back({used, t.first, s.left, t.depth + 1, s.lb});
            used += 2;
        }
        end = used;
        return depth;
    }

    // nodes_[t.node]: its box, and its leaf range or its children's slot.
    void write(const Task& t, const Split& s, uint32_t children) {
        gpu::BvhNode& node = nodes_[t.node];
        node.lo = t.bounds.box.lo;
        node.hi = t.bounds.box.hi;
        node.left_first = s.leaf ? t.first : children;
        node.count = s.leaf ? t.count : 0;
    }

    // Whether a node is a leaf, and if not, its primitives partitioned in place.
    Split split(const Task& t) const {
        Ref* r = refs_.data() + t.first;
        const Aabb& box = t.bounds.box;
        const Aabb& cbox = t.bounds.cbox;
        // Depth guard. Invariant: depth + ceil_log2(count) <= kMaxDepth at every node, which holds
        // at the root (n < 2^32) and bounds the leaves' depth. A median split keeps it (halving
        // count takes one off ceil_log2); an SAH split may shed as little as one primitive, so it
        // is allowed only while a child one level down still satisfies the invariant.
        const bool sah_here = use_sah_ && t.depth + 1 + ceil_log2(t.count) <= kMaxDepth;

        Split out;
        if (sah_here) {
            float k[3];
            SahSplit s;
            if (t.count == 2) {
                // Every plane between two distinct centroids yields the same two children, so
                // price that split directly; a third or more of all inner nodes are such pairs.
                s.valid = cbox.lo != cbox.hi;
                s.cost = Aabb{r[0].lo, r[0].hi}.area() + Aabb{r[1].lo, r[1].hi}.area();
            } else {
                s = find_sah_split(r, t.count, cbox, bins_, k);
            }
            // Compare leaf and split costs both multiplied by A_parent: no division, and a node of
            // zero area (points on a line) gives a tie that prefers the leaf.
            float area = box.area();
            float split_cost =
                options_.traversal_cost * area + options_.intersection_cost * s.cost;
            float leaf_cost = options_.intersection_cost * static_cast<float>(t.count) * area;
            out.leaf = t.count <= max_leaf_ && (!s.valid || leaf_cost <= split_cost);
            if (!out.leaf && s.valid && t.count == 2) {
                out.left = 1;
                out.lb.add(r[0]);
                out.rb.add(r[1]);
            } else if (!out.leaf && s.valid) {
                const int axis = s.axis;
                const float cmin = cbox.lo[axis];
                const float ka = k[axis];
                // Partition in place, gathering both children's bounds on the way.
                uint32_t i = 0, j = t.count;
                while (i < j) {
                    if (bin_index(centre(r[i])[axis], cmin, ka, bins_) < s.bin) {
                        out.lb.add(r[i++]);
                    } else {
                        std::swap(r[i], r[--j]);
                        out.rb.add(r[j]);
                    }
                }
                out.left = i;
            }
        } else {
            out.leaf = t.count <= max_leaf_;
        }
        if (out.leaf) return out;
        // Median when SAH is off or too deep, when every centroid coincides (SAH found no plane;
        // this halves the index range), or should the partition disagree with the bins.
        if (out.left == 0 || out.left == t.count) {
            out.left = median_split(r, t.count, cbox);
            out.lb = bounds_of(r, out.left);
            out.rb = bounds_of(r + out.left, t.count - out.left);
        }
        return out;
    }

    // A thread for a subtree, if one is spare.
    bool take_thread() {
        int n = spare_.load();
        while (n > 0)
            if (spare_.compare_exchange_weak(n, n - 1)) return true;
        return false;
    }

    std::vector<Ref>& refs_;
    std::vector<gpu::BvhNode>& nodes_;
    const int bins_;
    const uint32_t max_leaf_;
    const bool use_sah_;
    const BvhOptions& options_;
    const int threads_;
    std::atomic<int> spare_;
    std::atomic<bool> parallel_ = false;
};

int thread_count(const BvhOptions& options) {
    if (options.threads > 0) return options.threads;
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Removes the slots a parallel build reserved and left unused, keeping the order of the rest,
// and renumbers the children of inner nodes to match.
void compact(std::vector<gpu::BvhNode>& nodes) {
    std::vector<uint32_t> index(nodes.size());
    uint32_t used = 0;
    for (size_t i = 0; i < nodes.size(); ++i) {
        index[i] = used;
        if (nodes[i].count != kUnusedSlot) ++used;
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
        gpu::BvhNode node = nodes[i];
        if (node.count == kUnusedSlot) continue;
        if (node.count == 0) node.left_first = index[node.left_first];
        nodes[index[i]] = node; // index[i] <= i: nothing unread is overwritten
    }
    nodes.resize(used);
}

} // namespace

Bvh build_bvh(const std::vector<Aabb>& prims, const BvhOptions& options) {
    auto start = std::chrono::steady_clock::now();
    Bvh bvh;
    const auto n = static_cast<uint32_t>(prims.size());
    if (n == 0) {
        // The empty-input convention documented in bvh.h: an empty box that no ray enters.
        Aabb none;
        bvh.nodes.push_back({none.lo, 0, none.hi, 0});
        bvh.depth = 1;
        bvh.build_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        bvh.sah_cost = sah_cost(bvh, options);
        return bvh;
    }

    std::vector<Ref> refs(n);
    for (uint32_t i = 0; i < n; ++i) refs[i] = {prims[i].lo, i, prims[i].hi, 0};

    // A binary tree with at most n leaves has at most 2n - 1 nodes; trimmed at the end. The
    // parallel build leaves some slots unused, marked.
    const int threads = thread_count(options);
    const bool parallel = threads > 1 && n >= kParallelMin;
    bvh.nodes.resize(2 * static_cast<size_t>(n) - 1,
                     gpu::BvhNode{glm::vec3(0.0f), 0, glm::vec3(0.0f),
                                  parallel ? kUnusedSlot : 0u});
    Builder builder(refs, bvh.nodes, options, parallel ? threads : 1);
    uint32_t end = 0;
    const Task root{0, 0, n, 1, bounds_of(refs.data(), n)};
    bvh.depth = builder.build(root, 1, end);
    if (builder.parallel()) compact(bvh.nodes);
    else bvh.nodes.resize(end);

    bvh.prim_index.resize(n);
    for (uint32_t i = 0; i < n; ++i) bvh.prim_index[i] = refs[i].id;
    bvh.build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    bvh.sah_cost = sah_cost(bvh, options);
    return bvh;
}

float sah_cost(const Bvh& bvh, const BvhOptions& options) {
    if (bvh.nodes.empty()) return 0.0f;
    const gpu::BvhNode& root = bvh.nodes[0];
    const float root_area = Aabb{root.lo, root.hi}.area();
    if (Aabb{root.lo, root.hi}.empty()) return 0.0f; // the empty tree: no ray enters it
    // Sum in double: a million-node sum in float loses the small terms.
    double cost = 0.0;
    for (const gpu::BvhNode& node : bvh.nodes) {
        // A root of zero area (points, or boxes on one line): every ray that hits the root hits
        // every node, so each node counts with probability 1 instead of an undefined 0/0.
        double p = root_area > 0.0f ? Aabb{node.lo, node.hi}.area() / root_area : 1.0;
        cost += node.count == 0 ? options.traversal_cost * p
                                : options.intersection_cost * node.count * p;
    }
    return static_cast<float>(cost);
}

} // namespace drt
