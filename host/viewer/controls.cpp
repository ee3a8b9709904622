// controls.cpp — the view camera's moves: orbit is a yaw about world +Y then a pitch about
// the camera's right axis, both about the pivot (quaternions, glm); pan moves camera and
// pivot in the pivot's plane by the pixel's footprint there; dolly scales the distance to the
// pivot; the aperture steps geometrically.
#include "viewer/controls.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/quaternion.hpp>

namespace drt {

const std::array<KeyHelp, 14> KEYS = {{
    {"left drag", "orbit around the pivot"},
    {"right/middle drag", "pan"},
    {"wheel", "dolly towards / away from the pivot"},
    {"W A S D, Q E", "fly forward, left, back, right, down, up"},
    {"F, Ctrl+left click", "focus the thin lens on the surface under the cursor"},
    {"[ ]", "close / open the aperture (fully closed is a pinhole)"},
    {"- =", "exposure down / up by 0.5 EV (no restart)"},
    {"1 2 3 4 5", "sampler: random, regular, jittered, sobol, adaptive"},
    {", .", "max bounces down / up"},
    {"M", "motion blur on / off"},
    {"Ctrl+S", "save the accumulation as EXR and PNG"},
    {"R", "restart the accumulation"},
    {"H", "print this help"},
    {"Esc", "quit"},
}};

ViewCamera ViewCamera::of(const Scene& scene, float diagonal) {
    const Camera& c = scene.camera;
    ViewCamera v{c.position, c.right, c.up, c.forward, c.position,
                 c.aperture_radius, c.focus_distance, c.yfov, c.ymag};
    glm::vec3 centre = 0.5f * (scene.bounds_lo + scene.bounds_hi);
    float d = glm::dot(centre - c.position, c.forward);
    v.pivot = c.position + c.forward * (d > 0.0f ? d : 0.5f * diagonal);
    return v;
}

Camera ViewCamera::camera(const Camera& scene_camera, bool motion) const {
    Camera c = scene_camera;
    c.position = position;
    c.right = right;
    c.up = up;
    c.forward = forward;
    c.aperture_radius = aperture;
    c.focus_distance = focus;
    c.ymag = ymag;
    if (!motion) c.shutter_close = c.shutter_open;
    return c;
}

void ViewCamera::orbit(float dx, float dy) {
    const glm::vec3 world_up(0.0f, 1.0f, 0.0f);
    glm::quat yaw = glm::angleAxis(-dx * ORBIT_RADIANS_PER_PIXEL, world_up);
    glm::quat pitch = glm::angleAxis(-dy * ORBIT_RADIANS_PER_PIXEL, right);
    glm::quat r = yaw * pitch;
    if (std::abs(glm::dot(r * forward, world_up)) > MAX_PITCH_COS) r = yaw; // not over a pole
    position = pivot + r * (position - pivot);
    right = glm::normalize(r * right);
    up = glm::normalize(r * up);
    forward = glm::normalize(r * forward);
}

void ViewCamera::pan(float dx, float dy, uint32_t image_height) {
    // The pivot's plane follows the cursor: one pixel there spans this many scene units (in
    // an orthographic view, every plane alike).
    float height = ymag > 0.0f ? 2.0f * ymag
                               : glm::length(pivot - position) * 2.0f * std::tan(0.5f * yfov);
    float per_pixel = height / float(std::max(1u, image_height));
    glm::vec3 move = (-dx * right + dy * up) * per_pixel;
    position += move;
    pivot += move;
}

void ViewCamera::dolly(float steps, float diagonal) {
    float scale = std::pow(DOLLY_PER_WHEEL_STEP, steps);
    if (ymag > 0.0f) {
        ymag = std::max(MIN_PIVOT_DISTANCE * diagonal, ymag * scale);
        return;
    }
    float dist = glm::length(pivot - position);
    float next = std::max(MIN_PIVOT_DISTANCE * diagonal, dist * scale);
    position = pivot - forward * next;
}

void ViewCamera::fly(glm::vec3 move) {
    position += move;
    pivot += move;
}

void ViewCamera::open_aperture(float diagonal) {
    aperture = aperture > 0.0f ? aperture * APERTURE_STEP : APERTURE_FIRST * diagonal;
}

void ViewCamera::close_aperture(float diagonal) {
    float first = APERTURE_FIRST * diagonal;
    aperture = aperture / APERTURE_STEP < first * 0.999f ? 0.0f : aperture / APERTURE_STEP;
}

ViewCamera::Ray ViewCamera::ray_through(float x, float y, float width, float height) const {
    float t = ymag > 0.0f ? ymag : std::tan(0.5f * yfov);
    float px = (2.0f * x / width - 1.0f) * t * width / height;
    float py = (1.0f - 2.0f * y / height) * t;
    glm::vec3 offset = px * right + py * up;
    if (ymag > 0.0f) return {position + offset, forward};
    return {position, offset + forward};
}

} // namespace drt
