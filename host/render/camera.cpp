// camera.cpp — the pinhole or thin-lens camera, perspective or orthographic (docs/conventions.md,
// "Camera"), as shaders/camera.glsl uses it: the node's frame, the view's half height (tan(yfov
// / 2) at unit distance, or the orthographic ymag) and the image's aspect ratio,
// the lens radius and focus distance, the shutter interval and the node's motion track.
#include "render/camera.h"

#include "render/motion.h"

#include <cmath>

namespace drt {

void pack_camera(const Camera& c, uint32_t width, uint32_t height, bool moving,
                 gpu::SceneGlobals& g) {
    g.camera_position = glm::vec4(c.position, 1.0f);
    g.camera_right = glm::vec4(c.right, 0.0f);
    g.camera_up = glm::vec4(c.up, 0.0f);
    g.camera_forward = glm::vec4(c.forward, 0.0f);
    g.orthographic = c.ymag > 0.0f ? 1u : 0u;
    g.view_half_height = c.ymag > 0.0f ? c.ymag : std::tan(0.5f * c.yfov);
    g.aspect = static_cast<float>(width) / static_cast<float>(height);
    g.aperture_radius = c.aperture_radius;
    g.focus_distance = c.focus_distance;
    g.shutter_open = c.shutter_open;
    g.shutter_close = c.shutter_close;
    g.camera_motion = kernel_track(moving, c.motion);
}

} // namespace drt
