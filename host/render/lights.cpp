// lights.cpp — what next-event estimation samples (shaders/lights.glsl). Area lights are
// picked in proportion to their power, luminance(emission) x area x pi (x 2 when
// double-sided), so bright large emitters get most shadow rays (pbrt-v3 14.3's power light
// distribution); punctual lights are taken radiometrically (docs/conventions.md, "Punctual
// lights").
#include "render/lights.h"

#include "render/motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numeric>

namespace drt {

static float luminance(const glm::vec3& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

static float triangle_area(const Triangle& t) {
    return 0.5f * glm::length(glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]));
}

namespace {

// A directed edge by the bits of its two end points: a quad's triangles share an edge only when
// they hold the same vertices, and meet it in opposite directions (both wound the same way).
using EdgeKey = std::array<uint32_t, 6>;

EdgeKey edge_key(const glm::vec3& from, const glm::vec3& to) {
    EdgeKey k;
    std::memcpy(k.data(), &from, sizeof(from));
    std::memcpy(k.data() + 3, &to, sizeof(to));
    return k;
}

// An edge sorts by a hash of its key (integer compares, where the key's would call memcmp),
// then by triangle; a search compares the keys of the edges with its hash.
struct Edge {
    uint64_t hash;
    uint32_t triangle;
    EdgeKey key;
    bool operator<(const Edge& o) const {
        return hash != o.hash ? hash < o.hash : triangle < o.triangle;
    }
};

uint64_t edge_hash(const EdgeKey& k) {
    uint64_t h = 1469598103934665603ull; // FNV-1a over the six words
    for (uint32_t w : k) h = (h ^ w) * 1099511628211ull;
    return h;
}

// Two emissive triangles sampled as one LIGHT_QUAD: the corner of each is its vertex off the
// edge they share (first's edge from p[corner + 1] to p[corner + 2], met by second the other
// way round).
struct QuadPair {
    uint32_t first;
    uint32_t second;
    uint32_t first_corner;
    uint32_t second_corner;
};

// The quads among `emitters` (triangle indices, ascending), as pack_area_lights says.
std::vector<QuadPair> pair_quads(const Scene& scene, const std::vector<uint32_t>& emitters) {
    // Every emitter's edges, sorted, so a triangle finds the ones that meet its edge the other
    // way round by a binary search, in index order (a hash map of lists took 1.6 s for 500k
    // emitters, five times their BVH's build). Edge k is the one opposite vertex k, from
    // p[k + 1] to p[k + 2].
    std::vector<Edge> edges;
    edges.reserve(3 * emitters.size());
    for (uint32_t i : emitters) {
        const Triangle& t = scene.triangles[i];
        for (uint32_t k = 0; k < 3; ++k) {
            const EdgeKey key = edge_key(t.p[(k + 1) % 3], t.p[(k + 2) % 3]);
            edges.push_back({edge_hash(key), i, key});
        }
    }
    std::sort(edges.begin(), edges.end());
    std::vector<QuadPair> pairs;
    std::vector<bool> taken(scene.triangles.size(), false);
    for (uint32_t i : emitters) {
        if (taken[i]) continue;
        const Triangle& t = scene.triangles[i];
        const float area = triangle_area(t);
        // The longest edge first: a rectangle's diagonal, and the shared edge of a quad mesh.
        std::array<uint32_t, 3> order = {0, 1, 2};
        auto length2 = [&](uint32_t k) {
            glm::vec3 e = t.p[(k + 2) % 3] - t.p[(k + 1) % 3];
            return glm::dot(e, e);
        };
        std::stable_sort(order.begin(), order.end(),
                         [&](uint32_t a, uint32_t b) { return length2(a) > length2(b); });
        for (uint32_t k : order) {
            const EdgeKey back = edge_key(t.p[(k + 2) % 3], t.p[(k + 1) % 3]);
            const uint64_t hash = edge_hash(back);
            auto it = std::lower_bound(edges.begin(), edges.end(), Edge{hash, 0, back});
            uint32_t found = NO_INDEX;
            for (; it != edges.end() && it->hash == hash; ++it) {
                if (it->key != back) continue;
                const uint32_t j = it->triangle;
                const Triangle& u = scene.triangles[j];
                // One material and one motion: the two emit alike and move together. Equal
                // areas: the square's two halves then give equal density per area, as one light
                // picked by area would (the sampling is unbiased either way; only its variance
                // asks for this).
                if (j == i || taken[j] || u.material != t.material || u.motion != t.motion)
                    continue;
                if (std::abs(triangle_area(u) - area) > 1e-3f * area) continue;
                found = j;
                break;
            }
            if (found == NO_INDEX) continue;
            const Triangle& u = scene.triangles[found];
            uint32_t m = 0; // the partner's corner: its vertex off the shared edge
            while (m < 3 && !(u.p[(m + 1) % 3] == t.p[(k + 2) % 3] &&
                              u.p[(m + 2) % 3] == t.p[(k + 1) % 3]))
                ++m;
            if (m == 3) continue; // an edge met twice by one triangle: degenerate, leave it
            pairs.push_back({i, found, k, m});
            taken[i] = taken[found] = true;
            break;
        }
    }
    return pairs;
}

} // namespace

std::vector<gpu::AreaLight> pack_area_lights(const Scene& scene, GeometryTable& geometry) {
    std::vector<gpu::AreaLight> lights;
    std::vector<float> power;
    auto add = [&](uint32_t kind, uint32_t index, float p, uint32_t& light) {
        if (!(p > 0.0f) || !std::isfinite(p)) return;
        light = static_cast<uint32_t>(lights.size());
        lights.push_back({kind, index, 0.0f, 0.0f, 0u, 0u, 0u, 0u});
        power.push_back(p);
    };
    auto power_of = [&](const Triangle& t) {
        const Material& m = scene.materials[t.material];
        return luminance(m.emission) * triangle_area(t) * float(M_PI) *
               (m.double_sided ? 2.0f : 1.0f);
    };
    std::vector<uint32_t> emitters;
    for (uint32_t i = 0; i < scene.triangles.size(); ++i) {
        float p = power_of(scene.triangles[i]);
        if (scene.materials[scene.triangles[i].material].emits() && p > 0.0f && std::isfinite(p))
            emitters.push_back(i);
    }
    // In primitive order, a quad at its first triangle's place, so the lights' order, and with
    // it which light a sample picks, depends on the scene alone.
    std::vector<uint32_t> quad_of(scene.triangles.size(), NO_INDEX);
    const std::vector<QuadPair> quads = pair_quads(scene, emitters);
    for (uint32_t q = 0; q < quads.size(); ++q)
        quad_of[quads[q].first] = quad_of[quads[q].second] = q;
    for (uint32_t i : emitters) {
        const uint32_t q = quad_of[i];
        if (q == NO_INDEX) {
            add(gpu::LIGHT_TRIANGLE, i, power_of(scene.triangles[i]), geometry.triangles[i].light);
        } else if (quads[q].first == i) {
            const QuadPair& pair = quads[q];
            const float p =
                power_of(scene.triangles[pair.first]) + power_of(scene.triangles[pair.second]);
            add(gpu::LIGHT_QUAD, i, p, geometry.triangles[i].light);
            if (geometry.triangles[i].light == gpu::NONE) continue; // its power overflowed
            geometry.triangles[pair.second].light = geometry.triangles[i].light;
            lights.back().partner = pair.second;
            lights.back().corners = pair.first_corner | pair.second_corner << 2;
        }
    }
    for (uint32_t i = 0; i < scene.spheres.size(); ++i) {
        const Sphere& s = scene.spheres[i];
        const Material& m = scene.materials[s.material];
        if (!m.emits()) continue;
        float p = luminance(m.emission) * 4.0f * float(M_PI) * s.radius * s.radius * float(M_PI);
        add(gpu::LIGHT_SPHERE, i, p, geometry.spheres[i].light);
    }
    if (lights.empty()) return lights;
    double total = std::accumulate(power.begin(), power.end(), 0.0);
    double cdf = 0.0;
    for (size_t i = 0; i < lights.size(); ++i) {
        lights[i].pick_probability = static_cast<float>(power[i] / total);
        cdf += power[i] / total;
        lights[i].cdf = static_cast<float>(cdf);
    }
    lights.back().cdf = 1.0f; // u < 1 always lands on a light
    return lights;
}

std::vector<gpu::PunctualLight> pack_punctual_lights(const Scene& scene, bool moving) {
    std::vector<gpu::PunctualLight> out;
    for (const PunctualLight& l : scene.punctual_lights) {
        gpu::PunctualLight g{};
        g.position = l.position;
        g.direction = l.direction;
        g.intensity = l.intensity;
        g.kind = l.kind == PunctualKind::Point  ? gpu::PUNCTUAL_POINT
                 : l.kind == PunctualKind::Spot ? gpu::PUNCTUAL_SPOT
                                                : gpu::PUNCTUAL_DIRECTIONAL;
        g.cos_inner = std::cos(l.inner_cone);
        g.cos_outer = std::cos(l.outer_cone);
        g.motion = kernel_track(moving, l.motion);
        out.push_back(g);
    }
    return out;
}

} // namespace drt
