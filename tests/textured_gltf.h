// textured_gltf.h — small textured glTF files written by the tests themselves: PNG and JPEG
// images encoded with stb_image_write (in memory, or as files), a quad mesh with NORMAL,
// TEXCOORD_0 (and optionally TANGENT, COLOR_0) in a base64 buffer, and the JSON around it.
// Nothing is downloaded; each test states its own pixels.
#pragma once

#include "scene/gltf.h"

#include <nlohmann/json.hpp>
#include <stb_image_write.h>

#include <cstdint>
#include <cstring>
#include <glm/glm.hpp>
#include <span>
#include <string>
#include <vector>

namespace drt::test {

using nlohmann::json;

// The texels the texture tests give a 2 x 2 image: red, green / blue, white with alpha 128
// (row 0 at the top).
inline const std::vector<uint8_t> kPixels = {255, 0, 0, 255, 0, 255, 0, 255,
                                             0, 0, 255, 255, 255, 255, 255, 128};

// A document loaded from memory as drt's loader loads a file called `name`.
inline Scene load_json(const json& doc, const std::string& name = "test.gltf") {
    const std::string text = doc.dump();
    return load_gltf_memory(std::span<const unsigned char>(
                                reinterpret_cast<const unsigned char*>(text.data()), text.size()),
                            name);
}

inline std::string base64(const std::vector<uint8_t>& bytes) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) v |= bytes[i + 2];
        out += k[(v >> 18) & 63];
        out += k[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? k[v & 63] : '=';
    }
    return out;
}

inline void append_bytes(void* ctx, void* data, int size) {
    auto* out = static_cast<std::vector<uint8_t>*>(ctx);
    const auto* p = static_cast<const uint8_t*>(data);
    out->insert(out->end(), p, p + size);
}

// An 8-bit RGBA image, row 0 at the top, as PNG or JPEG (quality 100) bytes.
inline std::vector<uint8_t> png(uint32_t w, uint32_t h, const std::vector<uint8_t>& rgba) {
    std::vector<uint8_t> out;
    stbi_write_png_to_func(append_bytes, &out, int(w), int(h), 4, rgba.data(), int(w * 4));
    return out;
}
inline std::vector<uint8_t> jpeg(uint32_t w, uint32_t h, const std::vector<uint8_t>& rgba) {
    std::vector<uint8_t> out;
    stbi_write_jpg_to_func(append_bytes, &out, int(w), int(h), 4, rgba.data(), 100);
    return out;
}
inline std::string png_data_uri(uint32_t w, uint32_t h, const std::vector<uint8_t>& rgba) {
    return "data:image/png;base64," + base64(png(w, h, rgba));
}

// A quad corner + s a + t b (s, t in [0, 1]), front along a x b, two triangles (0 1 2, 0 2 3)
// with UV (s, 1 - t) at its corners: the image stands upright when a points right and b up
// (its top row, v = 0, along the far edge t = 1). The default lies in y = 0 facing +Y, seen
// upright by a camera looking down with -Z up. Optional per-vertex tangents and colours.
struct Quad {
    glm::vec3 corner{-1.0f, 0.0f, 1.0f};
    glm::vec3 a{2.0f, 0.0f, 0.0f};
    glm::vec3 b{0.0f, 0.0f, -2.0f};
    // UV of the corners (corner, +a, +a+b, +b).
    glm::vec2 uv[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    bool tangents = false;
    glm::vec4 tangent{1, 0, 0, 1};
    bool uv1 = false; // TEXCOORD_1 as well, uv1[k] at the corners
    glm::vec2 uv1_at[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    bool colors = false;
    glm::vec4 color[4] = {glm::vec4(1), glm::vec4(1), glm::vec4(1), glm::vec4(1)};
};

// A glTF document with one quad mesh per entry of `quads` (mesh i, node i, material i), and
// no images, textures or materials yet: the test adds them.
inline json quads_gltf(const std::vector<Quad>& quads) {
    json doc = {{"asset", {{"version", "2.0"}}},
                {"scenes", {{{"nodes", json::array()}}}},
                {"scene", 0},
                {"nodes", json::array()},
                {"meshes", json::array()},
                {"accessors", json::array()},
                {"bufferViews", json::array()},
                {"materials", json::array()}};
    std::vector<uint8_t> bin;
    auto view = [&](const void* data, size_t bytes) {
        size_t offset = bin.size();
        const auto* p = static_cast<const uint8_t*>(data);
        bin.insert(bin.end(), p, p + bytes);
        while (bin.size() % 4) bin.push_back(0);
        doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
        return int(doc["bufferViews"].size() - 1);
    };
    auto accessor = [&](const std::vector<float>& v, int comps, const char* type) {
        int bv = view(v.data(), v.size() * 4);
        json a = {{"bufferView", bv}, {"componentType", 5126}, {"count", v.size() / size_t(comps)},
                  {"type", type}};
        if (comps == 3) {
            glm::vec3 lo(1e30f), hi(-1e30f);
            for (size_t i = 0; i < v.size(); i += 3) {
                lo = glm::min(lo, glm::vec3(v[i], v[i + 1], v[i + 2]));
                hi = glm::max(hi, glm::vec3(v[i], v[i + 1], v[i + 2]));
            }
            a["min"] = {lo.x, lo.y, lo.z};
            a["max"] = {hi.x, hi.y, hi.z};
        }
        doc["accessors"].push_back(a);
        return int(doc["accessors"].size() - 1);
    };
    for (size_t q = 0; q < quads.size(); ++q) {
        const Quad& Q = quads[q];
        glm::vec3 p[4] = {Q.corner, Q.corner + Q.a, Q.corner + Q.a + Q.b, Q.corner + Q.b};
        glm::vec3 n = glm::normalize(glm::cross(Q.a, Q.b));
        std::vector<float> pos, nor, uv, uv1, tan, col;
        for (int k = 0; k < 4; ++k) {
            pos.insert(pos.end(), {p[k].x, p[k].y, p[k].z});
            nor.insert(nor.end(), {n.x, n.y, n.z});
            uv.insert(uv.end(), {Q.uv[k].x, Q.uv[k].y});
            uv1.insert(uv1.end(), {Q.uv1_at[k].x, Q.uv1_at[k].y});
            tan.insert(tan.end(), {Q.tangent.x, Q.tangent.y, Q.tangent.z, Q.tangent.w});
            col.insert(col.end(), {Q.color[k].x, Q.color[k].y, Q.color[k].z, Q.color[k].w});
        }
        json attributes = {{"POSITION", accessor(pos, 3, "VEC3")},
                           {"NORMAL", accessor(nor, 3, "VEC3")},
                           {"TEXCOORD_0", accessor(uv, 2, "VEC2")}};
        if (Q.tangents) attributes["TANGENT"] = accessor(tan, 4, "VEC4");
        if (Q.uv1) attributes["TEXCOORD_1"] = accessor(uv1, 2, "VEC2");
        if (Q.colors) attributes["COLOR_0"] = accessor(col, 4, "VEC4");
        const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
        int iv = view(idx, sizeof(idx));
        doc["accessors"].push_back(
            {{"bufferView", iv}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}});
        int ia = int(doc["accessors"].size() - 1);
        doc["meshes"].push_back(
            {{"primitives", {{{"attributes", attributes}, {"indices", ia}, {"material", q}}}}});
        doc["nodes"].push_back({{"mesh", q}});
        doc["scenes"][0]["nodes"].push_back(q);
        doc["materials"].push_back({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}}}});
    }
    doc["buffers"] = {{{"byteLength", bin.size()},
                       {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
    return doc;
}

} // namespace drt::test
