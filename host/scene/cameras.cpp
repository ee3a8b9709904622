// cameras.cpp — glTF perspective and orthographic cameras (spec 3.10) and drt's thin lens and
// shutter in their extras (docs/conventions.md, "Camera"): which camera is used, its frame from
// the node's world matrix, and the default camera that frames the scene's bounds when the file
// has none.
#include "scene/gltf_internal.h"

#include <numbers>

namespace drt::gltf {

namespace {

std::string camera_display(const Model& m, size_t node) {
    auto name = [](const std::string& s) { return s.empty() ? std::string("(unnamed)") : s; };
    return name(m.nodes[node].name) + "/" + name(m.cameras[size_t(m.nodes[node].camera)].name);
}

} // namespace

void validate_cameras(const Model& m) {
    for (size_t i = 0; i < m.cameras.size(); ++i) {
        const auto& c = m.cameras[i];
        const std::string where = label("camera", c.name, i);
        if (c.type == "orthographic") {
            // glTF: "MUST NOT be equal to zero" and "SHOULD NOT be negative" (a negative one
            // would mirror the image); drt takes neither.
            for (double mag : {c.orthographic.xmag, c.orthographic.ymag})
                if (!finite(mag) || mag <= 0.0) fail(where + ": xmag and ymag must be > 0");
            continue;
        }
        if (c.type != "perspective") continue;
        if (!finite(c.perspective.yfov) || c.perspective.yfov <= 0.0 ||
            c.perspective.yfov >= std::numbers::pi)
            fail(where + ": yfov must be in (0, pi)");
        if (!finite(c.perspective.aspectRatio) || c.perspective.aspectRatio < 0.0)
            fail(where + ": aspectRatio must be > 0");
    }
}

// The camera node: by node name, then camera name, else the first camera found.
// Returns -1 when the scene has none and no name was asked for.
int choose_camera(const Model& m, const std::vector<size_t>& order, const std::string& wanted,
                  Scene& scene) {
    std::vector<size_t> cameras;
    for (size_t i : order) {
        if (m.nodes[i].camera < 0) continue;
        cameras.push_back(i);
        scene.camera_names.push_back(camera_display(m, i));
    }
    if (wanted.empty()) return cameras.empty() ? -1 : int(cameras.front());
    for (size_t i : cameras)
        if (m.nodes[i].name == wanted) return int(i);
    for (size_t i : cameras)
        if (m.cameras[size_t(m.nodes[i].camera)].name == wanted) return int(i);
    std::string known;
    for (const auto& n : scene.camera_names)
        known += (known.empty() ? "" : ", ") + n;
    fail("no camera named '" + wanted + "' (" +
         (known.empty() ? std::string("the scene has none") : "cameras: " + known) + ")");
}

// Thin lens and shutter from extras.drt of the camera object, else of its node.
void read_lens(const Model& m, size_t node, Camera& cam) {
    const auto& gc = m.cameras[size_t(m.nodes[node].camera)];
    std::string where = label("camera", gc.name, size_t(m.nodes[node].camera));
    const Value* drt = drt_object(gc.extras, where);
    if (!drt) {
        // Errors then name the node, whose extras the values came from.
        where = node_label(m, node);
        drt = drt_object(m.nodes[node].extras, where);
    }
    const double aperture = opt_number(drt, "apertureRadius", where).value_or(0.0);
    if (aperture < 0.0) fail(where + ": apertureRadius must be >= 0");
    std::optional<double> focus = opt_number(drt, "focusDistance", where);
    if (aperture > 0.0 && !focus)
        fail(where + ": focusDistance is required when apertureRadius > 0");
    if (focus && *focus <= 0.0) fail(where + ": focusDistance must be > 0");
    const double open = opt_number(drt, "shutterOpen", where).value_or(0.0);
    // A missing shutterClose means an instantaneous shutter at shutterOpen.
    const double close = opt_number(drt, "shutterClose", where).value_or(open);
    if (close < open) fail(where + ": shutterClose must be >= shutterOpen");
    cam.aperture_radius = float(aperture);
    cam.focus_distance = float(focus.value_or(1.0));
    cam.shutter_open = float(open);
    cam.shutter_close = float(close);
    if (gc.type == "orthographic") {
        // The view is 2 xmag x 2 ymag scene units (glTF's projection maps x in [-xmag, xmag]
        // and y in [-ymag, ymag] to the image): ymag sets the height, and the image's aspect
        // ratio the width, as yfov and the aspect ratio do for a perspective camera.
        cam.ymag = float(gc.orthographic.ymag);
        cam.aspect = float(gc.orthographic.xmag / gc.orthographic.ymag);
    } else {
        cam.yfov = float(gc.perspective.yfov);
        cam.aspect = float(gc.perspective.aspectRatio);
    }
    cam.camera_name = gc.name;
    cam.node_name = m.nodes[node].name;
}

// The node's world frame without its scale: forward = -Z, up = +Y, right = +X, orthonormal.
void camera_frame(const glm::mat4& world, const std::string& where, Camera& cam) {
    cam.position = glm::vec3(world[3]);
    glm::vec3 forward = -glm::vec3(world[2]);
    glm::vec3 up = glm::vec3(world[1]);
    float fl = glm::length(forward);
    glm::vec3 right = glm::cross(forward, up);
    float rl = glm::length(right);
    if (!(fl > 0.0f) || !(rl > 0.0f) || !std::isfinite(fl) || !std::isfinite(rl) ||
        !all_finite(cam.position))
        fail(where + ": camera node has a degenerate transform");
    cam.forward = forward / fl;
    cam.right = right / rl;
    cam.up = glm::cross(cam.right, cam.forward);
}

// No usable camera: look down -Z at the bounds' centre from far enough that the bounding
// sphere (centre c, radius r = half the bounds' diagonal; r = 1 for empty or zero-size bounds)
// fits the vertical field of view pi/4: position = c + (0, 0, r / sin(yfov / 2)).
void frame_bounds(Scene& scene) {
    Camera cam;
    cam.yfov = std::numbers::pi_v<float> / 4.0f;
    cam.aspect = 0.0f;
    glm::vec3 centre(0.0f);
    float r = 1.0f;
    const bool empty = scene.bounds_lo.x > scene.bounds_hi.x ||
                       scene.bounds_lo.y > scene.bounds_hi.y ||
                       scene.bounds_lo.z > scene.bounds_hi.z;
    if (!empty) {
        centre = 0.5f * (scene.bounds_lo + scene.bounds_hi);
        float half = 0.5f * glm::length(scene.bounds_hi - scene.bounds_lo);
        if (half > 0.0f && std::isfinite(half)) r = half;
    }
    cam.position = centre + glm::vec3(0.0f, 0.0f, r / std::sin(cam.yfov / 2.0f));
    scene.camera = cam;
    scene.default_camera = true;
}

} // namespace drt::gltf
