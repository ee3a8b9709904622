// lights.h — the light tables of shaders/lights.glsl: emissive triangles and spheres as area
// lights picked by power, and KHR_lights_punctual lights.
#pragma once

#include "layout.h"
#include "render/geometry.h"
#include "scene/scene.h"

#include <vector>

namespace drt {

// Every emitting triangle and sphere with positive, finite power, in primitive order, with
// pick probabilities in proportion to power and their running sum; sets each emitter's
// record's `light` to its index. Degenerate emitters (zero area or radius, zero emission)
// are left out: nothing could sample them.
std::vector<gpu::AreaLight> pack_area_lights(const Scene& scene, GeometryTable& geometry);

// Two emissive triangles sampled as one LIGHT_QUAD: the corner of each is its vertex off the
// edge they share (first's edge from p[corner + 1] to p[corner + 2], met by second the other
// way round).
struct QuadPair {
    uint32_t first;
    uint32_t second;
    uint32_t first_corner;
    uint32_t second_corner;
};

// The quads among `emitters` (triangle indices, ascending): pairs of one material and motion,
// of equal area (to 0.1 %), that share an edge, bit for bit, each triangle in one pair at
// most, taken greedily in index order, the longest edge first.
std::vector<QuadPair> pair_quads(const Scene& scene, const std::vector<uint32_t>& emitters);

std::vector<gpu::PunctualLight> pack_punctual_lights(const Scene& scene, bool moving);

} // namespace drt
