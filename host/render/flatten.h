// flatten.h — from a loaded Scene to the flat arrays the kernels read (shaders/layout.h): the
// packers of each concept (materials.cpp, motion.cpp, geometry.cpp, lights.cpp) and the BVH
// over all primitives (bvh.cpp). What the kernel is compiled with is decided from the result
// by scene_features() (features.h), nowhere else.
#pragma once

#include "layout.h"
#include "render/bvh.h"
#include "scene/scene.h"

#include <cstdint>
#include <vector>

namespace drt {

// Everything the kernel reads about the scene, as flat arrays. Primitive ids put the triangles
// first, then the spheres (sphere i is primitive triangles.size() + i).
struct FlatScene {
    std::vector<gpu::BvhNode> nodes;
    std::vector<uint32_t> prim_index;
    std::vector<gpu::Triangle> triangles;
    std::vector<gpu::TriangleNormals> normals; // empty when no triangle has shading normals
    std::vector<gpu::Sphere> spheres;
    std::vector<gpu::Material> materials;
    std::vector<gpu::AreaLight> lights;
    std::vector<gpu::PunctualLight> punctual;
    std::vector<gpu::MotionTrack> tracks; // empty unless something moves while the shutter is open
    std::vector<gpu::MotionKey> keys;
    // Textures (render/textures.h): all empty when no material is textured and no triangle
    // has vertex colours.
    std::vector<gpu::TextureInfo> textures;
    std::vector<uint32_t> texels;
    // 0, or the texels the first images binding holds when they are more than one takes
    // (gpu::TEXEL_SPLIT; render/textures.h, texel_split()): the rest go to BINDING_TEXELS_HIGH.
    uint32_t texel_split = 0;
    std::vector<gpu::MaterialTextures> material_textures;
    std::vector<gpu::TriangleCorners> uvs, colors, tangents; // render/textures.h
    // The environment map (render/environment.h): rgb and pdf per pixel, then its cdfs; both
    // empty when the background is uniform.
    std::vector<glm::vec4> env_texels;
    std::vector<float> env_cdf;
    uint32_t env_width = 0, env_height = 0;
    // A uniform background that emits, sampled as a light (Scene::sample_background).
    bool background_light = false;
    // The spheres diffuse bounces are guided toward (render/guiding.h), by Sphere[] index.
    std::vector<uint32_t> guide_spheres;
    // At most gpu::SPHERE_LIST_MAX spheres stay out of the BVH, which then holds the triangles
    // alone, and every ray tests each sphere (shaders/bvh.glsl, FEATURE_SPHERE_LIST): on
    // lavapipe a leaf that may hold either kind runs both tests for each primitive.
    bool spheres_listed = false;
    // At most gpu::TRIANGLE_LIST_MAX triangles, beside listed spheres or none, are listed too:
    // no tree.
    bool triangles_listed = false;
    Bvh bvh; // the tree's statistics (its arrays are moved into nodes and prim_index)
};

FlatScene flatten(const Scene& scene, const BvhOptions& bvh_options = {});

} // namespace drt
