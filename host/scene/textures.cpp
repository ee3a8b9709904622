// textures.cpp — glTF images, samplers and textures (glTF 2.0 spec 3.8) as the Scene's Image8
// and Texture, and a material's textureInfo (3.9.3) with KHR_texture_transform as a
// TextureSlot. Images are decoded by stb_image (PNG and JPEG, the two formats core glTF
// allows; anything else stb decodes is taken too) or, for EXT_texture_webp's WebP images, by
// libwebp, to 8-bit RGBA while tinygltf parses, from a data URI, a file inside the scene's
// folder (files.cpp's policy) or a GLB buffer view. An image that is missing or does not
// decode is one warning naming it, and the materials that use it fall back to their factors
// (docs/conventions.md, "Textures").
#include "scene/gltf_internal.h"

#include <stb_image.h>
#include <webp/decode.h>

#include <cmath>
#include <cstring>

namespace drt::gltf {

namespace {

std::string image_name(const tinygltf::Image& im, size_t i) {
    if (!im.name.empty()) return "image '" + im.name + "'";
    if (!im.uri.empty() && im.uri.rfind("data:", 0) != 0) return "image \"" + im.uri + "\"";
    return "image " + str(i);
}

// The image a texture samples: EXT_texture_webp's WebP where the texture has one (the core
// source is then the fallback for viewers without WebP), else the core source; -1 for none.
// The schema check has made the extension's source an index into the images.
int texture_source(const tinygltf::Texture& t) {
    auto webp = t.extensions.find("EXT_texture_webp");
    if (webp != t.extensions.end() && webp->second.Has("source") &&
        webp->second.Get("source").IsInt())
        return webp->second.Get("source").Get<int>();
    return t.source;
}

} // namespace

// tinygltf's LoadImageData callback: decodes into the ImageStore (user), never fails the load.
bool decode_image(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                  const unsigned char* bytes, int size, void* user) {
    ImageStore& store = *static_cast<ImageStore*>(user);
    if (index < 0) return true;
    if (store.decoded.size() <= size_t(index)) store.decoded.resize(size_t(index) + 1);
    Image8& out = store.decoded[size_t(index)];
    auto failed = [&](const std::string& why) {
        store.failures[index] = why;
        return true; // the material falls back to its factors; the file still loads
    };
    // A WebP file is a RIFF container of form "WEBP" (its magic, whatever the mimeType says).
    const bool webp = bytes && size >= 12 && std::memcmp(bytes, "RIFF", 4) == 0 &&
                      std::memcmp(bytes + 8, "WEBP", 4) == 0;
    auto stb_failure = [](const char* otherwise) {
        return std::string("cannot be decoded (") +
               (stbi_failure_reason() ? stbi_failure_reason() : otherwise) + ")";
    };
    int w = 0, h = 0, comp = 0;
    if (webp && !WebPGetInfo(bytes, size_t(size), &w, &h)) return failed("is not a readable WebP");
    if (!webp && (!bytes || size <= 0 || !stbi_info_from_memory(bytes, size, &w, &h, &comp)))
        return failed(stb_failure("unknown format"));
    if (w <= 0 || h <= 0 || uint64_t(w) * uint64_t(h) > limits::kMaxImageTexels)
        return failed("is " + std::to_string(w) + " x " + std::to_string(h) +
                      " texels, over drt's limit of " + str(limits::kMaxImageTexels));
    const uint64_t bytes_needed = uint64_t(w) * uint64_t(h) * 4;
    if (store.bytes + bytes_needed > limits::kMaxImageBytes)
        return failed("would take the decoded images over drt's limit of " +
                      str(limits::kMaxImageBytes >> 20) + " MiB");
    if (webp) {
        out.rgba.resize(bytes_needed);
        if (!WebPDecodeRGBAInto(bytes, size_t(size), out.rgba.data(), out.rgba.size(), w * 4)) {
            out.rgba.clear();
            return failed("cannot be decoded (a damaged WebP)");
        }
    } else {
        unsigned char* px = stbi_load_from_memory(bytes, size, &w, &h, &comp, 4);
        if (!px) return failed(stb_failure("unknown"));
        out.rgba.assign(px, px + bytes_needed);
        stbi_image_free(px);
    }
    out.width = uint32_t(w);
    out.height = uint32_t(h);
    store.bytes += bytes_needed;
    (void)image; // tinygltf's own copy stays empty: the pixels live in the store only
    return true;
}

void convert_images(const Model& m, ImageStore& store, Warnings& warnings, Scene& scene) {
    // Only images a texture uses matter; an unused one that failed is not worth a warning.
    std::vector<bool> used(m.images.size(), false);
    for (const tinygltf::Texture& t : m.textures) {
        const int source = texture_source(t);
        if (source >= 0 && size_t(source) < m.images.size()) used[size_t(source)] = true;
    }
    scene.images.resize(m.images.size());
    store.decoded.resize(m.images.size());
    for (size_t i = 0; i < m.images.size(); ++i) {
        Image8& im = scene.images[i];
        im = std::move(store.decoded[i]);
        im.name = image_name(m.images[i], i);
        if (im.ok() || !used[i]) continue;
        auto f = store.failures.find(int(i));
        std::string why = f != store.failures.end() ? f->second
                          : m.images[i].uri.empty() ? "has no data"
                                                    : "cannot be read";
        warnings.add(im.name + " " + why + "; its materials use their factors");
    }
    for (size_t i = 0; i < m.textures.size(); ++i) {
        const tinygltf::Texture& g = m.textures[i];
        Texture t;
        t.name = label("texture", g.name, i);
        const int source = texture_source(g);
        t.image = source >= 0 ? uint32_t(source) : NO_INDEX;
        if (source < 0)
            warnings.add(t.name + " has no source image drt reads (PNG, JPEG or WebP); ignored");
        if (g.sampler >= 0) {
            const tinygltf::Sampler& s = m.samplers[size_t(g.sampler)];
            auto wrap = [&](int w, const char* what) {
                if (w == WRAP_REPEAT || w == WRAP_CLAMP || w == WRAP_MIRROR) return w;
                if (w != -1)
                    fail(label("sampler", s.name, size_t(g.sampler)) + ": " + what + " " +
                         std::to_string(w) + " is not a glTF wrap mode");
                return WRAP_REPEAT;
            };
            t.wrap_s = wrap(s.wrapS, "wrapS");
            t.wrap_t = wrap(s.wrapT, "wrapT");
            // Without mipmaps the magnification filter decides (undefined: bilinear).
            t.nearest = s.magFilter == FILTER_NEAREST;
        }
        scene.textures.push_back(t);
    }
}

// A textureInfo as a slot: unused when absent or when its image is missing.
TextureSlot texture_slot(const Model& m, const Scene& scene, const tinygltf::TextureInfo& info,
                         double info_texcoord, const std::string& where, Warnings& warnings) {
    (void)m;
    TextureSlot slot;
    if (info.index < 0) return slot;
    if (size_t(info.index) >= scene.textures.size())
        fail(where + ": texture " + std::to_string(info.index) + " does not exist");
    const Texture& t = scene.textures[size_t(info.index)];
    double texcoord = info_texcoord;
    glm::vec2 offset(0.0f), scale(1.0f);
    float rotation = 0.0f;
    if (const Value* x = extension(info.extensions, "KHR_texture_transform", where)) {
        auto pair = [&](const char* key, glm::vec2& v) {
            if (!x->Has(key)) return;
            const Value& a = x->Get(key);
            if (!a.IsArray() || a.ArrayLen() != 2 || !a.Get(0).IsNumber() ||
                !a.Get(1).IsNumber() || !finite(a.Get(0).GetNumberAsDouble()) ||
                !finite(a.Get(1).GetNumberAsDouble()))
                fail(where + ": KHR_texture_transform " + key + " must be two finite numbers");
            v = glm::vec2(float(a.Get(0).GetNumberAsDouble()), float(a.Get(1).GetNumberAsDouble()));
        };
        pair("offset", offset);
        pair("scale", scale);
        rotation = float(opt_number(x, "rotation", where).value_or(0.0));
        texcoord = opt_number(x, "texCoord", where).value_or(texcoord);
    }
    if (texcoord != 0.0 && texcoord != 1.0) {
        warnings.add(where + ": TEXCOORD_" + std::to_string(int(texcoord)) +
                     " unsupported (drt reads TEXCOORD_0 and _1); texture ignored");
        return slot;
    }
    if (t.image == NO_INDEX || !scene.images[t.image].ok()) return slot;
    slot.texture = uint32_t(info.index);
    slot.texcoord = uint32_t(texcoord);
    // KHR_texture_transform: uv' = T R S (u, v, 1), R taking (u, v) to (cos u + sin v,
    // -sin u + cos v). The extension's GLSL writes R as mat3(cos, sin, 0, -sin, cos, 0, ...),
    // which GLSL's column-major reading would turn the other way; its worked example (offset
    // [0, 1], rotation pi/2, scale 0.5: "the lower left quadrant of the source image") and the
    // implementations agree on this direction. As a column-major 3x2 matrix:
    const float c = std::cos(rotation), s = std::sin(rotation);
    slot.transform = glm::mat3x2(glm::vec2(c * scale.x, -s * scale.x),
                                 glm::vec2(s * scale.y, c * scale.y), offset);
    return slot;
}

} // namespace drt::gltf
