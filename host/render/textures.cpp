// textures.cpp — packs what shaders/textures.glsl samples. Images go into one R32UI texel
// buffer, one RGBA8 texel a uint (unpackUnorm4x8 reads R from the low byte), each image once
// however many textures share it, and only the images a material's slot reaches; the device's
// maxTexelBufferElements bounds the total (vk/buffer.cpp says so in one line). The material
// slots and the per-triangle attributes exist only when some material is textured or some
// triangle has vertex colours: a scene without them uploads empty tables and
// scene_features() compiles the sampling out.
#include "render/textures.h"

#include <cstdlib>
#include <cstring>
#include <map>

namespace drt {

uint64_t texel_split() {
    const char* s = std::getenv("DRT_TEXEL_SPLIT");
    const unsigned long long n = s ? std::strtoull(s, nullptr, 10) : 0;
    return n > 0 && n < gpu::TEXEL_SPLIT ? n : gpu::TEXEL_SPLIT;
}

namespace {

uint32_t wrap_mode(int gltf) {
    return gltf == WRAP_CLAMP    ? gpu::TEXTURE_WRAP_CLAMP
           : gltf == WRAP_MIRROR ? gpu::TEXTURE_WRAP_MIRROR
                                 : gpu::TEXTURE_WRAP_REPEAT;
}

gpu::TextureSlot pack_slot(const TextureSlot& s) {
    gpu::TextureSlot g{};
    g.texture = s.used() ? s.texture : gpu::NONE;
    g.texcoord = s.texcoord;
    // transform is column-major 3x2: u' = t[0].x u + t[1].x v + t[2].x.
    g.u_row = glm::vec3(s.transform[0].x, s.transform[1].x, s.transform[2].x);
    g.v_row = glm::vec3(s.transform[0].y, s.transform[1].y, s.transform[2].y);
    return g;
}

} // namespace

TextureTable pack_textures(const Scene& scene, bool complete) {
    TextureTable t;
    bool any_slot = false;
    std::vector<bool> used(scene.textures.size(), false);
    for (const Material& m : scene.materials)
        for (const TextureSlot* s : {&m.base_color_texture, &m.metallic_roughness_texture,
                                     &m.emissive_texture, &m.normal_texture})
            if (s->used()) {
                any_slot = true;
                used[s->texture] = true;
            }
    if (!any_slot && scene.attributes.empty() && !complete) return t;

    std::map<uint32_t, uint32_t> image_offset;
    t.textures.resize(scene.textures.size(), gpu::TextureInfo{0, 0, 0, 0});
    for (size_t i = 0; i < scene.textures.size(); ++i) {
        const Texture& tex = scene.textures[i];
        if (!used[i]) continue;
        const Image8& im = scene.images[tex.image];
        auto [it, fresh] = image_offset.emplace(tex.image, uint32_t(t.texels.size()));
        if (fresh) {
            const size_t n = size_t(im.width) * im.height;
            if (t.texels.size() + n > 0xffffffffu)
                throw Error("too large: the textures hold more than 2^32 texels");
            const size_t at = t.texels.size();
            t.texels.resize(at + n);
            std::memcpy(&t.texels[at], im.rgba.data(), n * 4); // little-endian: R low
        }
        gpu::TextureInfo& g = t.textures[i];
        g.offset = it->second;
        g.width = im.width;
        g.height = im.height;
        g.flags = wrap_mode(tex.wrap_s) | wrap_mode(tex.wrap_t) << gpu::TEXTURE_WRAP_T_SHIFT |
                  (tex.nearest ? gpu::TEXTURE_NEAREST : 0u);
    }

    t.materials.reserve(scene.materials.size());
    for (const Material& m : scene.materials)
        t.materials.push_back({pack_slot(m.base_color_texture),
                               pack_slot(m.metallic_roughness_texture),
                               pack_slot(m.emissive_texture), pack_slot(m.normal_texture)});

    if (!scene.attributes.empty() || complete) {
        // By triangle, like the shading normals; a triangle without attributes reads UV 0,
        // colour 1 and no tangent. Tangents only serve normal maps.
        bool normal_maps = complete;
        for (const Material& m : scene.materials) normal_maps |= m.normal_texture.used();
        const size_t n = scene.triangles.size();
        const glm::vec4 one(1.0f);
        t.uvs.assign(n, gpu::TriangleCorners{});
        t.colors.assign(n, gpu::TriangleCorners{one, one, one});
        if (normal_maps) t.tangents.assign(n, gpu::TriangleCorners{});
        for (size_t i = 0; i < n; ++i) {
            const uint32_t a = scene.triangles[i].attributes;
            if (a == NO_INDEX) continue;
            const TriangleAttributes& s = scene.attributes[a];
            t.uvs[i] = {glm::vec4(s.uv[0][0], s.uv[1][0]), glm::vec4(s.uv[0][1], s.uv[1][1]),
                        glm::vec4(s.uv[0][2], s.uv[1][2])};
            t.colors[i] = {s.color[0], s.color[1], s.color[2]};
            if (normal_maps) t.tangents[i] = {s.tangent[0], s.tangent[1], s.tangent[2]};
        }
    }
    return t;
}

} // namespace drt
