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
// are left out: nothing could sample them. Two emissive triangles of one material and motion,
// of equal area (to 0.1 %), that share an edge bit for bit and meet it the other way round
// are one LIGHT_QUAD (at the first's place), with each one's corner, its vertex off the shared
// edge; each triangle is in one quad at most, taken greedily in index order, its longest edge
// first.
std::vector<gpu::AreaLight> pack_area_lights(const Scene& scene, GeometryTable& geometry);

std::vector<gpu::PunctualLight> pack_punctual_lights(const Scene& scene, bool moving);

} // namespace drt
