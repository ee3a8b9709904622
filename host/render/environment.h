// environment.h — the environment map as the kernels sample it (shaders/environment.glsl):
// per pixel its radiance and its pdf over the unit square, a marginal cdf over rows and one
// conditional cdf per row (pbrt-v3 14.2.4, "Infinite Area Lights"; pbrt-v4 12.5-12.6).
#pragma once

#include "render/flatten.h"
#include "scene/scene.h"

namespace drt {

// Fills flat.env_texels, env_cdf, env_width and env_height from the scene's map (nothing
// when it has none, or when it is black everywhere: then the background is black).
void pack_environment(const EnvironmentMap& map, FlatScene& flat);

} // namespace drt
