// flatten.cpp — the Scene as the kernels' flat arrays: materials, motion, geometry and the
// BVH over it, the light tables. Each concept's packer lives in its own file; this only
// orders them (the lights need the geometry records, the BVH the motion).
#include "render/flatten.h"

#include "render/environment.h"
#include "render/features.h"
#include "render/geometry.h"
#include "render/guiding.h"
#include "render/lights.h"
#include "render/materials.h"
#include "render/motion.h"
#include "render/textures.h"

#include <numeric>

namespace drt {
namespace {

template <class T> void permute(std::vector<T>& v, const std::vector<uint32_t>& old_of_new) {
    if (v.empty()) return;
    std::vector<T> out;
    out.reserve(old_of_new.size());
    for (uint32_t old : old_of_new) out.push_back(v[old]);
    v = std::move(out);
}

// Renumbers the triangles in the order the BVH's leaves name them, and every table by
// triangle with them. In a tree of triangles alone prim_index becomes the identity, so the
// traversal reads a leaf's triangles at [first, first + count) without it (bvh.glsl,
// TREE_OF_TRIANGLES: one texel fetch fewer per triangle tested), and a leaf's triangles lie
// together in memory. A tree that holds spheres too keeps the index, renumbered. Listed
// triangles (no tree) keep their order.
void order_triangles_as_leaves(FlatScene& f) {
    const uint32_t nt = uint32_t(f.triangles.size());
    if (nt == 0 || f.triangles_listed) return;
    // prim_index is a permutation of the tree's primitives (bvh.h); with spheres in the tree,
    // its triangles are the ids below nt.
    const bool triangles_alone = f.prim_index.size() == nt;
    std::vector<uint32_t> old_of_new;
    if (triangles_alone) {
        old_of_new = f.prim_index;
    } else {
        old_of_new.reserve(nt);
        for (uint32_t p : f.prim_index)
            if (p < nt) old_of_new.push_back(p);
    }
    permute(f.triangles, old_of_new);
    permute(f.normals, old_of_new);
    permute(f.uvs, old_of_new);
    permute(f.colors, old_of_new);
    permute(f.tangents, old_of_new);
    // The inverse, only where something names triangles by id (10M random writes cost a
    // good part of a second).
    bool triangle_lights = false;
    for (const gpu::AreaLight& l : f.lights) triangle_lights |= l.kind != gpu::LIGHT_SPHERE;
    std::vector<uint32_t> new_of_old;
    if (triangle_lights || !triangles_alone) {
        new_of_old.resize(nt);
        for (uint32_t k = 0; k < nt; ++k) new_of_old[old_of_new[k]] = k;
    }
    if (triangles_alone)
        std::iota(f.prim_index.begin(), f.prim_index.end(), 0u);
    else
        for (uint32_t& p : f.prim_index)
            if (p < nt) p = new_of_old[p];
    for (gpu::AreaLight& l : f.lights) {
        if (l.kind != gpu::LIGHT_SPHERE) l.prim = new_of_old[l.prim];
        if (l.kind == gpu::LIGHT_QUAD) l.partner = new_of_old[l.partner];
    }
}

} // namespace

FlatScene flatten(const Scene& scene, const BvhOptions& bvh_options) {
    FlatScene f;
    f.materials = pack_materials(scene.materials);
    MotionTable motion = pack_motion(scene);
    const bool moving = !motion.tracks.empty();
    f.tracks = std::move(motion.tracks);
    f.keys = std::move(motion.keys);

    std::vector<Aabb> bounds = primitive_bounds(scene, moving);
    f.spheres_listed = !scene.spheres.empty() && scene.spheres.size() <= gpu::SPHERE_LIST_MAX;
    f.triangles_listed = (f.spheres_listed || scene.spheres.empty()) &&
                         !scene.triangles.empty() &&
                         scene.triangles.size() <= gpu::TRIANGLE_LIST_MAX;
    if (f.triangles_listed) bounds.clear();
    else if (f.spheres_listed) bounds.resize(scene.triangles.size());
    f.bvh = build_bvh(bounds, bvh_options);
    // Traversal packs a node's first child or primitive into 32 - NODE_REF_COUNT_BITS bits.
    if (f.bvh.nodes.size() >= (size_t(1) << (32 - gpu::NODE_REF_COUNT_BITS)))
        throw Error("too large: " + std::to_string(f.bvh.nodes.size()) +
                    " BVH nodes, drt's traversal addresses 2^" +
                    std::to_string(32 - gpu::NODE_REF_COUNT_BITS));
    f.nodes = std::move(f.bvh.nodes);
    f.prim_index = std::move(f.bvh.prim_index);

    GeometryTable geometry = pack_geometry(scene, moving);
    f.lights = pack_area_lights(scene, geometry);
    f.triangles = std::move(geometry.triangles);
    f.normals = std::move(geometry.normals);
    f.spheres = std::move(geometry.spheres);
    f.punctual = pack_punctual_lights(scene, moving);
    TextureTable textures = pack_textures(scene, all_features_forced());
    f.textures = std::move(textures.textures);
    f.texels = std::move(textures.texels);
    f.texel_split = f.texels.size() > texel_split() ? uint32_t(texel_split()) : 0u;
    f.material_textures = std::move(textures.materials);
    f.uvs = std::move(textures.uvs);
    f.colors = std::move(textures.colors);
    f.tangents = std::move(textures.tangents);
    order_triangles_as_leaves(f);
    pack_environment(scene.environment, f);
    // Auto: when the background is the only light, next-event estimation has nothing else to
    // aim at, and Mitsuba 3 samples a constant emitter the same way; beside other lights the
    // extra shadow ray costs more than it saves (features.cpp).
    const bool emits = f.env_texels.empty() &&
                       glm::max(scene.background.x,
                                glm::max(scene.background.y, scene.background.z)) > 0.0f;
    const bool alone = f.lights.empty() && f.punctual.empty();
    f.background_light = emits && (scene.sample_background == BackgroundSampling::On ||
                                   (scene.sample_background == BackgroundSampling::Auto && alone));
    f.guide_spheres = guide_targets(f, scene.guiding);
    return f;
}

} // namespace drt
