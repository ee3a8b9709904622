// Shader unit tests of shaders/intersect.glsl against double-precision C++ references:
// random ray-triangle and ray-sphere cases (hit agreement, t, barycentrics), and
// watertightness of the triangle test (a closed mesh is never missed from inside; rays aimed
// exactly at shared edges and vertices never slip through).
#include "harness.h"
#include "meshes.h"
#include "test_layout.h"

#include "intersect_spv.h"
#include "traverse_spv.h"

#include <cmath>
#include <glm/gtc/constants.hpp>
#include <random>

namespace drt::test {
namespace {

using glm::dvec3;

struct RefHit {
    bool hit = false;
    double t = 0, b1 = 0, b2 = 0;
    double margin = 1e300; // distance of the answer from a decision boundary
    double cosine = 1.0;   // |cos| of the ray with the triangle's normal
};

// Moeller-Trumbore in double: the reference the float watertight test must agree with away
// from edges.
RefHit ref_triangle(dvec3 o, dvec3 d, dvec3 p0, dvec3 p1, dvec3 p2, double t_min, double t_max) {
    RefHit r;
    dvec3 e1 = p1 - p0, e2 = p2 - p0;
    dvec3 pv = glm::cross(d, e2);
    double det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-300) return r;
    dvec3 tv = o - p0;
    double u = glm::dot(tv, pv) / det;
    dvec3 qv = glm::cross(tv, e1);
    double v = glm::dot(d, qv) / det;
    double t = glm::dot(e2, qv) / det;
    r.margin = std::min({u, v, 1 - u - v});
    r.margin = std::min(std::abs(r.margin), std::min(std::abs(t - t_min), std::abs(t - t_max)) / std::max(1.0, std::abs(t)));
    r.hit = u >= 0 && v >= 0 && u + v <= 1 && t > t_min && t < t_max;
    // Float error of t grows as the ray grazes the plane: |cos| between ray and normal.
    r.cosine = std::abs(glm::dot(glm::normalize(glm::cross(e1, e2)), glm::normalize(d)));
    r.t = t;
    r.b1 = u;
    r.b2 = v;
    return r;
}

RefHit ref_sphere(dvec3 o, dvec3 d, dvec3 c, double radius, double t_min, double t_max) {
    RefHit r;
    d = glm::normalize(d);
    dvec3 f = o - c;
    double b = glm::dot(f, d);
    double disc = b * b - (glm::dot(f, f) - radius * radius);
    r.margin = std::abs(disc) / (radius * radius);
    if (disc < 0) return r;
    double s = std::sqrt(disc);
    for (double t : {-b - s, -b + s}) {
        if (t > t_min && t < t_max) {
            r.hit = true;
            r.t = t;
            r.margin = std::min(r.margin, std::abs(t - t_min) / std::max(1.0, std::abs(t)));
            return r;
        }
    }
    return r;
}

TEST(ShaderIntersect, TrianglesMatchDoublePrecision) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
    const int n = 10000;
    std::vector<gpu::IntersectCase> cases(n);
    std::vector<RefHit> ref(n);
    for (int i = 0; i < n; ++i) {
        dvec3 p0(u(rng), u(rng), u(rng)), p1(u(rng), u(rng), u(rng)), p2(u(rng), u(rng), u(rng));
        dvec3 o = 3.0 * dvec3(u(rng), u(rng), u(rng));
        dvec3 target;
        if (i % 2 == 0) { // aimed inside (or near) the triangle: a hit most of the time
            double a = unit(rng), b = unit(rng) * (1 - a);
            target = p0 + a * (p1 - p0) + b * (p2 - p0);
        } else {
            target = dvec3(u(rng), u(rng), u(rng));
        }
        // Round the inputs to float first so both sides see the same ray and triangle.
        glm::vec3 of(o), df(glm::normalize(glm::vec3(target - o)));
        glm::vec3 q0(p0), q1(p1), q2(p2);
        float t_max = (i % 5 == 0) ? 2.0f : 1e30f;
        cases[i] = {glm::vec4(of, 0), glm::vec4(df, 0), glm::vec4(q0, 0), glm::vec4(q1, 0),
                    glm::vec4(q2, 0), gpu::CASE_TRIANGLE, 0.0f, t_max, 0};
        ref[i] = ref_triangle(of, df, q0, q1, q2, 0.0, t_max);
    }
    auto res = run_cases<gpu::IntersectResult>(DRT_SPIRV(intersect_spv), cases, n);
    int hits = 0, checked = 0;
    for (int i = 0; i < n; ++i) {
        if (ref[i].margin < 1e-4) continue; // too close to an edge for float to be held to double
        ++checked;
        ASSERT_EQ(bool(res[i].hit), ref[i].hit) << "case " << i;
        if (!ref[i].hit) continue;
        ++hits;
        // Float inputs of size ~3 carry errors of ~3 * 2^-24; the plane solve divides them by
        // |cos| (grazing rays are ill-conditioned in any precision).
        double tol = 64 * 6e-8 * 4.0 / std::max(ref[i].cosine, 1e-3);
        EXPECT_NEAR(res[i].t, ref[i].t, tol * std::max(1.0, ref[i].t)) << "case " << i;
        EXPECT_NEAR(res[i].b1, ref[i].b1, std::max(1e-4, tol)) << "case " << i;
        EXPECT_NEAR(res[i].b2, ref[i].b2, std::max(1e-4, tol)) << "case " << i;
    }
    EXPECT_GT(checked, 9500);
    EXPECT_GT(hits, 2000); // both outcomes are well represented
}

TEST(ShaderIntersect, SpheresMatchDoublePrecision) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
    const int n = 10000;
    std::vector<gpu::IntersectCase> cases(n);
    std::vector<RefHit> ref(n);
    int inside = 0, far = 0, grazing = 0;
    for (int i = 0; i < n; ++i) {
        dvec3 c(u(rng), u(rng), u(rng));
        double radius = 0.1 + unit(rng);
        dvec3 o, d(u(rng), u(rng), u(rng));
        switch (i % 4) {
        case 0: // inside: always one hit, the far root
            o = c + 0.9 * radius * glm::normalize(dvec3(u(rng), u(rng), u(rng))) * unit(rng);
            ++inside;
            break;
        case 1: // far away, aimed near the sphere: the quadratic's cancellation case
            c *= 1e4;
            o = c + dvec3(0, 0, 1e4);
            d = (c + radius * dvec3(u(rng), u(rng), 0)) - o;
            ++far;
            break;
        case 2: { // grazing: aimed at a tangent point, nudged in or out
            dvec3 n = glm::normalize(dvec3(u(rng), u(rng), u(rng)));
            dvec3 t = glm::normalize(glm::cross(n, dvec3(0.3, 0.5, 0.7)));
            o = c + radius * (1 + 1e-3 * u(rng)) * n - 5.0 * t;
            d = t;
            ++grazing;
            break;
        }
        default:
            o = c + 4.0 * dvec3(u(rng), u(rng), u(rng));
            d = c - o + 0.8 * radius * dvec3(u(rng), u(rng), u(rng));
        }
        glm::vec3 of(o), df(glm::normalize(glm::vec3(d))), cf(c);
        float rf = float(radius);
        cases[i] = {glm::vec4(of, 0), glm::vec4(df, 0), glm::vec4(cf, rf), {}, {},
                    gpu::CASE_SPHERE, 0.0f, 1e30f, 0};
        ref[i] = ref_sphere(of, df, cf, rf, 0.0, 1e30);
    }
    auto res = run_cases<gpu::IntersectResult>(DRT_SPIRV(intersect_spv), cases, n);
    int checked = 0;
    for (int i = 0; i < n; ++i) {
        if (ref[i].margin < 1e-4) continue;
        ++checked;
        ASSERT_EQ(bool(res[i].hit), ref[i].hit) << "case " << i;
        if (ref[i].hit) {
            EXPECT_NEAR(res[i].t, ref[i].t, 1e-5 * std::max(1.0, ref[i].t))
                << "case " << i << " kind " << i % 4;
        }
    }
    EXPECT_GT(checked, 9000);
    EXPECT_EQ(inside + far + grazing, 3 * n / 4);
}

TEST(ShaderIntersect, ClosedMeshIsNeverMissedFromInside) {
    Scene mesh;
    mesh.materials.push_back(Material{});
    mesh.triangles = icosphere(3); // 1280 triangles
    FlatScene flat = flatten(mesh);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const int n = 20000;
    std::vector<gpu::TraverseCase> cases(n);
    for (int i = 0; i < n; ++i) {
        glm::vec3 o(u(rng), u(rng), u(rng));
        o *= 0.5f;
        glm::vec3 d;
        if (i % 2 == 0) {
            d = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
        } else {
            // Aimed exactly at a shared vertex or the midpoint of a shared edge.
            const Triangle& t = mesh.triangles[i % mesh.triangles.size()];
            glm::vec3 target = (i % 4 == 1) ? t.p[0] : 0.5f * (t.p[0] + t.p[1]);
            d = glm::normalize(target - o);
        }
        cases[i] = {glm::vec4(o, 1e30f), glm::vec4(d, 0)};
    }
    auto res = run_cases<gpu::TraverseResult>(DRT_SPIRV(traverse_spv), cases, n, &flat);
    int misses = 0, brute_misses = 0;
    for (int i = 0; i < n; ++i) {
        misses += res[i].bvh_prim == gpu::NONE;
        brute_misses += res[i].brute_prim == gpu::NONE;
    }
    EXPECT_EQ(brute_misses, 0) << "rays from inside the closed mesh slipped between triangles";
    EXPECT_EQ(misses, 0) << "rays from inside the closed mesh escaped the BVH traversal";
}

TEST(ShaderIntersect, SharedEdgesOfAFlatGridNeverLeak) {
    // A 16 x 16 grid of quads in z = 0, each split along its diagonal; rays from above aimed
    // at every shared edge midpoint and vertex must hit the grid.
    Scene s;
    s.materials.push_back(Material{});
    const int g = 16;
    auto p = [&](int x, int y) { return glm::vec3(x / float(g) - 0.5f, y / float(g) - 0.5f, 0); };
    for (int y = 0; y < g; ++y)
        for (int x = 0; x < g; ++x) {
            Triangle a, b;
            a.p[0] = p(x, y), a.p[1] = p(x + 1, y), a.p[2] = p(x + 1, y + 1);
            b.p[0] = p(x, y), b.p[1] = p(x + 1, y + 1), b.p[2] = p(x, y + 1);
            s.triangles.push_back(a);
            s.triangles.push_back(b);
        }
    FlatScene flat = flatten(s);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<gpu::TraverseCase> cases;
    for (const Triangle& t : s.triangles) {
        for (int e = 0; e < 3; ++e) {
            glm::vec3 targets[2] = {t.p[e], 0.5f * (t.p[e] + t.p[(e + 1) % 3])};
            for (glm::vec3 target : targets) {
                glm::vec3 o(u(rng), u(rng), 1.0f + u(rng) * 0.5f);
                cases.push_back({glm::vec4(o, 1e30f), glm::vec4(glm::normalize(target - o), 0)});
            }
        }
    }
    // Only interior targets: the outer boundary of the grid legitimately has one side open.
    std::vector<gpu::TraverseCase> interior;
    for (auto& c : cases) {
        glm::vec3 o(c.origin), d(c.dir);
        glm::vec3 hit = o + d * (-o.z / d.z);
        if (std::abs(hit.x) < 0.49f && std::abs(hit.y) < 0.49f) interior.push_back(c);
    }
    auto res = run_cases<gpu::TraverseResult>(DRT_SPIRV(traverse_spv), interior, interior.size(),
                                              &flat);
    int leaks = 0, brute_leaks = 0;
    for (auto& r : res) {
        leaks += r.bvh_prim == gpu::NONE;
        brute_leaks += r.brute_prim == gpu::NONE;
    }
    EXPECT_GT(interior.size(), 2000u);
    EXPECT_EQ(brute_leaks, 0) << "rays slipped through a shared edge";
    EXPECT_EQ(leaks, 0) << "the BVH traversal lost rays aimed at shared edges";
}

} // namespace
} // namespace drt::test
