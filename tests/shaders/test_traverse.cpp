// Shader unit tests of shaders/bvh.glsl: closest-hit traversal finds the same primitive at the
// same t as a brute-force loop over every primitive (the same intersection code, so the same
// floats), and any-hit traversal agrees with it about occlusion.
#include "harness.h"
#include "test_layout.h"

#include "traverse_spv.h"

#include <algorithm>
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

// Rays that leave a floor in the plane y = 0 keep their origins in it (integrate.glsl
// offset_ray: a coordinate 0 has no rounding error to offset by), on the faces of the floor's
// flat boxes, which the box test then leaves (intersect.glsl): the same hits as brute force,
// for rays leaving the floor up and down, past blockers above and below it, and for rays from
// above that come down onto it (flat boxes crossed at t > 0, which the widened far end keeps).
TEST(ShaderTraverse, RaysLeavingAFloorAtZeroMatchBruteForce) {
    Scene scene;
    scene.materials.push_back(Material{});
    const int n = 12; // a 12 x 12 checker of cells 0.5 wide, two triangles each
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            auto p = [&](int di, int dj) {
                return glm::vec3(-3.0f + 0.5f * float(i + di), 0.0f, -3.0f + 0.5f * float(j + dj));
            };
            Triangle a, b;
            a.p[0] = p(0, 1), a.p[1] = p(1, 1), a.p[2] = p(1, 0);
            b.p[0] = p(0, 1), b.p[1] = p(1, 0), b.p[2] = p(0, 0);
            scene.triangles.push_back(a);
            scene.triangles.push_back(b);
        }
    Scene blockers = random_scene(300, 0, 21);
    for (Triangle& t : blockers.triangles) // above the floor, and some below it
        for (glm::vec3& p : t.p) p = glm::vec3(3.0f * p.x, 1.2f * p.y + 0.3f, 3.0f * p.z);
    scene.triangles.insert(scene.triangles.end(), blockers.triangles.begin(),
                           blockers.triangles.end());
    FlatScene flat = flatten(scene);
    ASSERT_FALSE(flat.triangles_listed);
    std::vector<uint32_t> floor; // the floor's triangles as flatten() numbered them
    for (uint32_t k = 0; k < flat.triangles.size(); ++k) {
        const auto& t = flat.triangles[k];
        if (t.p0.y == 0.0f && t.p1.y == 0.0f && t.p2.y == 0.0f) floor.push_back(k);
    }
    ASSERT_EQ(floor.size(), size_t(2 * n * n));

    std::mt19937 rng(22);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), unit(0.0f, 1.0f);
    const int rays = 20000;
    std::vector<gpu::TraverseCase> cases(rays);
    for (int i = 0; i < rays; ++i) {
        glm::vec3 d = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
        float t_max = i % 4 == 0 ? 1.0f : 1e30f;
        if (i % 5 == 4) { // from above, down onto the floor
            glm::vec3 o(2.5f * u(rng), 0.05f + 2.0f * unit(rng), 2.5f * u(rng));
            glm::vec3 target(2.9f * u(rng), 0.0f, 2.9f * u(rng));
            cases[i] = {glm::vec4(o, t_max), glm::vec4(glm::normalize(target - o), 0),
                        glm::uvec4(0)};
            continue;
        }
        uint32_t k = floor[rng() % floor.size()];
        const auto& t = flat.triangles[k];
        float a = unit(rng), b = unit(rng) * (1.0f - a);
        glm::vec3 o = t.p0 + a * (t.p1 - t.p0) + b * (t.p2 - t.p0); // y is exactly 0
        cases[i] = {glm::vec4(o, t_max), glm::vec4(d, 0), glm::uvec4(k + 1, 0, 0, 0)};
    }
    auto res = run_cases<gpu::TraverseResult>(DRT_SPIRV(traverse_spv), cases, rays, &flat);
    int hits = 0, floor_hits = 0;
    for (int i = 0; i < rays; ++i) {
        ASSERT_EQ(res[i].bvh_prim, res[i].brute_prim) << "ray " << i;
        ASSERT_EQ(res[i].bvh_t, res[i].brute_t) << "ray " << i;
        ASSERT_EQ(res[i].occluded, res[i].brute_prim != gpu::NONE ? 1u : 0u) << "ray " << i;
        hits += res[i].bvh_prim != gpu::NONE;
        floor_hits += res[i].bvh_prim != gpu::NONE &&
                      std::find(floor.begin(), floor.end(), res[i].bvh_prim) != floor.end();
    }
    EXPECT_GT(hits, rays / 10);
    EXPECT_LT(hits, rays);
    EXPECT_GT(floor_hits, rays / 10); // of the fifth that come from above, more than half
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
