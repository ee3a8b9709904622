// native_trace.cpp — tools/bench's yardstick: the camera rays drt's `--max-bounces 0` render
// traces, traced by plain scalar C++ on every core of the same machine through the same
// flattened BVH (host/render/flatten.h) with the same tests (watertight triangles after Woop,
// Benthin & Wald 2013; the slab test; nearest child first), one ray at a time per thread, no
// SIMD of its own. It prints primary Mrays/s, so bench can report drt's kernel as a fraction
// of what the CPU does natively. Not a renderer: no shading, no samplers beyond a jitter.
//
//     build/drt_native SCENE.gltf [--width 512] [--height 512] [--spp 8] [--threads N]
#include "error.h"
#include "render/flatten.h"
#include "render/renderer.h"
#include "scene/gltf.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

using drt::FlatScene;
using glm::vec3;

struct Ray {
    vec3 o, d, inv;
    int kx, ky, kz;
    vec3 shear;
};

Ray make_ray(vec3 o, vec3 d) {
    Ray r{o, d, vec3(0), 0, 0, 0, vec3(0)};
    for (int i = 0; i < 3; ++i) {
        float c = std::abs(d[i]) > 1e-30f ? d[i] : (d[i] >= 0.0f ? 1e-30f : -1e-30f);
        r.inv[i] = 1.0f / c;
    }
    vec3 a = glm::abs(d);
    r.kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
    r.kx = (r.kz + 1) % 3;
    r.ky = (r.kx + 1) % 3;
    if (d[r.kz] < 0.0f) std::swap(r.kx, r.ky);
    r.shear = vec3(d[r.kx] / d[r.kz], d[r.ky] / d[r.kz], 1.0f / d[r.kz]);
    return r;
}

// Entry t of the box, or a miss (> t_max); open at the far end, as intersect.glsl's.
float box_entry(const Ray& r, const drt::gpu::BvhNode& n, float t_max) {
    vec3 t0 = (n.lo - r.o) * r.inv, t1 = (n.hi - r.o) * r.inv;
    vec3 tn = glm::min(t0, t1), tf = glm::max(t0, t1);
    float near = std::max(std::max(tn.x, tn.y), std::max(tn.z, 0.0f));
    float far = std::min(std::min(tf.x, tf.y), tf.z) * 1.0000004f;
    return near < std::min(far, t_max) ? near : 1e30f;
}

bool triangle(const Ray& r, const drt::gpu::Triangle& tri, float t_max, float& t) {
    vec3 a = tri.p0 - r.o, b = tri.p1 - r.o, c = tri.p2 - r.o;
    float ax = a[r.kx] - r.shear.x * a[r.kz], ay = a[r.ky] - r.shear.y * a[r.kz];
    float bx = b[r.kx] - r.shear.x * b[r.kz], by = b[r.ky] - r.shear.y * b[r.kz];
    float cx = c[r.kx] - r.shear.x * c[r.kz], cy = c[r.ky] - r.shear.y * c[r.kz];
    float u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
    if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
    float det = u + v + w;
    if (det == 0.0f) return false;
    float tt = (u * r.shear.z * a[r.kz] + v * r.shear.z * b[r.kz] + w * r.shear.z * c[r.kz]) / det;
    if (!(tt > 0.0f && tt < t_max)) return false;
    t = tt;
    return true;
}

bool sphere(const Ray& r, const drt::gpu::Sphere& s, float t_max, float& t) {
    vec3 f = r.o - s.center;
    float b = -glm::dot(f, r.d);
    vec3 l = f + b * r.d;
    float disc = s.radius * s.radius - glm::dot(l, l);
    if (disc < 0.0f) return false;
    float c = glm::dot(f, f) - s.radius * s.radius;
    float q = b + (b >= 0.0f ? 1.0f : -1.0f) * std::sqrt(disc);
    float t0 = q != 0.0f ? c / q : 0.0f, t1 = q;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > 0.0f && t0 < t_max) return t = t0, true;
    if (t1 > 0.0f && t1 < t_max) return t = t1, true;
    return false;
}

// Nearest hit's primitive, or -1.
int closest(const FlatScene& f, const Ray& r) {
    const uint32_t nt = uint32_t(f.triangles.size());
    float best = 1e30f;
    int hit = -1;
    // Listed spheres (FlatScene::spheres_listed) are outside the tree, as in bvh.glsl.
    if (f.spheres_listed)
        for (uint32_t i = 0; i < f.spheres.size(); ++i) {
            float t;
            if (sphere(r, f.spheres[i], best, t)) best = t, hit = int(nt + i);
        }
    if (f.triangles_listed) // and a few triangles: no tree
        for (uint32_t i = 0; i < nt; ++i) {
            float t;
            if (triangle(r, f.triangles[i], best, t)) best = t, hit = int(i);
        }
    if (f.prim_index.empty() || box_entry(r, f.nodes[0], best) >= 1e30f) return hit;
    // A tree of triangles alone is numbered in leaf order (host/render/flatten.cpp), as the
    // kernel reads it: a leaf's triangles are [left_first, left_first + count).
    const bool tree_of_triangles = f.spheres.empty() || f.spheres_listed;
    uint32_t stack[drt::gpu::BVH_STACK_SIZE];
    uint32_t sp = 0, node = 0;
    for (;;) {
        const drt::gpu::BvhNode& n = f.nodes[node];
        if (n.count > 0) {
            for (uint32_t i = 0; i < n.count; ++i) {
                uint32_t p = tree_of_triangles ? n.left_first + i : f.prim_index[n.left_first + i];
                float t;
                bool h = p < nt ? triangle(r, f.triangles[p], best, t)
                                : sphere(r, f.spheres[p - nt], best, t);
                if (h) best = t, hit = int(p);
            }
        } else {
            uint32_t c0 = n.left_first, c1 = n.left_first + 1;
            float d0 = box_entry(r, f.nodes[c0], best), d1 = box_entry(r, f.nodes[c1], best);
            if (d0 > d1) std::swap(d0, d1), std::swap(c0, c1);
            if (d0 < 1e30f) {
                if (d1 < 1e30f) stack[sp++] = c1;
                node = c0;
                continue;
            }
        }
        if (sp == 0) break;
        node = stack[--sp];
    }
    return hit;
}

float hash01(uint32_t x) {
    x ^= x >> 16, x *= 0x7feb352du, x ^= x >> 15, x *= 0x846ca68bu, x ^= x >> 16;
    return float(x >> 8) * (1.0f / 16777216.0f);
}

} // namespace

int main(int argc, char** argv) {
    try {
        if (argc < 2) throw drt::Error("usage: drt_native SCENE.gltf [--width W] [--height H] "
                                       "[--spp N] [--threads T]");
        uint32_t width = 512, height = 512, spp = 8;
        unsigned threads = std::max(1u, std::thread::hardware_concurrency());
        for (int i = 2; i + 1 < argc; i += 2) {
            uint32_t v = uint32_t(std::stoul(argv[i + 1]));
            if (!std::strcmp(argv[i], "--width")) width = v;
            else if (!std::strcmp(argv[i], "--height")) height = v;
            else if (!std::strcmp(argv[i], "--spp")) spp = v;
            else if (!std::strcmp(argv[i], "--threads")) threads = v;
            else throw drt::Error(std::string("unknown option ") + argv[i]);
        }
        drt::Scene scene = drt::load_gltf(argv[1]);
        FlatScene flat = drt::flatten(scene);
        drt::RenderSettings rs;
        rs.width = width, rs.height = height;
        const drt::gpu::SceneGlobals g = drt::make_globals(scene, flat, rs);
        const vec3 o(g.camera_position), right(g.camera_right), up(g.camera_up),
            fwd(g.camera_forward);
        std::atomic<uint64_t> hits{0};
        auto work = [&](unsigned k) {
            uint64_t h = 0;
            for (uint32_t y = k; y < height; y += threads)
                for (uint32_t x = 0; x < width; ++x)
                    for (uint32_t s = 0; s < spp; ++s) {
                        uint32_t id = (y * width + x) * spp + s;
                        float fx = float(x) + hash01(2 * id), fy = float(y) + hash01(2 * id + 1);
                        float px = (2.0f * fx / float(width) - 1.0f) * g.view_half_height * g.aspect;
                        float py = (1.0f - 2.0f * fy / float(height)) * g.view_half_height;
                        h += closest(flat, make_ray(o, glm::normalize(px * right + py * up + fwd))) >= 0;
                    }
            hits += h;
        };
        auto t0 = std::chrono::steady_clock::now();
        std::vector<std::thread> pool;
        for (unsigned k = 0; k < threads; ++k) pool.emplace_back(work, k);
        for (auto& t : pool) t.join();
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        double rays = double(width) * height * spp;
        std::printf("{\"threads\": %u, \"rays\": %.0f, \"seconds\": %.4f, \"mrays_per_s\": %.3f, "
                    "\"hit_fraction\": %.4f}\n",
                    threads, rays, s, rays / s * 1e-6, double(hits.load()) / rays);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "drt_native: error: %s\n", e.what());
        return 1;
    }
}
