// Shader unit tests of shaders/intersect.glsl against double-precision C++ references:
// random ray-triangle, ray-sphere and ray-box cases (hit agreement, t, barycentrics), and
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

// The slab test in double on the float inputs: the interval of t in [0, t_max] inside the
// box (lo > hi when it is empty).
struct RefSlab {
    double lo = 0, hi = 0;
};

RefSlab ref_box(dvec3 o, dvec3 d, dvec3 box_lo, dvec3 box_hi, double t_max) {
    RefSlab r{0.0, t_max};
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) {
            if (o[a] < box_lo[a] || o[a] > box_hi[a]) return {1, 0};
            continue;
        }
        double t0 = (box_lo[a] - o[a]) / d[a], t1 = (box_hi[a] - o[a]) / d[a];
        r.lo = std::max(r.lo, std::min(t0, t1));
        r.hi = std::min(r.hi, std::max(t0, t1));
    }
    return r;
}

std::vector<gpu::IntersectResult> run_boxes(const std::vector<gpu::IntersectCase>& cases) {
    return run_cases<gpu::IntersectResult>(DRT_SPIRV(intersect_spv), cases, cases.size());
}

gpu::IntersectCase box_case(glm::vec3 o, glm::vec3 d, glm::vec3 lo, glm::vec3 hi, float t_max) {
    return {glm::vec4(o, 0), glm::vec4(d, 0), glm::vec4(lo, 0), glm::vec4(hi, 0), glm::vec4(0),
            gpu::CASE_BOX, 0.0f, t_max, 0};
}

TEST(ShaderIntersect, BoxesMatchDoublePrecisionAndAreNeverCulledWhereTheyAreCrossed) {
    // Random boxes, a third of them flat in one axis (a floor's leaves), and rays from inside,
    // from outside and from a point of a face, against the slab test in double: a box the ray
    // crosses for a stretch of t must be entered (at the right t), one it passes by a margin
    // must be missed.
    std::mt19937 rng(13);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), unit(0.0f, 1.0f);
    const int n = 20000;
    std::vector<gpu::IntersectCase> cases(n);
    std::vector<RefSlab> ref(n);
    for (int i = 0; i < n; ++i) {
        glm::vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
        glm::vec3 lo = glm::min(a, b), hi = glm::max(a, b);
        if (i % 3 == 0) hi[i % 9 / 3] = lo[i % 9 / 3]; // flat in x, y or z
        glm::vec3 o = 2.0f * glm::vec3(u(rng), u(rng), u(rng));
        if (i % 4 == 1) o = glm::mix(lo, hi, glm::vec3(unit(rng), unit(rng), unit(rng)));
        if (i % 4 == 2) { // on a face (for a flat box: in its plane)
            o = glm::mix(lo, hi, glm::vec3(unit(rng), unit(rng), unit(rng)));
            int axis = i % 12 / 4;
            o[axis] = (i % 8 < 4) ? lo[axis] : hi[axis];
        }
        glm::vec3 d = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
        if (i % 4 == 3) { // aimed at a point well inside (for a flat box, one it crosses)
            glm::vec3 f(unit(rng), unit(rng), unit(rng));
            d = glm::normalize(glm::mix(lo, hi, 0.05f + 0.9f * f) - o);
        }
        float t_max = (i % 5 == 0) ? 1.5f : 1e30f;
        cases[i] = box_case(o, d, lo, hi, t_max);
        ref[i] = ref_box(o, d, lo, hi, t_max);
    }
    auto res = run_boxes(cases);
    int crossed = 0, passed = 0, flat_crossed = 0;
    for (int i = 0; i < n; ++i) {
        double scale = std::max(1.0, std::abs(ref[i].lo));
        double length = ref[i].hi - ref[i].lo;
        if (length > 1e-5 * scale) {
            ++crossed;
            ASSERT_TRUE(res[i].hit) << "case " << i << ": a box the ray crosses was culled";
            EXPECT_NEAR(res[i].t, ref[i].lo, 1e-5 * scale) << "case " << i;
        } else if (length < -1e-5 * scale) {
            ++passed;
            ASSERT_FALSE(res[i].hit) << "case " << i << ": a box the ray passes was entered";
        }
        // A flat box is crossed at one t: its interval has length 0 in double; the float test
        // must still enter it when that t is ahead of the origin (t_far is widened for this).
        if (i % 3 == 0 && i % 4 == 3 && ref[i].lo > 1e-3 && ref[i].lo < cases[i].t_max - 1e-3) {
            ++flat_crossed;
            EXPECT_TRUE(res[i].hit) << "case " << i << ": a flat box crossed ahead was culled";
        }
    }
    EXPECT_GT(crossed, 3000);
    EXPECT_GT(passed, 5000);
    EXPECT_GT(flat_crossed, 300);
}

TEST(ShaderIntersect, ARayLeavingAFlatBoxFromItsPlaneMissesIt) {
    // A floor's leaf at y = 0. A ray leaving the floor there keeps its origin in the plane
    // (offset_ray: a coordinate 0 has no rounding error to offset by), so it leaves the flat
    // box at t = 0: nothing of the box lies ahead, and the test must say so, or every such ray
    // walks the floor's subtree down to its own leaf (a fifth of the race's checker's time).
    const glm::vec3 lo(-1, 0, -1), hi(1, 0, 1);
    const glm::vec3 on(0.3f, 0.0f, 0.2f);
    const glm::vec3 up = glm::normalize(glm::vec3(0.3f, 0.8f, 0.1f));
    std::vector<gpu::IntersectCase> cases = {
        box_case(on, up, lo, hi, 1e30f),                         // 0: leaves upwards
        box_case(on, -up, lo, hi, 1e30f),                        // 1: leaves downwards
        box_case(on + up, -up, lo, hi, 1e30f),                   // 2: comes down onto it: t 1
        box_case(on, up, glm::vec3(-1), glm::vec3(1, 0, 1), 5), // 3: a box below, left upwards
        box_case(on, -up, glm::vec3(-1), glm::vec3(1, 0, 1), 5), // 4: ... entered downwards: t 0
        // 5, 6: a box entered from above at t 1, with t_max 1 and then 1.01.
        box_case(on + glm::vec3(0, 2, 0), glm::vec3(0, -1, 0), lo, glm::vec3(1), 1.0f),
        box_case(on + glm::vec3(0, 2, 0), glm::vec3(0, -1, 0), lo, glm::vec3(1), 1.01f),
    };
    auto res = run_boxes(cases);
    EXPECT_FALSE(res[0].hit);
    EXPECT_FALSE(res[1].hit);
    ASSERT_TRUE(res[2].hit);
    EXPECT_NEAR(res[2].t, 1.0, 1e-6);
    EXPECT_FALSE(res[3].hit);
    ASSERT_TRUE(res[4].hit);
    EXPECT_EQ(res[4].t, 0.0f);
    EXPECT_FALSE(res[5].hit) << "entered at " << res[5].t << ", which is t_max";
    ASSERT_TRUE(res[6].hit);
    EXPECT_EQ(res[6].t, 1.0f);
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
