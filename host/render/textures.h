// textures.h — the texture tables of shaders/textures.glsl: every image a material uses, its
// texels packed back to back; each glTF texture's place and sampler; each material's slots;
// each triangle's vertex attributes (UVs, COLOR_0, tangents: a table each). Empty when nothing
// needs them.
#pragma once

#include "layout.h"
#include "scene/scene.h"

#include <vector>

namespace drt {

struct TextureTable {
    std::vector<gpu::TextureInfo> textures;           // by glTF texture
    std::vector<uint32_t> texels;                     // RGBA8, R in the low byte
    std::vector<gpu::MaterialTextures> materials;     // by material, or empty
    // By triangle, or empty: UVs and colours when any triangle has attributes, tangents when
    // a material has a normal map too (shaders/layout.h, TriangleCorners).
    std::vector<gpu::TriangleCorners> uvs, colors, tangents;
};

// The texels the first images binding takes (gpu::TEXEL_SPLIT); DRT_TEXEL_SPLIT=N in the
// environment sets a smaller N > 0, so that tests can split a small scene's images.
uint64_t texel_split();

// `complete`: the slots and attributes even for a scene without textures (all_features_forced).
TextureTable pack_textures(const Scene& scene, bool complete = false);

} // namespace drt
