// gltf.h — loads a glTF 2.0 file (.gltf or .glb) with tinygltf into a drt::Scene, following
// docs/conventions.md's scene conventions. Throws drt::Error with one clear line for anything it
// cannot load.
#pragma once

#include "scene/limits.h"
#include "scene/scene.h"

#include <span>
#include <string>

namespace drt {

struct LoadOptions {
    // `--camera NAME`: matches a camera node's name first, then a camera's name; an unknown
    // name is an Error. Empty: the first node with a camera in the scene.
    std::string camera;
    // Triangles the scene may have after instancing (limits.h, kMaxSceneTriangles); the fuzz
    // targets lower it to keep each input within their memory limit.
    uint64_t max_triangles = limits::kMaxSceneTriangles;
};

// Material index i of the file becomes Scene::materials[i + 1]; [0] is drt's default.
// The scene is posed by its animations at the chosen camera's shutterOpen (0 by default).
Scene load_gltf(const std::string& path, const LoadOptions& options = {});

// The same from a file already in memory (fuzzing, tests): `name` stands for its path in
// messages, and it reaches no other files (its buffers must be data URIs or a GLB chunk).
Scene load_gltf_memory(std::span<const unsigned char> bytes, const std::string& name,
                       const LoadOptions& options = {});

} // namespace drt
