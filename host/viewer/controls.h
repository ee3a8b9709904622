// controls.h — what the viewer's user controls and how input moves it: the view camera (orbit
// about a pivot, pan, dolly, fly), the lens, and the table of keys. Pure camera arithmetic,
// no window: viewer.cpp maps GLFW events onto these.
#pragma once

#include "layout.h"
#include "scene/scene.h"

#include <array>
#include <glm/glm.hpp>

namespace drt {

// ---- Knobs, with their reasons ------------------------------------------------------------------
// Camera motion per input event, relative to the scene's size or the pivot distance.
constexpr float ORBIT_RADIANS_PER_PIXEL = 0.005f;
constexpr float DOLLY_PER_WHEEL_STEP = 0.85f; // distance to the pivot, times this per notch
constexpr float FLY_STEP = 0.02f;             // of the bounds' diagonal, per key press/repeat
constexpr float MIN_PIVOT_DISTANCE = 1e-3f;   // of the diagonal: dolly never passes the pivot
// Forward never gets closer than this to straight up or down: orbiting past the pole would
// flip the image.
constexpr float MAX_PITCH_COS = 0.995f;
// Aperture steps: ] opens a pinhole to APERTURE_FIRST of the diagonal, then multiplies.
constexpr float APERTURE_FIRST = 0.002f;
constexpr float APERTURE_STEP = 1.5f;
constexpr float EXPOSURE_STEP = 0.5f; // EV per - or =

// The samplers the keys choose, in one place: key 1 + index.
constexpr std::array<uint32_t, 5> SAMPLERS = {gpu::SAMPLER_RANDOM, gpu::SAMPLER_REGULAR,
                                              gpu::SAMPLER_JITTERED, gpu::SAMPLER_SOBOL,
                                              gpu::SAMPLER_ADAPTIVE};

struct KeyHelp {
    const char* keys;
    const char* what;
};
extern const std::array<KeyHelp, 14> KEYS;

// The camera the user moves, starting as the scene's.
struct ViewCamera {
    glm::vec3 position, right, up, forward;
    glm::vec3 pivot; // what orbit turns around and dolly approaches
    float aperture = 0.0f;
    float focus = 1.0f;
    float yfov = 0.785398163f;
    float ymag = 0.0f; // > 0: orthographic, the view's half height (Camera::ymag)

    // The scene's camera, its pivot at the bounds' centre's depth (half the diagonal ahead
    // when the centre is behind it).
    static ViewCamera of(const Scene& scene, float diagonal);
    // `scene_camera` (shutter, motion, aspect) seen from here; without motion the shutter
    // closes at its opening (no blur).
    Camera camera(const Camera& scene_camera, bool motion) const;

    void orbit(float dx_pixels, float dy_pixels);
    // Moves camera and pivot so the pivot's plane follows the cursor, for an image
    // `image_height` pixels high.
    void pan(float dx_pixels, float dy_pixels, uint32_t image_height);
    // Towards or away from the pivot; an orthographic view, whose image the distance does not
    // change, zooms instead (its ymag scales as the distance would).
    void dolly(float wheel_steps, float diagonal);
    void fly(glm::vec3 move);
    // ] and [: open by a step (from a pinhole: to APERTURE_FIRST of the diagonal), close by one.
    void open_aperture(float diagonal);
    void close_aperture(float diagonal);
    // The lens-less ray through framebuffer position (x, y) of a width x height image, as
    // camera.glsl builds it: its direction's view-axis component is 1, so a hit's t is a focus
    // distance.
    struct Ray {
        glm::vec3 origin, dir;
    };
    Ray ray_through(float x, float y, float width, float height) const;
};

} // namespace drt
