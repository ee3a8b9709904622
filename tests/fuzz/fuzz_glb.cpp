// fuzz_glb.cpp — libFuzzer target for the binary data: the input's first two bytes choose a
// scene layout and the rest becomes the BIN chunk of a GLB whose JSON always fits it, so every
// execution reaches the accessor readers and what they feed: positions and normals (NaN,
// infinities, huge values), indices (u8/u16/u32, out of range), strips and fans, sparse
// substitutions (unordered or out-of-range indices), animation key times and values (LINEAR,
// STEP, CUBICSPLINE; translation or rotation, float or normalized integers) under an open
// shutter, down to the flattened scene and its BVH. Mutating a .gltf's base64 rarely gets this
// far; fuzz_gltf.cpp covers the JSON.
#include "check_scene.h"
#include "render/flatten.h"
#include "scene/gltf.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

void put32(std::vector<unsigned char>& out, uint32_t v) {
    for (int i = 0; i < 4; ++i)
        out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}

// The GLB (glTF 2.0 spec, "GLB File Format Specification") of `doc` with `bin` as its buffer.
std::vector<unsigned char> glb(const json& doc, std::span<const unsigned char> bin) {
    std::string text = doc.dump();
    while (text.size() % 4)
        text += ' ';
    const size_t padded = (bin.size() + 3) / 4 * 4;
    std::vector<unsigned char> out = {'g', 'l', 'T', 'F'};
    put32(out, 2);
    put32(out, uint32_t(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + padded)));
    put32(out, uint32_t(text.size()));
    put32(out, 0x4E4F534Au); // JSON
    out.insert(out.end(), text.begin(), text.end());
    if (!bin.empty()) {
        put32(out, uint32_t(padded));
        put32(out, 0x004E4942u); // BIN
        out.insert(out.end(), bin.begin(), bin.end());
        out.resize(out.size() + padded - bin.size(), 0);
    }
    return out;
}

json view(size_t offset, size_t length) {
    return {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
}

// The binary data's parts for `n` bytes: positions [0, p), indices [p, 2p), key times
// [2p, 2p + t), key values [2p + t, n); every part starts 4-byte aligned.
struct Parts {
    size_t p, t, keys;
};
Parts parts(size_t n, size_t value_bytes) {
    Parts r;
    r.p = n / 16 * 4;
    r.t = n / 64 * 4;
    const size_t rest = n - 2 * r.p - r.t;
    r.keys = std::min(r.t / 4, rest / value_bytes);
    return r;
}

// A scene reading `n` bytes of binary data as Parts; `a` and `b` choose the variants.
json layout(size_t n, uint8_t a, uint8_t b) {
    const int index_type[] = {5121, 5123, 5125};
    const int index_size[] = {1, 2, 4};
    const int it = (a & 3) % 3;
    const int modes[] = {4, 5, 6, 4};
    const bool rotation = a & 4, cubic = a & 8, step = a & 16, sparse = a & 32, normals = a & 64,
               normalized_rotation = a & 128;
    const size_t value_size = rotation ? (normalized_rotation ? 8 : 16) : 12;
    const size_t per_key = cubic ? 3 : 1;
    const Parts r = parts(n, value_size * per_key);
    const size_t q = r.p, values_at = 2 * r.p + r.t;
    json doc = {{"asset", {{"version", "2.0"}}}, {"buffers", {{{"byteLength", n}}}}};
    doc["bufferViews"] = {view(0, q), view(q, q), view(2 * q, r.t), view(values_at, n - values_at)};
    json& acc = doc["accessors"];
    acc.push_back(
        {{"bufferView", 0}, {"componentType", 5126}, {"count", q / 12}, {"type", "VEC3"}});
    acc.push_back({{"bufferView", 1},
                   {"componentType", index_type[it]},
                   {"count", q / size_t(index_size[it])},
                   {"type", "SCALAR"}});
    const size_t keys = r.keys;
    acc.push_back(
        {{"bufferView", 2}, {"componentType", 5126}, {"count", keys}, {"type", "SCALAR"}});
    const size_t values = keys * per_key;
    if (rotation && normalized_rotation)
        acc.push_back({{"bufferView", 3},
                       {"componentType", 5122},
                       {"normalized", true},
                       {"count", values},
                       {"type", "VEC4"}});
    else
        acc.push_back({{"bufferView", 3},
                       {"componentType", 5126},
                       {"count", values},
                       {"type", rotation ? "VEC4" : "VEC3"}});
    if (sparse && q >= 12) {
        // Up to 8 positions replaced: indices from the index quarter, values from the last.
        const size_t count = 1 + b % 8;
        acc[0]["sparse"] = {{"count", count},
                            {"indices", {{"bufferView", 1}, {"componentType", index_type[it]}}},
                            {"values", {{"bufferView", 3}}}};
    }
    json prim = {{"attributes", {{"POSITION", 0}}}, {"mode", modes[(b >> 4) & 3]}};
    if (normals) prim["attributes"]["NORMAL"] = 0;
    if (!(b & 64)) prim["indices"] = 1;
    prim["material"] = 0;
    doc["meshes"] = {{{"primitives", {prim}}}};
    doc["materials"] = {{{"emissiveFactor", {1, 1, 1}}}};
    doc["cameras"] = {{{"type", "perspective"},
                       {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}},
                       {"extras", {{"drt", {{"shutterOpen", 0.0}, {"shutterClose", 1.0}}}}}}};
    doc["nodes"] = {{{"mesh", 0}, {"children", {1}}},
                    {{"extras", {{"drt", {{"sphere", {{"radius", 0.5}}}}}}}},
                    {{"camera", 0}, {"translation", {0, 0, 5}}}};
    doc["scenes"] = {{{"nodes", {0, 2}}}};
    if (keys > 0 && !(b & 128)) {
        const char* interpolation = cubic ? "CUBICSPLINE" : step ? "STEP" : "LINEAR";
        doc["animations"] = {
            {{"samplers", {{{"input", 2}, {"output", 3}, {"interpolation", interpolation}}}},
             {"channels",
              {{{"sampler", 0},
                {"target",
                 {{"node", (b & 8) ? 2 : 0}, {"path", rotation ? "rotation" : "translation"}}}}}}}};
    }
    return doc;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 2) return 0;
    const std::span<const unsigned char> bin(data + 2, size - 2);
    const std::vector<unsigned char> file = glb(layout(bin.size(), data[0], data[1]), bin);
    drt::fuzz::load_and_check(file, "fuzz.glb");
    return 0;
}
