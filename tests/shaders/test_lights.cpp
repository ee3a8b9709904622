// Shader unit tests of shaders/lights.glsl: a quad light's map of the unit square
// (quad_barycentrics) is the one affine map of the parallelogram, whichever vertex each of its
// triangles starts at, and it names the triangle each point lies on.
#include "harness.h"
#include "test_layout.h"

#include "lights_spv.h"

#include <array>

namespace drt::test {
namespace {

using glm::vec3;

TEST(ShaderLights, AQuadMapsTheSquareAffinelyWhicheverVertexItsTrianglesStartAt) {
    // A tilted parallelogram a, b, c, d (a + c = b + d) as (a, b, c) and (a, c, d), which share
    // its long diagonal a -> c: the corners are b and d. Its map must be b + x (c - b) + y (a - b)
    // for every rotation of either triangle's vertex order (each keeps its winding).
    const vec3 a(0, 0, 0), b(2, 0, 0.5f), c(2.5f, 1, 0.5f), d(0.5f, 1, 0);
    const std::array<vec3, 3> first = {a, b, c}, second = {a, c, d};
    for (uint32_t r = 0; r < 3; ++r)
        for (uint32_t q = 0; q < 3; ++q) {
            Scene s;
            Material plain, glow;
            glow.emission = vec3(1.0f);
            s.materials = {plain, glow};
            auto add = [&](const std::array<vec3, 3>& v, uint32_t rot, uint32_t material) {
                Triangle t;
                for (uint32_t k = 0; k < 3; ++k) t.p[k] = v[(k + rot) % 3];
                t.n[0] = t.n[1] = t.n[2] = vec3(0, 0, 1);
                t.material = material;
                s.triangles.push_back(t);
            };
            // Plain triangles around it, enough for a tree, so that flatten() renumbers.
            for (int i = 0; i < 12; ++i) {
                const vec3 o(float(i % 4) * 4.0f - 6.0f, float(i / 4) * 4.0f - 6.0f, -1.0f);
                add({o, o + vec3(1, 0, 0), o + vec3(0, 1, 0)}, 0, 0);
                if (i == 5) add(first, r, 1), add(second, q, 1);
            }
            FlatScene flat = flatten(s);
            ASSERT_EQ(flat.lights.size(), 1u);
            ASSERT_EQ(flat.lights[0].kind, gpu::LIGHT_QUAD);
            std::vector<gpu::QuadCase> cases;
            for (uint32_t j = 0; j <= 16; ++j)
                for (uint32_t i = 0; i <= 16; ++i)
                    cases.push_back({glm::vec2(std::min(i / 16.0f, 0.99999994f),
                                               std::min(j / 16.0f, 0.99999994f)),
                                     0u, 0u});
            auto res =
                run_cases<gpu::QuadResult>(DRT_SPIRV(lights_spv), cases, cases.size(), &flat);
            for (size_t k = 0; k < cases.size(); ++k) {
                const glm::vec2 u = cases[k].u;
                const vec3 want = b + u.x * (c - b) + u.y * (a - b);
                EXPECT_LT(glm::length(res[k].point - want), 1e-5f)
                    << "u (" << u.x << ", " << u.y << ") rotations " << r << ", " << q;
                // The lower-left half lies on the triangle with b, the rest on the one with d.
                const gpu::Triangle& t = flat.triangles[res[k].prim];
                const vec3 corner = u.x + u.y <= 1.0f ? b : d;
                EXPECT_TRUE(t.p0 == corner || t.p1 == corner || t.p2 == corner)
                    << "u (" << u.x << ", " << u.y << ") rotations " << r << ", " << q;
            }
        }
}

} // namespace
} // namespace drt::test
