// meshes.h — test meshes generated in double precision and rounded once to float.
#pragma once

#include "scene/scene.h"

#include <cmath>
#include <map>
#include <utility>
#include <vector>
#include <glm/glm.hpp>

namespace drt::test {

// An icosphere of unit radius: 20 * 4^levels triangles, counter-clockwise outward, shared
// vertices bit-identical (each is computed once), each placed at offset + scale * v in double
// and then rounded. Shading normals are the vertex directions; `flat` gives every corner the
// face normal instead, so shading and geometry agree.
inline std::vector<Triangle> icosphere(int levels, glm::dvec3 offset = glm::dvec3(0),
                                       double scale = 1.0, bool flat = false,
                                       uint32_t material = 0) {
    const double g = (1 + std::sqrt(5.0)) / 2;
    std::vector<glm::dvec3> v = {{-1, g, 0}, {1, g, 0},  {-1, -g, 0}, {1, -g, 0},
                                 {0, -1, g}, {0, 1, g},  {0, -1, -g}, {0, 1, -g},
                                 {g, 0, -1}, {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
    std::vector<glm::ivec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (auto& p : v) p = glm::normalize(p);
    for (int l = 0; l < levels; ++l) {
        std::vector<glm::ivec3> next;
        std::map<std::pair<int, int>, int> mid;
        auto midpoint = [&](int a, int b) {
            auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            v.push_back(glm::normalize(v[a] + v[b]));
            return mid[key] = int(v.size()) - 1;
        };
        for (auto t : f) {
            int a = midpoint(t.x, t.y), b = midpoint(t.y, t.z), c = midpoint(t.z, t.x);
            next.insert(next.end(), {{t.x, a, c}, {t.y, b, a}, {t.z, c, b}, {a, b, c}});
        }
        f = next;
    }
    std::vector<Triangle> out;
    for (auto t : f) {
        Triangle tri;
        for (int k = 0; k < 3; ++k) {
            tri.p[k] = glm::vec3(offset + scale * v[t[k]]);
            tri.n[k] = glm::vec3(v[t[k]]);
        }
        if (flat) {
            glm::vec3 n = glm::vec3(glm::normalize(
                glm::cross(v[t[1]] - v[t[0]], v[t[2]] - v[t[0]])));
            tri.n[0] = tri.n[1] = tri.n[2] = n;
        }
        tri.has_normals = !flat;
        tri.material = material;
        out.push_back(tri);
    }
    return out;
}

} // namespace drt::test
