// Shader unit tests of shaders/bvh.glsl: closest-hit traversal finds the same primitive at the
// same t as a brute-force loop over every primitive (the same intersection code, so the same
// floats), and any-hit traversal agrees with it about occlusion.
#include "harness.h"
#include "test_layout.h"

#include "traverse_spv.h"

#include <cstdlib>
#include <random>

namespace drt::test {
namespace {

Scene random_scene(int triangles, int spheres, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), small(-0.15f, 0.15f);
    Scene s;
    s.materials.push_back(Material{});
    for (int i = 0; i < triangles; ++i) {
        Triangle t;
        glm::vec3 c(u(rng), u(rng), u(rng));
        for (auto& p : t.p) p = c + glm::vec3(small(rng), small(rng), small(rng));
        s.triangles.push_back(t);
    }
    for (int i = 0; i < spheres; ++i)
        s.spheres.push_back({glm::vec3(u(rng), u(rng), u(rng)), 0.02f + 0.1f * (u(rng) + 1), 0, 0});
    return s;
}

void check_against_brute_force(const Scene& scene, unsigned seed) {
    FlatScene flat = flatten(scene);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const int n = 10000;
    std::vector<gpu::TraverseCase> cases(n);
    for (int i = 0; i < n; ++i) {
        glm::vec3 o = 2.0f * glm::vec3(u(rng), u(rng), u(rng));
        glm::vec3 d = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) * 0.5f - o);
        float t_max = i % 3 == 0 ? 1.5f : 1e30f; // some rays are short: any-hit must respect it
        cases[i] = {glm::vec4(o, t_max), glm::vec4(d, 0)};
    }
    auto res = run_cases<gpu::TraverseResult>(DRT_SPIRV(traverse_spv), cases, n, &flat);
    int hits = 0;
    for (int i = 0; i < n; ++i) {
        ASSERT_EQ(res[i].bvh_prim, res[i].brute_prim) << "ray " << i;
        ASSERT_EQ(res[i].bvh_t, res[i].brute_t) << "ray " << i;
        ASSERT_EQ(res[i].occluded, res[i].brute_prim != gpu::NONE ? 1u : 0u) << "ray " << i;
        hits += res[i].bvh_prim != gpu::NONE;
    }
    EXPECT_GT(hits, n / 10);
    EXPECT_LT(hits, n);
}

TEST(ShaderTraverse, TrianglesMatchBruteForce) { check_against_brute_force(random_scene(2000, 0, 1), 2); }

TEST(ShaderTraverse, TrianglesAndSpheresMatchBruteForce) {
    check_against_brute_force(random_scene(800, 60, 3), 4);
}

// At most SPHERE_LIST_MAX spheres stay out of the tree and are tested one by one before it
// (bvh.glsl): the same hits as the brute-force loop, with triangles and alone.
TEST(ShaderTraverse, ListedSpheresAndTrianglesMatchBruteForce) {
    Scene scene = random_scene(800, gpu::SPHERE_LIST_MAX, 5);
    ASSERT_TRUE(flatten(scene).spheres_listed);
    check_against_brute_force(scene, 6);
}

TEST(ShaderTraverse, ListedSpheresAloneMatchBruteForce) {
    Scene scene = random_scene(0, 12, 7);
    FlatScene flat = flatten(scene);
    ASSERT_TRUE(flat.spheres_listed);
    EXPECT_EQ(flat.prim_index.size(), 0u); // no tree at all
    check_against_brute_force(scene, 8);
}

// A few triangles beside the listed spheres are listed too: no tree at all.
TEST(ShaderTraverse, ListedTrianglesAndSpheresMatchBruteForce) {
    Scene scene = random_scene(gpu::TRIANGLE_LIST_MAX, 6, 13);
    FlatScene flat = flatten(scene);
    ASSERT_TRUE(flat.triangles_listed);
    EXPECT_EQ(flat.prim_index.size(), 0u);
    check_against_brute_force(scene, 14);
}

// And a few triangles with no sphere at all: listed, no tree.
TEST(ShaderTraverse, ListedTrianglesAloneMatchBruteForce) {
    Scene scene = random_scene(gpu::TRIANGLE_LIST_MAX, 0, 15);
    for (Triangle& t : scene.triangles) { // grown 5x about their centres: enough rays hit them
        const glm::vec3 c = (t.p[0] + t.p[1] + t.p[2]) / 3.0f;
        for (glm::vec3& p : t.p) p = c + 5.0f * (p - c);
    }
    FlatScene flat = flatten(scene);
    ASSERT_TRUE(flat.triangles_listed);
    EXPECT_EQ(flat.prim_index.size(), 0u);
    check_against_brute_force(scene, 16);
    ::setenv("DRT_ALL_FEATURES", "1", 1); // the sphere code in as well, with no sphere
    check_against_brute_force(scene, 17);
    ::unsetenv("DRT_ALL_FEATURES");
}

// With every feature forced (DRT_ALL_FEATURES) the triangle code stays in beside listed spheres
// and an empty tree (which traverse() must then leave alone: its root box is inverted).
TEST(ShaderTraverse, ListedSpheresAloneMatchBruteForceWithEveryFeatureForced) {
    ::setenv("DRT_ALL_FEATURES", "1", 1);
    check_against_brute_force(random_scene(0, 12, 11), 12);
    ::unsetenv("DRT_ALL_FEATURES");
}

// More spheres than the list takes, and no triangle: a tree of spheres, the triangle code out.
TEST(ShaderTraverse, SpheresAloneInTheTreeMatchBruteForce) {
    Scene scene = random_scene(0, 80, 9);
    ASSERT_FALSE(flatten(scene).spheres_listed);
    check_against_brute_force(scene, 10);
}

TEST(ShaderTraverse, EmptySceneIsAlwaysMissed) {
    Scene empty;
    FlatScene flat = flatten(empty);
    std::vector<gpu::TraverseCase> cases(64, {glm::vec4(0, 0, 0, 1e30f), glm::vec4(0, 0, -1, 0)});
    auto res = run_cases<gpu::TraverseResult>(DRT_SPIRV(traverse_spv), cases, 64, &flat);
    for (auto& r : res) {
        EXPECT_EQ(r.bvh_prim, gpu::NONE);
        EXPECT_EQ(r.occluded, 0u);
    }
}

} // namespace
} // namespace drt::test
