// picking.h — what lies under the cursor, for focusing the thin lens (F, Ctrl+click).
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>

namespace drt {

// Nearest hit t > 0 of o + t d with the scene's triangles and spheres, or -1.
float pick(const Scene& scene, glm::vec3 o, glm::vec3 d);

} // namespace drt
