// setup.h — from the command line to a scene and render settings: what drt render, drt info
// and drt view share, so an option cannot reach one front end and miss another. The Renderer
// itself comes from render/renderer.h's make_renderer(), which the tests call too.
#pragma once

#include "app/options.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace drt {

// Loads the scene the options name (with --camera), applies the environment options (--env,
// --background, ...; a scene with no light gets a white environment, which is warned of) and
// prints its warnings as one line.
Scene load_scene(const Options& options);

// The render the options ask for: image size (from the camera's aspect ratio where not
// given), spp, sampler, bounces, seed, light samples, the adaptive sampler's knobs, and the
// piece (--sample-range's first sample, --region, checked against the frame).
RenderSettings render_settings(const Options& options, const Scene& scene);

} // namespace drt
