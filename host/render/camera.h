// camera.h — the camera's part of the per-render constants that shaders/camera.glsl reads.
#pragma once

#include "layout.h"
#include "scene/scene.h"

namespace drt {

// Frame, field of view, lens and shutter of `camera` for a width x height image; `moving`:
// the scene's motion tracks are packed, so a moving camera node blurs too.
void pack_camera(const Camera& camera, uint32_t width, uint32_t height, bool moving,
                 gpu::SceneGlobals& globals);

} // namespace drt
