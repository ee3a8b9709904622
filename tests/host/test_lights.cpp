// test_lights.cpp — the area-light table (host/render/lights.cpp): the two triangles of a quad
// become one LIGHT_QUAD, and only triangles that make a quad (one material and motion, equal
// areas, an edge shared bit for bit and met the other way round); flatten() keeps a quad's
// triangles and corners through its renumbering.
#include "render/flatten.h"
#include "render/lights.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace drt {
namespace {

using glm::vec3;

Triangle tri(vec3 a, vec3 b, vec3 c, uint32_t material) {
    Triangle t;
    t.p[0] = a, t.p[1] = b, t.p[2] = c;
    t.n[0] = t.n[1] = t.n[2] = glm::normalize(glm::cross(b - a, c - a));
    t.material = material;
    return t;
}

// Materials [plain, glow, glow too (the same values, another material)].
Scene lit() {
    Scene s;
    Material plain, glow;
    glow.emission = vec3(1.0f);
    s.materials = {plain, glow, glow};
    return s;
}

// The quad (a, b, c, d), counter-clockwise, as (a, b, c) and (a, c, d): they share a -> c.
void add_quad(Scene& s, vec3 a, vec3 b, vec3 c, vec3 d, uint32_t m0, uint32_t m1) {
    s.triangles.push_back(tri(a, b, c, m0));
    s.triangles.push_back(tri(a, c, d, m1));
}

std::vector<gpu::AreaLight> lights_of(const Scene& s) {
    GeometryTable g = pack_geometry(s, false);
    return pack_area_lights(s, g);
}

TEST(QuadLights, TheTwoHalvesOfAQuadAreOneLight) {
    Scene s = lit();
    add_quad(s, vec3(0, 0, 0), vec3(2, 0, 0), vec3(2, 1, 0), vec3(0, 1, 0), 1, 1);
    GeometryTable g = pack_geometry(s, false);
    std::vector<gpu::AreaLight> lights = pack_area_lights(s, g);
    ASSERT_EQ(lights.size(), 1u);
    EXPECT_EQ(lights[0].kind, gpu::LIGHT_QUAD);
    EXPECT_EQ(lights[0].prim, 0u);
    EXPECT_EQ(lights[0].partner, 1u);
    // (a, b, c) and (a, c, d) share a -> c: the corners are b (vertex 1) and d (vertex 2).
    EXPECT_EQ(lights[0].corners, 1u | 2u << 2);
    EXPECT_EQ(lights[0].pick_probability, 1.0f);
    EXPECT_EQ(lights[0].cdf, 1.0f);
    EXPECT_EQ(g.triangles[0].light, 0u);
    EXPECT_EQ(g.triangles[1].light, 0u);
}

TEST(QuadLights, OnlyTrianglesThatMakeAQuadArePaired) {
    const vec3 a(0, 0, 0), b(2, 0, 0), c(2, 1, 0), d(0, 1, 0);
    auto kinds = [](const Scene& s) {
        std::vector<uint32_t> k;
        for (const gpu::AreaLight& l : lights_of(s)) k.push_back(l.kind);
        return k;
    };
    const std::vector<uint32_t> two = {gpu::LIGHT_TRIANGLE, gpu::LIGHT_TRIANGLE};
    Scene quad = lit();
    add_quad(quad, a, b, c, d, 1, 1);
    EXPECT_EQ(kinds(quad), std::vector<uint32_t>{gpu::LIGHT_QUAD});
    Scene materials = lit(); // equal emission, but two materials
    add_quad(materials, a, b, c, d, 1, 2);
    EXPECT_EQ(kinds(materials), two);
    Scene kite = lit(); // d pulled out: the halves' areas differ
    add_quad(kite, a, b, c, vec3(-1, 2, 0), 1, 1);
    EXPECT_EQ(kinds(kite), two);
    Scene flipped = lit(); // the second wound the other way: it meets the edge a -> c too
    flipped.triangles = {tri(a, b, c, 1), tri(a, d, c, 1)};
    EXPECT_EQ(kinds(flipped), two);
    Scene corner = lit(); // a vertex in common, no edge
    corner.triangles = {tri(a, b, c, 1), tri(a, vec3(-1, 0, 0), vec3(-1, -2, 0), 1)};
    EXPECT_EQ(kinds(corner), two);
    Scene moving = lit(); // one half moves
    add_quad(moving, a, b, c, d, 1, 1);
    moving.motions.push_back({{0.0f, 1.0f}, {glm::mat4(1.0f), glm::mat4(1.0f)}});
    moving.triangles[1].motion = 0;
    EXPECT_EQ(kinds(moving), two);
    Scene dark = lit(); // the first half does not emit: the other stays a triangle
    add_quad(dark, a, b, c, d, 0, 1);
    EXPECT_EQ(kinds(dark), std::vector<uint32_t>{gpu::LIGHT_TRIANGLE});
}

TEST(QuadLights, AGridOfQuadsPairsEachAcrossItsDiagonal) {
    // A 3 x 3 grid of unit cells: every triangle also shares its two short edges with the next
    // cells' triangles (of equal area), so only the longest edge first pairs each cell's two.
    Scene s = lit();
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            vec3 o(float(i), float(j), 0.0f);
            add_quad(s, o, o + vec3(1, 0, 0), o + vec3(1, 1, 0), o + vec3(0, 1, 0), 1, 1);
        }
    std::vector<gpu::AreaLight> lights = lights_of(s);
    ASSERT_EQ(lights.size(), 9u);
    for (const gpu::AreaLight& l : lights) {
        ASSERT_EQ(l.kind, gpu::LIGHT_QUAD);
        EXPECT_EQ(l.partner, l.prim + 1) << "the two halves of one cell";
        EXPECT_FLOAT_EQ(l.pick_probability, 1.0f / 9.0f);
    }
}

TEST(QuadLights, FlattenKeepsAQuadsTrianglesAndCornersThroughItsRenumbering) {
    // Quads scattered in a shuffled order among plain triangles, enough for a tree, so that
    // flatten() renumbers the triangles into leaf order.
    Scene s = lit();
    for (uint32_t i = 0; i < 24; ++i) {
        const float x = float((i * 7u) % 24) * 3.0f;
        if (i % 3 == 0)
            add_quad(s, vec3(x, 0, 0), vec3(x + 1, 0, 0), vec3(x + 1, 0, 2), vec3(x, 0, 2), 1, 1);
        else
            s.triangles.push_back(tri(vec3(x, 1, 0), vec3(x + 1, 1, 0), vec3(x, 2, 0), 0));
    }
    FlatScene flat = flatten(s);
    ASSERT_EQ(flat.lights.size(), 8u);
    std::set<uint32_t> seen;
    for (uint32_t l = 0; l < flat.lights.size(); ++l) {
        const gpu::AreaLight& light = flat.lights[l];
        ASSERT_EQ(light.kind, gpu::LIGHT_QUAD);
        const gpu::Triangle& t0 = flat.triangles[light.prim];
        const gpu::Triangle& t1 = flat.triangles[light.partner];
        EXPECT_EQ(t0.light, l);
        EXPECT_EQ(t1.light, l);
        seen.insert(light.prim), seen.insert(light.partner);
        // Each corner is the vertex its partner lacks; the other two are the partner's too.
        auto vertex = [](const gpu::Triangle& t, uint32_t k) {
            return k == 0 ? t.p0 : k == 1 ? t.p1 : t.p2;
        };
        auto has = [&](const gpu::Triangle& t, vec3 p) {
            return t.p0 == p || t.p1 == p || t.p2 == p;
        };
        const uint32_t c0 = light.corners & 3u, c1 = (light.corners >> 2) & 3u;
        EXPECT_FALSE(has(t1, vertex(t0, c0)));
        EXPECT_FALSE(has(t0, vertex(t1, c1)));
        EXPECT_EQ(vertex(t0, (c0 + 1) % 3), vertex(t1, (c1 + 2) % 3));
        EXPECT_EQ(vertex(t0, (c0 + 2) % 3), vertex(t1, (c1 + 1) % 3));
    }
    EXPECT_EQ(seen.size(), 16u);
}

} // namespace
} // namespace drt
