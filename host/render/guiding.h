// guiding.h — which spheres diffuse bounces are guided toward (shaders/guiding.glsl): the
// mirror balls that throw an area light's light onto the surfaces around them (caustics).
#pragma once

#include "render/flatten.h"
#include "scene/scene.h"

#include <cstdint>
#include <vector>

namespace drt {

// Indices into flat.spheres, at most gpu::GUIDE_TARGETS_MAX: spheres of a smooth metal
// (roughness 0, a mirror for at least half of the light it scatters) that do not emit and do
// not move (the kernel reads a target's centre and radius from the globals, once for all
// lanes), and only in a scene with area lights (a punctual light or a sky makes no caustic a
// bounce could aim at better than the cosine lobe does). Beyond the maximum, the largest.
// Guiding::Off: none.
std::vector<uint32_t> guide_targets(const FlatScene& flat, Guiding guiding);

} // namespace drt
