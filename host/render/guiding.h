// guiding.h — which spheres diffuse bounces are guided toward (shaders/guiding.glsl): the
// spheres that focus an area light's light into caustics.
#pragma once

#include "render/flatten.h"
#include "scene/scene.h"

#include <cstdint>
#include <vector>

namespace drt {

// Indices into flat.spheres, at most gpu::GUIDE_TARGETS_MAX: spheres of a smooth material
// (roughness 0) that scatters at least half of its light specularly (a mirror or glass), that
// do not emit, and only in a scene with area lights (a punctual light or a sky makes no caustic
// a bounce could aim at better than the cosine lobe does). Beyond the maximum, the largest.
// Guiding::Off: none.
std::vector<uint32_t> guide_targets(const FlatScene& flat, Guiding guiding);

} // namespace drt
