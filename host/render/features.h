// features.h — the kernel's feature bits (layout.h FEATURE_*): what a scene, seen through a
// camera, needs compiled in. This is the only place they are decided; the render kernels are
// specialised with the result, so code for what a scene lacks is removed, not branched over.
#pragma once

#include "layout.h"
#include "render/flatten.h"

#include <array>
#include <cstdint>
#include <string>

namespace drt {

// Every bit that compiles code in: all but FEATURE_EMISSION_ONLY and FEATURE_SPHERES_ONLY,
// which compile scattering and triangles out, FEATURE_SPHERE_LIST, FEATURE_TRIANGLE_LIST
// and FEATURE_SPLIT_TEXELS, which say where the flattened scene keeps its primitives and
// texels, FEATURE_ORTHOGRAPHIC, the camera's projection (scene_features() takes those four from
// the scene even when every feature is forced), and FEATURE_SHADOW_PAIRS, which needs one light
// sample a vertex (never so with every light kind).
inline constexpr uint32_t ALL_FEATURES =
    ((1u << gpu::FEATURE_COUNT) - 1u) &
    ~(gpu::FEATURE_EMISSION_ONLY | gpu::FEATURE_SPHERES_ONLY | gpu::FEATURE_SPHERE_LIST |
      gpu::FEATURE_SPLIT_TEXELS | gpu::FEATURE_TRIANGLE_LIST | gpu::FEATURE_SHADOW_PAIRS |
      gpu::FEATURE_ORTHOGRAPHIC);

// The bits `flat` needs when rendered with `globals` (its lens and shutter: the viewer changes
// both; its bounce limit). DRT_ALL_FEATURES=1 in the environment sets ALL_FEATURES (tools/bench
// measures what specialisation saves; every path stays correct, only slower).
uint32_t scene_features(const FlatScene& flat, const gpu::SceneGlobals& globals);
// Whether DRT_ALL_FEATURES=1 forces every bit: flatten() then packs the tables that code
// reads even where the scene has nothing for them (texture slots, vertex attributes), so the
// forced kernel renders the same image.
bool all_features_forced();

// The name of each bit, by bit position ("spheres", "thin-lens", ...), for drt info.
extern const std::array<const char*, gpu::FEATURE_COUNT> FEATURE_NAMES;
// "spheres area-lights ..." for a set of bits.
std::string feature_list(uint32_t features);

} // namespace drt
