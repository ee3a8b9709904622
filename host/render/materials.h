// materials.h — the material table of shaders/materials.glsl, one record per Scene material.
#pragma once

#include "layout.h"
#include "scene/scene.h"

#include <vector>

namespace drt {

std::vector<gpu::Material> pack_materials(const std::vector<Material>& materials);

} // namespace drt
