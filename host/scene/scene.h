// scene.h — what a glTF file says, in drt's own terms: world-space triangles and spheres,
// materials, emitters, punctual lights, cameras and the background (docs/conventions.md, "Scene
// conventions"). The loader (gltf.cpp) fills it; the renderer flattens it into the buffers of
// shaders/layout.h. Nothing here knows about Vulkan.
#pragma once

#include "error.h"

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace drt {

// Marks a primitive, light or camera that does not move.
inline constexpr uint32_t STATIC = 0xffffffffu;
// Marks an absent index (a texture slot without a texture, a triangle without attributes).
inline constexpr uint32_t NO_INDEX = 0xffffffffu;

// How a moving node carries its geometry over the shutter: relative[k] = world(times[k]) *
// inverse(world(shutter_open)), so geometry stored as posed at shutter_open reaches its pose
// at times[k] through relative[k]. Between keys the matrices are interpolated linearly (the
// renderer's definition of the motion): exact for LINEAR translation and scale, within
// MOTION_MAX_STEP_DEGREES of the true arc for rotations and within MOTION_MAX_SAGITTA of the
// distance travelled for CUBICSPLINE paths; STEP keys appear twice, just before and at their
// time, so jumps stay jumps.
struct MotionTrack {
    std::vector<float> times;        // non-decreasing, first = shutter_open, last = close
    std::vector<glm::mat4> relative; // one per time
};

// A material's use of a texture (glTF 2.0 spec 3.9.3 textureInfo, KHR_texture_transform):
// Scene::textures[texture] read at TEXCOORD_<texcoord> mapped by transform, the 2x3 affine
// matrix T * R * S of the extension (column-major: uv' = transform * (u, v, 1)).
struct TextureSlot {
    uint32_t texture = NO_INDEX;
    uint32_t texcoord = 0;     // 0 or 1
    glm::mat3x2 transform{1.0f};
    bool used() const { return texture != NO_INDEX; }
};

enum class AlphaMode { Opaque, Mask, Blend };

// The index of refraction that stands for KHR_materials_ior's ior 0, "positive infinity"
// (Fresnel 1 at every angle): see host/scene/materials.cpp.
inline constexpr float INFINITE_IOR = 1e18f;

struct Material {
    glm::vec3 base_color{0.8f};
    float alpha = 1.0f; // baseColorFactor's alpha
    float metallic = 0.0f;
    float roughness = 1.0f;
    float transmission = 0.0f;
    float ior = 1.5f;
    glm::vec3 emission{0.0f}; // emissiveFactor x emissiveStrength, W/(m^2 sr)
    bool double_sided = false;
    std::string name;
    // Textures (docs/conventions.md, "Textures"): each multiplies its factor above.
    TextureSlot base_color_texture; // sRGB rgb, linear alpha
    TextureSlot metallic_roughness_texture; // B metal, G roughness
    TextureSlot emissive_texture;   // sRGB
    TextureSlot normal_texture;     // tangent space
    float normal_scale = 1.0f;
    AlphaMode alpha_mode = AlphaMode::Opaque;
    float alpha_cutoff = 0.5f;

    bool textured() const {
        return base_color_texture.used() || metallic_roughness_texture.used() ||
               emissive_texture.used() || normal_texture.used();
    }

    bool emits() const { return emission.x > 0.0f || emission.y > 0.0f || emission.z > 0.0f; }
};

// The vertex attributes of a triangle beyond position and normal, for textures: TEXCOORD_0 and
// _1 (zero when absent), COLOR_0 (linear RGBA, 1 when absent), and the world-space TANGENT
// (xyz unit, w = handedness +-1; generated from the UVs when the file has none, meshes.cpp).
struct TriangleAttributes {
    glm::vec2 uv[2][3]{};
    glm::vec4 color[3]{glm::vec4(1.0f), glm::vec4(1.0f), glm::vec4(1.0f)};
    glm::vec4 tangent[3]{};
};

struct Triangle {
    glm::vec3 p[3]; // world space
    glm::vec3 n[3]; // world-space unit shading normals (the face normal when absent)
    bool has_normals = false;
    uint32_t attributes = NO_INDEX; // index into Scene::attributes
    uint32_t material = 0;    // index into Scene::materials
    uint32_t node = 0;        // the glTF node that owns it
    uint32_t motion = STATIC; // index into Scene::motions
};

// A decoded image: 8-bit RGBA, row 0 at the top (glTF's UV (0, 0) is its first texel).
struct Image8 {
    std::string name; // for messages and `drt info`: the image's name, else its URI, else index
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba;
    bool ok() const { return width > 0 && !rgba.empty(); }
};

// Sampler wrap modes and filters as glTF's numbers (spec 5.26, sampler).
inline constexpr int WRAP_REPEAT = 10497, WRAP_CLAMP = 33071, WRAP_MIRROR = 33648;
inline constexpr int FILTER_NEAREST = 9728, FILTER_LINEAR = 9729;

// A glTF texture: an image and how it is sampled.
struct Texture {
    uint32_t image = 0; // index into Scene::images
    int wrap_s = WRAP_REPEAT;
    int wrap_t = WRAP_REPEAT;
    bool nearest = false; // magFilter NEAREST; otherwise bilinear
    std::string name;
};

struct Sphere {
    glm::vec3 center{0.0f};
    float radius = 1.0f;
    uint32_t material = 0;
    uint32_t node = 0;
    uint32_t motion = STATIC;
};

enum class PunctualKind { Point, Spot, Directional };

struct PunctualLight {
    PunctualKind kind = PunctualKind::Point;
    glm::vec3 position{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f}; // unit, the way the light shines (node's -Z)
    glm::vec3 intensity{1.0f};              // colour x intensity (W/sr, or W/m^2 directional)
    float inner_cone = 0.0f;                // radians
    float outer_cone = 0.785398163f;        // radians, glTF default pi/4
    std::string name;
    uint32_t motion = STATIC;
};

struct Camera {
    std::string node_name;
    std::string camera_name;
    glm::vec3 position{0.0f};
    glm::vec3 right{1.0f, 0.0f, 0.0f}; // unit world axes of the camera node
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    glm::vec3 forward{0.0f, 0.0f, -1.0f}; // the view axis, node's -Z
    float yfov = 0.785398163f;            // radians (perspective)
    float ymag = 0.0f;                    // > 0: orthographic, the view's half height (glTF ymag)
    float aspect = 0.0f;                  // 0 when the glTF gives none
    float aperture_radius = 0.0f;         // 0: pinhole
    float focus_distance = 1.0f;          // along the view axis
    float shutter_open = 0.0f;
    float shutter_close = 0.0f;
    uint32_t motion = STATIC; // the camera's node may move too
};

// An equirectangular environment map (--env; docs/conventions.md, "Background"): pixel (i, j),
// row 0 at the top, is the radiance around the local direction of u = (i + 0.5) / width,
// v = (j + 0.5) / height, theta = pi v from +Y, phi = 2 pi u with the centre column u = 1/2
// towards -Z and u = 3/4 towards +X (DESIGN.md; Mitsuba 3's `envmap` turned half a turn about
// +Y); world = R_y(rotation) local.
struct EnvironmentMap {
    uint32_t width = 0; // 0: none
    uint32_t height = 0;
    std::vector<glm::vec3> radiance; // width * height, row 0 at the top (+Y)
    float rotation = 0.0f;           // radians about +Y, right-handed
};

// --sample-background: a uniform background as a light too (next-event estimation + MIS)
// always, never, or only when it is the scene's one light (Auto, the default).
enum class BackgroundSampling { Auto, On, Off };

// --guide: diffuse bounces partly aimed at the mirror balls of a scene lit by area lights
// (Auto, the default; host/render/guiding.h), or never.
enum class Guiding { Auto, Off };

struct Scene {
    std::vector<Triangle> triangles;
    std::vector<TriangleAttributes> attributes; // of the triangles that have any
    std::vector<Sphere> spheres;
    std::vector<Material> materials; // materials[0] is always drt's default (diffuse grey 0.8)
    std::vector<PunctualLight> punctual_lights;
    Camera camera;               // the one chosen (LoadOptions::camera), or the default
    bool default_camera = false; // true: the file had no usable camera; `camera` frames bounds
    std::vector<std::string> camera_names; // every perspective camera found, "node/camera"
    uint32_t animation_count = 0;          // glTF animations that move nodes
    uint32_t animated_nodes = 0;           // nodes moved by them
    std::vector<MotionTrack> motions;      // of the nodes that move while the shutter is open
    glm::vec3 background{0.0f}; // uniform radiance of rays that leave the scene
    // Whether the file gave the background (extras.drt.background), black included: a scene
    // that gives one is not lit by the white environment of a scene without light.
    bool background_given = false;
    // Whether the uniform background is sampled by next-event estimation too
    // (--sample-background; flatten.cpp decides `Auto`, features.cpp says what it costs).
    BackgroundSampling sample_background = BackgroundSampling::Auto;
    Guiding guiding = Guiding::Auto; // --guide
    EnvironmentMap environment; // when it has pixels, it replaces the background
    std::vector<Image8> images;     // glTF's images, in its order (a failed one is empty)
    std::vector<Texture> textures;  // glTF's textures, in its order
    bool occlusion_textures = false; // some material has one (ignored: drt traces occlusion)
    std::vector<std::string> warnings; // ignored features etc., shown as one line by the CLI

    // World bounds of all geometry (lo > hi when there is none).
    glm::vec3 bounds_lo{1e30f};
    glm::vec3 bounds_hi{-1e30f};
};

} // namespace drt
