// test_bvh.cpp — structural invariants of build_bvh (both split methods, ordinary and degenerate
// inputs), the depth guard, SAH versus median cost, and sah_cost() against hand arithmetic.
#include "render/bvh.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace drt {
namespace {

constexpr uint32_t kLeafLimit = 31; // the clamp on max_leaf documented next to build_bvh

Aabb box_of(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    Aabb box;
    box.grow(a);
    box.grow(b);
    box.grow(c);
    return box;
}

// n random triangles, each within `size` of a centre uniform in the unit cube.
std::vector<Aabb> random_triangles(size_t n, float size, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f), d(-size, size);
    std::vector<Aabb> boxes(n);
    for (Aabb& b : boxes) {
        glm::vec3 c(u(rng), u(rng), u(rng));
        b = box_of(c + glm::vec3(d(rng), d(rng), d(rng)), c + glm::vec3(d(rng), d(rng), d(rng)),
                   c + glm::vec3(d(rng), d(rng), d(rng)));
    }
    return boxes;
}

// A latitude-longitude sphere of 2 * rings * segments triangles (input in tessellation order).
std::vector<Aabb> sphere_triangles(int rings, int segments) {
    auto point = [&](int i, int j) {
        float theta = 3.14159265f * static_cast<float>(i) / static_cast<float>(rings);
        float phi = 6.2831853f * static_cast<float>(j) / static_cast<float>(segments);
        return glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                         std::sin(theta) * std::sin(phi));
    };
    std::vector<Aabb> boxes;
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < segments; ++j) {
            boxes.push_back(box_of(point(i, j), point(i + 1, j), point(i + 1, j + 1)));
            boxes.push_back(box_of(point(i, j), point(i + 1, j + 1), point(i, j + 1)));
        }
    }
    return boxes;
}

// A rolling height field over [0, 10]^2, 2 * cells^2 triangles.
std::vector<Aabb> terrain_triangles(int cells) {
    auto point = [&](int i, int j) {
        float x = 10.0f * static_cast<float>(i) / static_cast<float>(cells);
        float z = 10.0f * static_cast<float>(j) / static_cast<float>(cells);
        return glm::vec3(x, std::sin(x) * std::cos(1.3f * z) + 0.2f * std::sin(5.0f * x), z);
    };
    std::vector<Aabb> boxes;
    for (int i = 0; i < cells; ++i) {
        for (int j = 0; j < cells; ++j) {
            boxes.push_back(box_of(point(i, j), point(i + 1, j), point(i + 1, j + 1)));
            boxes.push_back(box_of(point(i, j), point(i + 1, j + 1), point(i, j + 1)));
        }
    }
    return boxes;
}

// "Teapot in a stadium": a dense small cluster inside a sparse large scene, where the median
// split is known to do badly.
std::vector<Aabb> clustered_triangles(uint32_t seed) {
    std::vector<Aabb> boxes = random_triangles(2000, 0.5f, seed);
    for (Aabb& b : boxes) {
        b.lo *= 100.0f;
        b.hi *= 100.0f;
    }
    for (const Aabb& b : random_triangles(20000, 0.002f, seed + 1)) {
        boxes.push_back({b.lo + glm::vec3(20.0f), b.hi + glm::vec3(20.0f)});
    }
    return boxes;
}

bool same(glm::vec3 a, glm::vec3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// Checks every structural property the GPU traversal relies on; reports the first violation.
testing::AssertionResult valid_tree(const Bvh& bvh, const std::vector<Aabb>& prims,
                                    uint32_t max_leaf) {
    const size_t n = prims.size();
    if (bvh.nodes.empty()) return testing::AssertionFailure() << "no root";
    if (n == 0) {
        // The documented empty convention: one empty root box, count 0, nothing to index.
        const gpu::BvhNode& root = bvh.nodes[0];
        if (bvh.nodes.size() != 1 || !bvh.prim_index.empty() || root.count != 0 ||
            root.left_first != 0 || !Aabb{root.lo, root.hi}.empty() || bvh.depth != 1) {
            return testing::AssertionFailure() << "empty input breaks the empty-tree convention";
        }
        return testing::AssertionSuccess();
    }
    // prim_index must be a permutation, or a primitive is lost (never hit) or tested twice.
    if (bvh.prim_index.size() != n) return testing::AssertionFailure() << "prim_index size";
    std::vector<int> seen(n, 0);
    for (uint32_t id : bvh.prim_index) {
        if (id >= n || seen[id]++) return testing::AssertionFailure() << "not a permutation";
    }
    // Walk from the root: each node reached exactly once, leaves tile prim_index exactly once.
    std::vector<int> visits(bvh.nodes.size(), 0);
    std::vector<int> covered(n, 0);
    std::vector<std::pair<uint32_t, uint32_t>> stack{{0, 1}}; // node, depth
    uint32_t depth = 0;
    while (!stack.empty()) {
        auto [i, d] = stack.back();
        stack.pop_back();
        if (visits[i]++) return testing::AssertionFailure() << "node " << i << " shared";
        depth = std::max(depth, d);
        const gpu::BvhNode& node = bvh.nodes[i];
        Aabb expect; // the union of what lies below: the node's box must equal it exactly
        if (node.count > 0) {
            if (node.count > max_leaf) {
                return testing::AssertionFailure() << "leaf of " << node.count << " > " << max_leaf;
            }
            if (size_t(node.left_first) + node.count > n) {
                return testing::AssertionFailure() << "leaf range out of prim_index";
            }
            for (uint32_t k = node.left_first; k < node.left_first + node.count; ++k) {
                if (covered[k]++) return testing::AssertionFailure() << "leaf ranges overlap";
                expect.grow(prims[bvh.prim_index[k]]);
            }
        } else {
            // Children adjacent, in range, never the root (that would be a cycle).
            if (node.left_first == 0 || size_t(node.left_first) + 1 >= bvh.nodes.size()) {
                return testing::AssertionFailure() << "children of " << i << " out of range";
            }
            for (uint32_t c : {node.left_first, node.left_first + 1}) {
                expect.grow(Aabb{bvh.nodes[c].lo, bvh.nodes[c].hi});
                stack.push_back({c, d + 1});
            }
        }
        if (!same(node.lo, expect.lo) || !same(node.hi, expect.hi)) {
            return testing::AssertionFailure() << "node " << i << " box is not its contents' union";
        }
    }
    for (size_t i = 0; i < n; ++i) {
        if (!covered[i]) return testing::AssertionFailure() << "prim_index[" << i << "] in no leaf";
    }
    for (size_t i = 0; i < visits.size(); ++i) {
        if (!visits[i]) return testing::AssertionFailure() << "node " << i << " unreachable";
    }
    if (depth != bvh.depth) {
        return testing::AssertionFailure() << "depth " << bvh.depth << " reported, " << depth
                                           << " real";
    }
    if (depth > gpu::BVH_STACK_SIZE) {
        return testing::AssertionFailure() << "depth " << depth << " overflows the GPU stack";
    }
    return testing::AssertionSuccess();
}

// Builds with both methods and checks both trees; the leaf bound is max_leaf clamped to [1, 31].
void check_both(const std::vector<Aabb>& prims, BvhOptions options = {}) {
    uint32_t limit = static_cast<uint32_t>(std::clamp(options.max_leaf, 1, int(kLeafLimit)));
    for (BvhSplit split : {BvhSplit::Sah, BvhSplit::Median}) {
        options.split = split;
        Bvh bvh = build_bvh(prims, options);
        EXPECT_TRUE(valid_tree(bvh, prims, limit))
            << (split == BvhSplit::Sah ? "SAH" : "median") << ", " << prims.size() << " prims";
        EXPECT_FLOAT_EQ(bvh.sah_cost, sah_cost(bvh, options));
    }
}

TEST(Bvh, RandomTrianglesGiveValidTrees) {
    check_both(random_triangles(10000, 0.01f, 1));
    check_both(random_triangles(3000, 0.2f, 2)); // heavily overlapping
    check_both(sphere_triangles(40, 80));
    check_both(terrain_triangles(60));
    check_both(clustered_triangles(3));
}

TEST(Bvh, OptionsAreRespected) {
    // The leaf bound must follow max_leaf, and odd bin counts must still tile the range.
    for (int max_leaf : {1, 2, 8, 16}) {
        BvhOptions o;
        o.max_leaf = max_leaf;
        check_both(random_triangles(2000, 0.01f, 4), o);
    }
    for (int bins : {2, 3, 16, 32, 64}) {
        BvhOptions o;
        o.bins = bins;
        check_both(random_triangles(2000, 0.01f, 5), o);
    }
    // Out-of-range knobs are clamped rather than trusted: no leaf above 31, no zero-size leaves.
    BvhOptions o;
    o.max_leaf = 1000;
    o.bins = 1000;
    o.traversal_cost = 100.0f; // makes every leaf look cheap, so leaves grow to the limit
    check_both(random_triangles(5000, 0.01f, 6), o);
    o.max_leaf = 0;
    o.bins = 0;
    check_both(random_triangles(500, 0.01f, 7), o);
}

TEST(Bvh, EmptyInput) {
    // The GPU tests the root box first; an empty box is never entered, so count 0 is harmless.
    std::vector<Aabb> none;
    check_both(none);
    Bvh bvh = build_bvh(none);
    EXPECT_EQ(bvh.sah_cost, 0.0f);
}

TEST(Bvh, OneAndTwoPrimitives) {
    std::vector<Aabb> one{{glm::vec3(0.0f), glm::vec3(1.0f)}};
    check_both(one);
    Bvh bvh = build_bvh(one);
    ASSERT_EQ(bvh.nodes.size(), 1u);
    EXPECT_EQ(bvh.nodes[0].count, 1u);
    EXPECT_EQ(bvh.depth, 1u);

    // Two far-apart boxes: a leaf of both would cost 2 * C_isect = 2, a split only
    // 1 + (6 + 6) / A(root) with A(root) = 2 * (11 + 1 + 11) = 46, so SAH must split.
    std::vector<Aabb> two{{glm::vec3(0.0f), glm::vec3(1.0f)},
                          {glm::vec3(10.0f, 0.0f, 0.0f), glm::vec3(11.0f, 1.0f, 1.0f)}};
    check_both(two);
    bvh = build_bvh(two);
    ASSERT_EQ(bvh.nodes.size(), 3u);
    EXPECT_EQ(bvh.depth, 2u);
    EXPECT_NEAR(bvh.sah_cost, 1.0f + 12.0f / 46.0f, 1e-6f);
    // Two coincident boxes: splitting cannot shrink anything (1 + 2 > 2), so SAH keeps a leaf.
    std::vector<Aabb> twin{one[0], one[0]};
    check_both(twin);
    EXPECT_EQ(build_bvh(twin).nodes.size(), 1u);
}

TEST(Bvh, DegenerateInputs) {
    // 1000 identical boxes: every centroid coincides, so no SAH plane exists; the builder must
    // still terminate with bounded leaves (it halves the index range).
    std::vector<Aabb> same_box(1000, Aabb{glm::vec3(0.5f), glm::vec3(2.0f)});
    check_both(same_box);
    BvhOptions big;
    big.max_leaf = 1000; // the 31 cap must hold even here
    check_both(same_box, big);

    // Point boxes, scattered and all on one line (a root of zero area).
    std::vector<Aabb> points, line;
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 3000; ++i) {
        glm::vec3 p(u(rng), u(rng), u(rng));
        points.push_back({p, p});
        glm::vec3 q(u(rng), 0.0f, 0.0f);
        line.push_back({q, q});
    }
    check_both(points);
    check_both(line);
    // All points at one spot: zero area and zero centroid extent at once.
    check_both(std::vector<Aabb>(777, Aabb{glm::vec3(3.0f), glm::vec3(3.0f)}));

    // Flat boxes: triangles in the plane z = 0, and a stack of coplanar identical quads.
    std::vector<Aabb> flat = random_triangles(3000, 0.02f, 9);
    for (Aabb& b : flat) b.lo.z = b.hi.z = 0.0f;
    check_both(flat);
    std::vector<Aabb> quads(500, Aabb{glm::vec3(0.0f), glm::vec3(1.0f, 1.0f, 0.0f)});
    check_both(quads);
}

TEST(Bvh, DepthStaysWithinGpuStack) {
    // Exponentially spaced boxes, each twice the size of the previous (x_i = 2^(i/400)): at every
    // level the binned SAH peels a thin slice of the largest boxes off the dense rest, so without
    // the depth guard the tree goes hundreds of levels deep. The guard must keep it <= 64.
    std::vector<Aabb> prims;
    for (int i = 0; i < 100000; ++i) {
        float x = std::exp2(static_cast<float>(i) / 400.0f - 125.0f);
        prims.push_back({glm::vec3(x, 0.0f, 0.0f), glm::vec3(2.0f * x, 1.0f, 1.0f)});
    }
    check_both(prims);
    Bvh bvh = build_bvh(prims);
    EXPECT_LE(bvh.depth, gpu::BVH_STACK_SIZE);
    std::printf("pathological input: depth %u\n", bvh.depth);
}

TEST(Bvh, SahIsNoWorseThanMedian) {
    // Binned SAH greedily minimises the very cost sah_cost() measures, choosing among planes that
    // include (close to) the median one, so on realistic input it must not lose to the median.
    std::vector<std::pair<std::string, std::vector<Aabb>>> inputs;
    inputs.emplace_back("random small", random_triangles(20000, 0.01f, 10));
    inputs.emplace_back("random large", random_triangles(5000, 0.1f, 11));
    inputs.emplace_back("sphere", sphere_triangles(60, 120));
    inputs.emplace_back("terrain", terrain_triangles(100));
    inputs.emplace_back("clustered", clustered_triangles(12));
    for (const auto& [name, prims] : inputs) {
        BvhOptions sah, median;
        median.split = BvhSplit::Median;
        float c_sah = build_bvh(prims, sah).sah_cost;
        float c_median = build_bvh(prims, median).sah_cost;
        EXPECT_LE(c_sah, c_median) << name;
        std::printf("%-13s SAH cost %8.3f, median %8.3f\n", name.c_str(), c_sah, c_median);
    }
}

TEST(Bvh, SahCostOfHandBuiltTree) {
    // Root [0,2]x[0,1]x[0,1], area 2 * (2*1 + 1*1 + 1*2) = 10, with two leaves: [0,1]^3 (area 6,
    // 1 primitive) and [1,2]x[0,1]x[0,1] (area 6, 2 primitives). With C_trav = 2, C_isect = 3:
    // 2 * 10/10 + 3 * 1 * 6/10 + 3 * 2 * 6/10 = 2 + 1.8 + 3.6 = 7.4.
    Bvh bvh;
    bvh.nodes = {{glm::vec3(0.0f), 1, glm::vec3(2.0f, 1.0f, 1.0f), 0},
                 {glm::vec3(0.0f), 0, glm::vec3(1.0f), 1},
                 {glm::vec3(1.0f, 0.0f, 0.0f), 1, glm::vec3(2.0f, 1.0f, 1.0f), 2}};
    bvh.prim_index = {0, 1, 2};
    BvhOptions o;
    o.traversal_cost = 2.0f;
    o.intersection_cost = 3.0f;
    EXPECT_NEAR(sah_cost(bvh, o), 7.4f, 1e-5f);
    // Default constants: 1 + 0.6 + 1.2 = 2.8.
    EXPECT_NEAR(sah_cost(bvh), 2.8f, 1e-5f);
}

bool same_node(const gpu::BvhNode& a, const gpu::BvhNode& b) {
    return a.lo == b.lo && a.hi == b.hi && a.left_first == b.left_first && a.count == b.count;
}

TEST(Bvh, TheTreeIsTheSameOnAnyNumberOfThreads) {
    // Subtrees of 8192 primitives or more may be built on threads of their own (bvh.cpp), into
    // reserved regions that are compacted afterwards; the nodes must come out as one thread lays
    // them down, whatever the count, or the images would depend on the machine. Inputs large
    // enough to split across threads: random, a sphere, a sphere beside a flat ground of two
    // triangles (the root's split one-sided, like the race's displaced scene), the depth guard's
    // pathological spacing (median splits below it), and 20,000 identical boxes (index halving).
    std::vector<std::pair<std::string, std::vector<Aabb>>> inputs;
    inputs.emplace_back("random", random_triangles(60000, 0.01f, 3));
    inputs.emplace_back("sphere", sphere_triangles(120, 200));
    std::vector<Aabb> ground = sphere_triangles(100, 100);
    ground.push_back({glm::vec3(-50.0f, -1.0f, -50.0f), glm::vec3(50.0f, -1.0f, 50.0f)});
    ground.push_back({glm::vec3(-50.0f, -1.0f, -50.0f), glm::vec3(50.0f, -1.0f, 50.0f)});
    inputs.emplace_back("sphere on a ground", ground);
    std::vector<Aabb> spaced;
    for (int i = 0; i < 40000; ++i) {
        float x = std::exp2(static_cast<float>(i) / 400.0f - 60.0f);
        spaced.push_back({glm::vec3(x, 0.0f, 0.0f), glm::vec3(2.0f * x, 1.0f, 1.0f)});
    }
    inputs.emplace_back("exponentially spaced", spaced);
    inputs.emplace_back("identical", std::vector<Aabb>(20000, Aabb{glm::vec3(0.0f), glm::vec3(1.0f)}));
    for (const auto& [name, prims] : inputs) {
        for (BvhSplit split : {BvhSplit::Sah, BvhSplit::Median}) {
            SCOPED_TRACE(name + (split == BvhSplit::Sah ? ", SAH" : ", median"));
            BvhOptions one;
            one.split = split;
            one.threads = 1;
            const Bvh serial = build_bvh(prims, one);
            ASSERT_TRUE(valid_tree(serial, prims, 4));
            for (int threads : {2, 3, 8}) {
                SCOPED_TRACE(std::to_string(threads) + " threads");
                BvhOptions many = one;
                many.threads = threads;
                const Bvh parallel = build_bvh(prims, many);
                ASSERT_EQ(parallel.nodes.size(), serial.nodes.size());
                size_t differ = 0;
                for (size_t i = 0; i < serial.nodes.size(); ++i)
                    differ += !same_node(parallel.nodes[i], serial.nodes[i]);
                EXPECT_EQ(differ, 0u) << "nodes differ";
                EXPECT_EQ(parallel.prim_index, serial.prim_index);
                EXPECT_EQ(parallel.depth, serial.depth);
            }
        }
    }
}

TEST(Bvh, BuildTimePrinted) {
    // Speed is measured, not asserted: a loaded CI machine must not fail this.
    std::vector<Aabb> prims = random_triangles(100000, 0.005f, 13);
    Bvh bvh = build_bvh(prims);
    EXPECT_GT(bvh.build_seconds, 0.0);
    BvhOptions one;
    one.threads = 1;
    Bvh serial = build_bvh(prims, one);
    std::printf("100k random triangles: %.1f ms (%.1f ms on one thread), %zu nodes, depth %u, "
                "SAH cost %.3f\n",
                1e3 * bvh.build_seconds, 1e3 * serial.build_seconds, bvh.nodes.size(), bvh.depth,
                bvh.sah_cost);
}

} // namespace
} // namespace drt
