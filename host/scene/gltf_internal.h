// gltf_internal.h — what the glTF loader's files (gltf.cpp, files.cpp, json_scan.cpp,
// gltf_schema*.cpp, accessors.cpp, extras.cpp, nodes.cpp, materials.cpp, meshes.cpp,
// spheres.cpp, cameras.cpp, lights.cpp) share: the tinygltf names, one-line errors and warnings,
// labels that name a place in the file, finite checks, and each file's entry points, in the
// order they run. Not part of drt's interface: only host/scene includes it.
#pragma once

#include "scene/animation.h"
#include "scene/gltf.h"
#include "scene/limits.h"
#include "scene/scene.h"

#include <tiny_gltf.h>

#include <filesystem>
#include <map>
#include <string_view>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace drt::gltf {

using tinygltf::Model;
using tinygltf::Value;

// Accessor component types (glTF 2.0 spec 3.6.2.2).
constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125,
              kFloat = 5126;

[[noreturn]] inline void fail(const std::string& what) {
    throw Error(what);
}

// Each warning once, in the order first seen.
struct Warnings {
    std::vector<std::string> list;
    void add(const std::string& w) {
        if (std::find(list.begin(), list.end(), w) == list.end()) list.push_back(w);
    }
    void count(const std::string& what, size_t n, const char* verb) {
        if (n > 0) add(what + " (" + std::to_string(n) + ") " + verb);
    }
};

inline std::string str(size_t i) {
    return std::to_string(i);
}

inline std::string label(const char* kind, const std::string& name, size_t i) {
    return name.empty() ? std::string(kind) + " " + str(i) : std::string(kind) + " '" + name + "'";
}
inline std::string node_label(const Model& m, size_t i) {
    return label("node", m.nodes[i].name, i);
}
inline std::string mesh_label(const Model& m, size_t i, size_t p) {
    return label("mesh", m.meshes[i].name, i) + " primitive " + str(p);
}

inline bool finite(double v) {
    return std::isfinite(v);
}
inline bool all_finite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), finite);
}
inline bool all_finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}
inline bool all_finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// ---- files.cpp: the scene file and the files it references ------------------------------------

// Where tinygltf may read files: inside `folder` (absolute, lexically normal), and only when
// `allowed` (a scene loaded from memory reaches no files).
struct FileAccess {
    std::filesystem::path folder;
    bool allowed = false;
    uint64_t bytes_read = 0; // by the callbacks so far, against limits::kMaxReadBytes
};
// The scene file's bytes, at most limits::kMaxFileBytes.
std::vector<unsigned char> read_scene_file(const std::string& path);
FileAccess file_access(const std::string& scene_path);
// tinygltf's file callbacks, reading only what `access` allows (it must outlive the parse).
tinygltf::FsCallbacks file_callbacks(FileAccess& access);
// A buffer's or image's URI (not a data URI) must be a relative path inside the scene's folder;
// returns it percent-decoded (as tinygltf decodes it).
std::string check_uri(const std::string& uri, const std::string& place);

// ---- json_scan.cpp: nesting depth and value count on the raw JSON -------------------------------

void scan_json(std::string_view text);

// ---- accessors.cpp: buffers, bufferViews, accessors -------------------------------------------

size_t component_size(int type);
void validate_buffers(const Model& m);
void validate_accessor(const Model& m, size_t i);
// A validated, non-matrix accessor as count x components floats, sparse values applied.
std::vector<float> read_floats(const Model& m, size_t i);
// A validated SCALAR unsigned accessor (indices).
std::vector<uint32_t> read_uints(const Model& m, size_t i);
// An accessor reference that must exist and must not be one of unknown type.
const tinygltf::Accessor& accessor_ref(const Model& m, int i, const std::set<int>& unknown,
                                       const std::string& where);

// ---- draco.cpp: KHR_draco_mesh_compression ---------------------------------------------------

// The index accessors of Draco-compressed primitives, by (mesh, primitive), which the schema
// check keeps out of tinygltf's sight (SchemaReport::draco_indices).
using DracoIndices = std::map<std::pair<size_t, size_t>, int>;
// Decodes every Draco-compressed primitive into buffers of its own and points its accessors at
// them, its indices given back from `indices` (the extension is then removed from the
// primitive); before the accessors are validated.
void decode_draco(Model& m, const DracoIndices& indices);

// ---- meshopt.cpp: EXT_meshopt_compression ----------------------------------------------------

// The placeholder buffers of compressed views, by index: their real byteLength (the schema
// check gave tinygltf one byte instead; SchemaReport::meshopt_placeholders).
using MeshoptPlaceholders = std::map<size_t, uint64_t>;
// Decodes every compressed bufferView into its place (the placeholders made their real size
// first); before the buffers and accessors are validated.
void decode_meshopt(Model& m, const MeshoptPlaceholders& placeholders);

// ---- extras.cpp: extras.drt and extension objects ---------------------------------------------

// extras.drt (or an extension object): nullptr when absent, Error when not an object.
const Value* drt_object(const Value& extras, const std::string& where);
std::optional<double> opt_number(const Value* obj, const char* key, const std::string& where);
const Value* extension(const tinygltf::ExtensionMap& ext, const char* name,
                       const std::string& where);

// ---- nodes.cpp: hierarchy, traversal, the animation rig, motion tracks -------------------------

// Validates node references and that the hierarchy is a forest; returns each node's parent.
std::vector<int32_t> validate_nodes(const Model& m);
// The roots drt renders: the default scene's, scenes[0]'s, or (no scenes) every root node.
// Returns the index of the scene used, -1 for none.
int scene_roots(const Model& m, const std::vector<int32_t>& parent, std::vector<int>& roots);
// Depth-first pre-order from the roots, in list order: the order cameras are found in.
std::vector<size_t> traverse(const Model& m, const std::vector<int>& roots);
Rig build_rig(const Model& m, const std::vector<int32_t>& parent, const std::set<int>& unknown,
              Scene& scene, Warnings& warnings);
// Motion tracks of the `targets` (the nodes that carry geometry, a light or the camera, in
// traversal order) whose world matrix changes while the shutter is open; returns each node's
// track index or STATIC. Nothing moves when the shutter is closed. Costs what moves: the
// targets that animated nodes move, times their sample times (animation.h, MovingSet).
std::vector<uint32_t> motion_tracks(const Model& m, const Rig& rig,
                                    const std::vector<glm::mat4>& world_open,
                                    const std::vector<uint32_t>& targets, Scene& scene);

// ---- textures.cpp: images, samplers, textures, a material's textureInfo -----------------------

// Images decoded while tinygltf parses (its LoadImageData callback), by image index, and why
// those that failed did.
struct ImageStore {
    std::vector<Image8> decoded;
    std::map<int, std::string> failures;
    uint64_t bytes = 0; // decoded so far, against limits::kMaxImageBytes
};
bool decode_image(tinygltf::Image* image, const int index, std::string* err, std::string* warn,
                  int req_width, int req_height, const unsigned char* bytes, int size,
                  void* user);
// Scene::images and Scene::textures; one warning for each used image that has no pixels.
void convert_images(const Model& m, ImageStore& store, Warnings& warnings, Scene& scene);
// A textureInfo (texCoord given separately: a normalTexture's is its own struct's) as a slot
// of the Scene's textures, with KHR_texture_transform; unused when its image is missing.
TextureSlot texture_slot(const Model& m, const Scene& scene, const tinygltf::TextureInfo& info,
                         double texcoord, const std::string& where, Warnings& warnings);

// ---- materials.cpp ----------------------------------------------------------------------------

// Needs scene.textures (convert_images) for its texture slots.
Material convert_material(const Model& m, size_t i, const Scene& scene, Warnings& warnings);

// ---- meshes.cpp: mesh primitives --------------------------------------------------------------

struct LocalTriangle {
    glm::vec3 p[3];
    glm::vec3 n[3];
    bool has_normals = false;
    uint32_t material = 0;
    uint32_t attributes = NO_INDEX; // into LocalMesh::attributes (tangents in the mesh's space)
};

struct LocalMesh {
    std::vector<LocalTriangle> triangles;
    std::vector<TriangleAttributes> attributes; // only of primitives whose material needs them
};

// Validates every mesh (used or not) and decodes it once, in its own space; instances share it.
// A primitive carries TriangleAttributes when its material is textured or it has COLOR_0;
// tangents are generated from the normal texture's UVs when the file has none.
std::vector<LocalMesh> decode_meshes(const Model& m, const std::set<int>& unknown,
                                     const std::vector<size_t>& order,
                                     const std::vector<Material>& materials, uint64_t max_triangles,
                                     Warnings& warnings);
void instance_mesh(const LocalMesh& mesh, const glm::mat4& world, uint32_t node, uint32_t motion,
                   const std::string& where, Scene& scene);
// Per-vertex tangents of an indexed triangle list (3 indices a triangle) from its UVs (see
// meshes.cpp): xyz unit and orthogonal to the vertex normal, w the handedness; zero where the
// UVs give no direction.
std::vector<glm::vec4> generate_tangents(const std::vector<glm::vec3>& positions,
                                         const std::vector<glm::vec3>& normals,
                                         const std::vector<glm::vec2>& uvs,
                                         const std::vector<uint32_t>& indices);

// ---- spheres.cpp ------------------------------------------------------------------------------

// Node extras {"drt": {"sphere": {"radius": r, "material": m}}}; radius defaults to 1.
bool has_sphere(const Model& m, size_t i);
void add_sphere(const Model& m, size_t i, const glm::mat4& world, uint32_t motion, Scene& scene);

// ---- cameras.cpp ------------------------------------------------------------------------------

void validate_cameras(const Model& m);
// The camera node: by node name, then camera name, else the first camera found.
// Returns -1 when the scene has none and no name was asked for.
int choose_camera(const Model& m, const std::vector<size_t>& order, const std::string& wanted,
                  Scene& scene);
// Thin lens and shutter from extras.drt of the camera object, else of its node.
void read_lens(const Model& m, size_t node, Camera& cam);
// The node's world frame without its scale: forward = -Z, up = +Y, right = +X, orthonormal.
void camera_frame(const glm::mat4& world, const std::string& where, Camera& cam);
// No usable camera: a default camera that frames the scene's bounds.
void frame_bounds(Scene& scene);

// ---- lights.cpp: punctual lights and the background -------------------------------------------

// A light index of node.extensions.KHR_lights_punctual, -1 when the node has none.
int node_light(const Model& m, size_t i);
void validate_lights(const Model& m, Warnings& warnings);
PunctualLight convert_light(const Model& m, size_t li, const glm::mat4& world,
                            const std::string& where);
// The scene's extras.drt.background, if it gives one (black included).
std::optional<glm::vec3> read_background(const Model& m, int s);

} // namespace drt::gltf
