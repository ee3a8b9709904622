// test_flatten.cpp — flatten() (host/render/flatten.cpp) numbers the triangles in the order
// the BVH's leaves name them, so that the traversal of a tree of triangles reads no primitive
// index (shaders/bvh.glsl, TREE_OF_TRIANGLES). Every table by triangle must follow: the
// triangle records, shading normals, UVs and colours, and the area lights' triangles.
#include "render/flatten.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace drt {
namespace {

// n small triangles scattered along a line in a shuffled order (so that leaf order differs
// from input order), each with its own UV marking its input index; every seventh emits.
Scene scattered(uint32_t n, uint32_t spheres) {
    Scene s;
    Material plain, glow;
    glow.emission = glm::vec3(1.0f);
    s.materials = {plain, glow};
    for (uint32_t i = 0; i < n; ++i) {
        const float x = float((i * 37u) % n); // a permutation of 0 .. n-1 for n prime to 37
        Triangle t;
        t.p[0] = glm::vec3(x, 0, 0), t.p[1] = glm::vec3(x + 0.5f, 0, 0);
        t.p[2] = glm::vec3(x, 0.5f, float(i % 3));
        t.n[0] = t.n[1] = t.n[2] = glm::normalize(glm::vec3(0, float(i), 1));
        t.has_normals = true;
        t.material = i % 7 == 0 ? 1 : 0;
        TriangleAttributes a;
        a.uv[0][0] = glm::vec2(float(i), 0.0f);
        t.attributes = uint32_t(s.attributes.size());
        s.attributes.push_back(a);
        s.triangles.push_back(t);
    }
    for (uint32_t j = 0; j < spheres; ++j) {
        Sphere sp;
        sp.center = glm::vec3(float(j) * 3.0f, 5.0f, 0.0f);
        sp.radius = 0.5f;
        s.spheres.push_back(sp);
    }
    return s;
}

// The input index of flat triangle k, from the UV it carries.
uint32_t input_of(const FlatScene& f, uint32_t k) { return uint32_t(f.uvs[k].c0.x); }

void expect_tables_follow(const Scene& s, const FlatScene& f) {
    const uint32_t n = uint32_t(s.triangles.size());
    ASSERT_EQ(f.triangles.size(), n);
    ASSERT_EQ(f.normals.size(), n);
    ASSERT_EQ(f.uvs.size(), n);
    std::set<uint32_t> seen;
    for (uint32_t k = 0; k < n; ++k) {
        const uint32_t i = input_of(f, k);
        ASSERT_LT(i, n);
        seen.insert(i);
        const Triangle& t = s.triangles[i];
        EXPECT_EQ(f.triangles[k].p0, t.p[0]) << k;
        EXPECT_EQ(f.triangles[k].p2, t.p[2]) << k;
        EXPECT_EQ(f.triangles[k].material, t.material) << k;
        EXPECT_EQ(glm::vec3(f.normals[k].n1), t.n[1]) << k;
        // Emitters keep their light, and the light names them back.
        if (t.material == 1) {
            ASSERT_NE(f.triangles[k].light, gpu::NONE) << k;
            EXPECT_EQ(f.lights[f.triangles[k].light].prim, k);
        } else {
            EXPECT_EQ(f.triangles[k].light, gpu::NONE) << k;
        }
    }
    EXPECT_EQ(seen.size(), n) << "a permutation";
}

TEST(Flatten, TrianglesAreNumberedInLeafOrder) {
    const Scene s = scattered(101, 0);
    const FlatScene f = flatten(s);
    ASSERT_EQ(f.prim_index.size(), 101u);
    for (uint32_t k = 0; k < 101; ++k) EXPECT_EQ(f.prim_index[k], k) << "the identity";
    bool moved = false;
    for (uint32_t k = 0; k < 101; ++k) moved |= input_of(f, k) != k;
    EXPECT_TRUE(moved) << "the scene should exercise a reordering";
    expect_tables_follow(s, f);
    EXPECT_EQ(f.lights.size(), 15u); // 0, 7, ..., 98
}

TEST(Flatten, ListedSpheresLeaveATreeOfTrianglesInLeafOrder) {
    const Scene s = scattered(101, 3);
    const FlatScene f = flatten(s);
    ASSERT_TRUE(f.spheres_listed);
    ASSERT_EQ(f.prim_index.size(), 101u);
    for (uint32_t k = 0; k < 101; ++k) EXPECT_EQ(f.prim_index[k], k);
    expect_tables_follow(s, f);
}

TEST(Flatten, ATreeOfBothKindsKeepsItsIndexRenumbered) {
    const Scene s = scattered(101, gpu::SPHERE_LIST_MAX + 1);
    const FlatScene f = flatten(s);
    ASSERT_FALSE(f.spheres_listed);
    const uint32_t n = 101 + gpu::SPHERE_LIST_MAX + 1;
    ASSERT_EQ(f.prim_index.size(), n);
    // Triangles appear in the index in increasing order, spheres keep their ids after them.
    uint32_t next = 0;
    std::set<uint32_t> spheres;
    for (uint32_t p : f.prim_index) {
        if (p < 101) EXPECT_EQ(p, next++);
        else spheres.insert(p);
    }
    EXPECT_EQ(next, 101u);
    EXPECT_EQ(spheres.size(), gpu::SPHERE_LIST_MAX + 1);
    expect_tables_follow(s, f);
}

} // namespace
} // namespace drt
