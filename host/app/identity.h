// identity.h — what names a render, so that its pieces can be checked to belong together:
// the scene's content hash (the file's bytes and the external buffers and images it
// references), the packed camera's hash, drt's version and the device, and from those and
// the settings a partial's header (image/partial.h).
#pragma once

#include "app/options.h"
#include "image/partial.h"
#include "layout.h"
#include "render/renderer.h"

#include <string>

namespace drt {

namespace vk {
class Context;
}

// 64-bit FNV-1a, as 16 hex digits: over the scene file, then over each external file its
// glTF JSON names in "buffers" and "images" (data: URIs are in the file already), each
// preceded by its length. Content only: the same scene at another path hashes the same.
std::string scene_hash(const std::string& path);
// What a render's pixels depend on besides its settings: scene_hash of the scene, and, when
// given, the environment options (--env's file, --env-rotate, --env-intensity, --background),
// so that pieces lit differently never merge. Equal to scene_hash without them.
std::string content_hash(const Options& o);

// FNV-1a of the camera's words in the kernels' constants (frame, field of view, aspect,
// lens, shutter, motion track): the exact camera, moved by the viewer or not.
std::string camera_pose_hash(const gpu::SceneGlobals& globals);

// drt's version and the commit it was built from (cmake/version.cmake).
const char* drt_version();
// The device's name, PCI ids and driver version: what makes rounding differ.
std::string device_description(const vk::Context& ctx);

// The header of a partial of this render: settings, camera, scene hash and provenance, the
// piece being settings.first_sample .. `end` of settings.region (resolved).
PartialInfo identify_render(const std::string& scene_path, const std::string& scene_hash,
                            const std::string& camera_name, const RenderSettings& settings,
                            const gpu::SceneGlobals& globals, uint32_t end,
                            const std::string& device);

} // namespace drt
