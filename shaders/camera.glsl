// camera.glsl — primary rays. Pinhole: through the pixel sample on the view plane at unit
// distance along the view axis (Shirley 4.3). Orthographic (ORTHOGRAPHIC): from the pixel
// sample on the view rectangle about the camera's position, along the view axis (pbrt-v3
// 6.2.1). Thin lens (Suffern 10.2): the ray starts at a lens point l = aperture_radius *
// concentric_disk(u) and passes through the point where the lens-less ray meets the plane of
// focus, focus_distance along the view axis; with an orthographic camera (as pbrt-v3's does it)
// that is a telecentric lens, Mitsuba 3's `telecentric`.
#ifndef DRT_CAMERA_GLSL
#define DRT_CAMERA_GLSL

#include "bindings.glsl"
#include "intersect.glsl"
#include "motion.glsl"
#include "sampling.glsl"

// film: position in pixels, x right and y down from the top-left corner of the image.
Ray camera_ray(vec2 film, vec2 lens_u, float time) {
    float px = (2.0 * film.x / float(globals.width) - 1.0) * globals.view_half_height *
               globals.aspect;
    float py = (1.0 - 2.0 * film.y / float(globals.height)) * globals.view_half_height;
    vec3 right = globals.camera_right.xyz;
    vec3 up = globals.camera_up.xyz;
    vec3 forward = globals.camera_forward.xyz;
    vec3 origin = globals.camera_position.xyz;
    if (HAS_MOTION && globals.camera_motion != NONE) { // the camera's node moves too
        Affine m = pose(globals.camera_motion, time);
        origin = transform_point(m, origin);
        right = normalize(transform_vector(m, right));
        up = normalize(transform_vector(m, up));
        forward = normalize(transform_vector(m, forward));
    }
    vec3 d = forward;
    if (ORTHOGRAPHIC) origin += px * right + py * up; // the pixel's point on the view rectangle
    else d += px * right + py * up;                   // ... on the view plane at unit distance
    Ray ray;
    ray.origin = origin;
    ray.time = time;
    if (HAS_THIN_LENS) {
        vec3 focus = ray.origin + globals.focus_distance * d; // d's view-axis component is 1
        vec2 l = globals.aperture_radius * concentric_disk(lens_u);
        ray.origin += l.x * right + l.y * up;
        ray.dir = normalize(focus - ray.origin);
    } else {
        ray.dir = normalize(d);
    }
    return ray;
}

// The primary ray of one camera sample at film position `film`: the lens point and the time
// come from the sample's next dimensions, when the scene has a lens and motion. Both render
// kernels draw their camera rays through here, so they consume dimensions alike.
Ray camera_sample(vec2 film, inout Sampler s) {
    vec2 lens = HAS_THIN_LENS ? next_2d(s) : vec2(0.5);
    float time = globals.shutter_open;
    if (HAS_MOTION) time = mix(globals.shutter_open, globals.shutter_close, next_1d(s));
    pose_tracks(time); // every ray of the path sees the scene at this time
    return camera_ray(film, lens, time);
}

#endif
