// gltf.cpp — loads a glTF 2.0 file (.gltf or .glb, told apart by the GLB magic) into a drt::Scene
// following DESIGN.md's "Scene conventions": validates everything it reads (a bad file is an
// Error with one line, never a crash), instances meshes and analytic spheres under the node
// hierarchy posed at the camera's shutterOpen, converts materials, cameras, KHR_lights_punctual
// lights and the background, and lists every ignored feature once in Scene::warnings.
#include "scene/gltf.h"

#include "scene/animation.h"

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <optional>
#include <set>

namespace drt {
namespace {

using tinygltf::Model;
using tinygltf::Value;

// Size limits, checked before anything large is allocated. The renderer keeps every triangle's
// shading normals in one storage buffer of 48-byte records (its vertices in a texel buffer of
// the same size, shaders/layout.h), and 128 MiB is the smallest maxStorageBufferRange a device
// may report, so a scene must fit that as well as 2^26 triangles. The device's own limits are
// checked again when the buffers are made (vk/buffer.cpp).
constexpr uint64_t kMaxTriangles = 1ull << 26;
constexpr uint64_t kMaxBufferBytes = 128ull << 20;
constexpr uint64_t kGpuTriangleBytes = 48;
constexpr uint64_t kGpuSphereBytes = 32;
constexpr uint64_t kMaxSceneTriangles =
    std::min(kMaxTriangles, kMaxBufferBytes / kGpuTriangleBytes);
// An accessor without a bufferView is all zeros, so its count is backed by no data at all.
constexpr uint64_t kMaxUnbackedAccessorBytes = 1ull << 30;

// The extensions drt implements; a file may require only these.
const std::set<std::string> kImplementedExtensions = {
    "KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_transmission",
    "KHR_materials_ior"};

constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125,
              kFloat = 5126;

[[noreturn]] void fail(const std::string& what) {
    throw Error(what);
}

// tinygltf and nlohmann report several lines; the CLI prints one.
std::string one_line(const std::string& s) {
    std::string out;
    bool gap = false;
    for (char c : s) {
        if (c == '\n' || c == '\r') {
            gap = !out.empty();
            continue;
        }
        if (gap) out += "; ";
        gap = false;
        out += c;
    }
    return out;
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

std::string str(size_t i) {
    return std::to_string(i);
}

std::string label(const char* kind, const std::string& name, size_t i) {
    return name.empty() ? std::string(kind) + " " + str(i) : std::string(kind) + " '" + name + "'";
}
std::string node_label(const Model& m, size_t i) {
    return label("node", m.nodes[i].name, i);
}
std::string mesh_label(const Model& m, size_t i, size_t p) {
    return label("mesh", m.meshes[i].name, i) + " primitive " + str(p);
}

bool finite(double v) {
    return std::isfinite(v);
}
bool all_finite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), finite);
}
bool all_finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}
bool all_finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// ---- Reading the file -------------------------------------------------------------------------

std::vector<unsigned char> read_bytes(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) fail("no such file");
    if (std::filesystem::is_directory(path, ec)) fail("is a directory, not a glTF file");
    std::ifstream f(path, std::ios::binary);
    if (!f) fail("cannot open the file");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)),
                                     std::istreambuf_iterator<char>());
    if (f.bad()) fail("cannot read the file");
    if (bytes.empty()) fail("empty file, not glTF");
    // tinygltf takes the length as an unsigned int.
    if (bytes.size() >= (1ull << 32)) fail("file larger than 4 GiB");
    return bytes;
}

uint32_t le32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
void put_le32(std::vector<unsigned char>& out, uint32_t v) {
    for (int i = 0; i < 4; ++i)
        out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}

bool is_glb(const std::vector<unsigned char>& bytes) {
    return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

// The JSON chunk of a GLB: [offset, offset + length) of the file.
struct GlbJson {
    size_t offset = 0;
    size_t length = 0;
};

GlbJson glb_json_chunk(const std::vector<unsigned char>& bytes) {
    if (bytes.size() < 20) fail("GLB file truncated (no header and JSON chunk)");
    uint32_t version = le32(&bytes[4]);
    if (version != 2) fail("GLB container version " + str(version) + " (drt reads version 2)");
    uint32_t total = le32(&bytes[8]);
    if (total > bytes.size()) fail("GLB file truncated (header says " + str(total) + " bytes)");
    uint32_t chunk = le32(&bytes[12]);
    if (le32(&bytes[16]) != 0x4E4F534Au) fail("GLB's first chunk is not JSON");
    if (uint64_t(chunk) + 20 > total) fail("GLB JSON chunk runs past the end of the file");
    return {20, chunk};
}

// A GLB with its JSON chunk replaced (padded with spaces to 4 bytes, as the spec asks) and the
// chunks after it copied unchanged.
std::vector<unsigned char> rebuild_glb(const std::vector<unsigned char>& bytes, GlbJson old,
                                       std::string json) {
    while (json.size() % 4)
        json += ' ';
    size_t rest = old.offset + old.length;
    size_t total = 20 + json.size() + (le32(&bytes[8]) - rest);
    if (total >= (1ull << 32)) fail("file larger than 4 GiB");
    std::vector<unsigned char> out(bytes.begin(), bytes.begin() + 8);
    put_le32(out, uint32_t(total));
    put_le32(out, uint32_t(json.size()));
    put_le32(out, 0x4E4F534Au);
    out.insert(out.end(), json.begin(), json.end());
    out.insert(out.end(), bytes.begin() + long(rest), bytes.begin() + long(le32(&bytes[8])));
    return out;
}

const std::set<std::string> kAccessorTypes = {"SCALAR", "VEC2", "VEC3", "VEC4",
                                              "MAT2",   "MAT3", "MAT4"};

// Checks tinygltf does not make (or makes with a misleading message) on the raw JSON, before
// tinygltf sees it. An accessor of unknown type (a validator warning) would make tinygltf refuse
// the whole file: it is rewritten to SCALAR, its index remembered, and any use of it is an Error.
// Returns true when the JSON was changed.
bool precheck_json(nlohmann::json& doc, std::set<int>& unknown_type_accessors) {
    if (!doc.is_object()) fail("not glTF: the top level is not a JSON object");
    auto asset = doc.find("asset");
    if (asset == doc.end() || !asset->is_object()) fail("not glTF: no \"asset\" object");
    auto version = asset->find("version");
    if (version == asset->end() || !version->is_string()) fail("asset.version is missing");
    const std::string v = version->get<std::string>();
    size_t dot = v.find('.');
    auto digits = [](const std::string& s) {
        return !s.empty() &&
               std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (dot == std::string::npos || !digits(v.substr(0, dot)) || !digits(v.substr(dot + 1)))
        fail("asset.version \"" + v + "\" is not MAJOR.MINOR");
    if (v.substr(0, dot) != "2") fail("glTF version " + v + " is not supported (drt reads 2.x)");

    auto required = doc.find("extensionsRequired");
    if (required != doc.end() && required->is_array()) {
        for (const auto& e : *required) {
            if (e.is_string() && !kImplementedExtensions.count(e.get<std::string>()))
                fail("the file requires extension " + e.get<std::string>() +
                     ", which drt does not implement");
        }
    }

    bool changed = false;
    auto accessors = doc.find("accessors");
    if (accessors != doc.end() && accessors->is_array()) {
        for (size_t i = 0; i < accessors->size(); ++i) {
            auto& a = (*accessors)[i];
            if (!a.is_object()) continue;
            if (a.contains("byteOffset") && !a.contains("bufferView"))
                fail("accessors[" + str(i) + "]: byteOffset without bufferView");
            auto type = a.find("type");
            if (type != a.end() && type->is_string() &&
                !kAccessorTypes.count(type->get<std::string>())) {
                *type = "SCALAR";
                unknown_type_accessors.insert(int(i));
                changed = true;
            }
        }
    }
    return changed;
}

// Textures are ignored: decoding images would only cost time and risk.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
    return true;
}

Model parse_model(const std::string& path, std::set<int>& unknown_type_accessors,
                  Warnings& warnings) {
    std::vector<unsigned char> bytes = read_bytes(path);
    const bool glb = is_glb(bytes);
    GlbJson chunk{0, bytes.size()};
    if (glb) chunk = glb_json_chunk(bytes);

    std::string text(reinterpret_cast<const char*>(bytes.data()) + chunk.offset, chunk.length);
    // GLB writers pad the JSON chunk; some pad with NULs, which JSON does not allow.
    while (!text.empty() && (text.back() == '\0' || text.back() == ' '))
        text.pop_back();
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        std::string what = e.what();
        size_t bracket = what.find("] ");
        if (bracket != std::string::npos) what = what.substr(bracket + 2);
        fail("not glTF: malformed JSON (" + one_line(what) + ")");
    }
    if (precheck_json(doc, unknown_type_accessors)) {
        text = doc.dump();
        if (glb) bytes = rebuild_glb(bytes, chunk, text);
    }

    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skip_image, nullptr);
    Model model;
    std::string err, warn;
    const std::string base_dir = std::filesystem::path(path).parent_path().string();
    bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                                unsigned(bytes.size()), base_dir)
                  : loader.LoadASCIIFromString(&model, &err, &warn, text.data(),
                                               unsigned(text.size()), base_dir);
    // tinygltf sometimes records an error and carries on; drt takes any error as fatal.
    if (!ok || !err.empty()) fail(err.empty() ? "tinygltf could not load it" : one_line(err));
    if (!warn.empty()) warnings.add(one_line(warn));
    return model;
}

// ---- Buffers, bufferViews and accessors -------------------------------------------------------

size_t component_size(int type) {
    switch (type) {
    case kByte:
    case kUByte:
        return 1;
    case kShort:
    case kUShort:
        return 2;
    case kUInt:
    case kFloat:
        return 4;
    default:
        return 0;
    }
}

int component_count(int type) {
    int n = tinygltf::GetNumComponentsInType(uint32_t(type));
    return n > 0 ? n : 0;
}

// Bytes of one element; matrix columns of 1- and 2-byte components are padded to 4 bytes.
uint64_t element_size(const tinygltf::Accessor& a) {
    uint64_t cs = component_size(a.componentType);
    int n = component_count(a.type);
    int columns = a.type == TINYGLTF_TYPE_MAT2   ? 2
                  : a.type == TINYGLTF_TYPE_MAT3 ? 3
                  : a.type == TINYGLTF_TYPE_MAT4 ? 4
                                                 : 0;
    if (columns > 0 && cs < 4) return uint64_t(columns) * ((uint64_t(columns) * cs + 3) / 4 * 4);
    return cs * uint64_t(n);
}

void validate_buffers(const Model& m) {
    for (size_t i = 0; i < m.buffers.size(); ++i)
        if (m.buffers[i].data.empty()) fail("buffers[" + str(i) + "] is empty");
    for (size_t i = 0; i < m.bufferViews.size(); ++i) {
        const auto& v = m.bufferViews[i];
        const std::string where = "bufferViews[" + str(i) + "]";
        if (v.buffer < 0 || size_t(v.buffer) >= m.buffers.size())
            fail(where + ": buffer " + std::to_string(v.buffer) + " does not exist");
        const uint64_t size = m.buffers[size_t(v.buffer)].data.size();
        if (v.byteLength == 0) fail(where + ": byteLength must be at least 1");
        if (v.byteOffset > size || v.byteLength > size - v.byteOffset)
            fail(where + ": bytes " + str(v.byteOffset) + " + " + str(v.byteLength) +
                 " run past the end of buffer " + std::to_string(v.buffer) + " (" + str(size) +
                 " bytes)");
        if (v.byteStride != 0) {
            if (v.byteStride < 4 || v.byteStride > 252 || v.byteStride % 4 != 0)
                fail(where + ": byteStride " + str(v.byteStride) + " is not 4..252 in steps of 4");
            if (v.byteStride > v.byteLength)
                fail(where + ": byteStride " + str(v.byteStride) + " is larger than the view (" +
                     str(v.byteLength) + " bytes)");
            if (v.target == TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER)
                fail(where + ": byteStride on an index (ELEMENT_ARRAY_BUFFER) bufferView");
        }
    }
}

// [offset, offset + bytes) must lie inside bufferView `view`.
void check_in_view(const Model& m, int view, int64_t offset, uint64_t bytes,
                   const std::string& where) {
    if (view < 0 || size_t(view) >= m.bufferViews.size())
        fail(where + ": bufferView " + std::to_string(view) + " does not exist");
    const uint64_t length = m.bufferViews[size_t(view)].byteLength;
    if (offset < 0 || uint64_t(offset) > length || bytes > length - uint64_t(offset))
        fail(where + ": " + str(bytes) + " bytes from byteOffset " + std::to_string(offset) +
             " run past the end of bufferView " + std::to_string(view) + " (" + str(length) +
             " bytes)");
}

void validate_accessor(const Model& m, size_t i) {
    const auto& a = m.accessors[i];
    const std::string where = "accessors[" + str(i) + "]";
    if (component_size(a.componentType) == 0)
        fail(where + ": componentType " + std::to_string(a.componentType) +
             " is not allowed in glTF 2.0");
    if (component_count(a.type) == 0) fail(where + ": unknown type");
    if (a.count == 0) fail(where + ": count must be at least 1");
    const uint64_t elem = element_size(a);
    if (a.bufferView < 0) {
        if (a.count > kMaxUnbackedAccessorBytes / elem)
            fail(where + ": count " + str(a.count) + " is too large for an accessor without data");
    } else {
        check_in_view(m, a.bufferView, 0, 0, where);
        const auto& v = m.bufferViews[size_t(a.bufferView)];
        if (v.byteStride != 0 && v.byteStride < elem)
            fail(where + ": bufferView byteStride " + str(v.byteStride) +
                 " is smaller than an element (" + str(elem) + " bytes)");
        const uint64_t stride = v.byteStride != 0 ? v.byteStride : elem;
        // Every element takes at least a byte, so a larger count cannot fit (and the product
        // below cannot overflow).
        if (a.count > v.byteLength)
            fail(where + ": " + str(a.count) + " elements cannot fit in bufferView " +
                 std::to_string(a.bufferView));
        check_in_view(m, a.bufferView, int64_t(a.byteOffset), stride * (a.count - 1) + elem, where);
    }
    if (a.sparse.isSparse) {
        const auto& s = a.sparse;
        if (s.count < 1 || uint64_t(s.count) > a.count)
            fail(where + ": sparse count " + std::to_string(s.count) + " is not 1.." +
                 str(a.count));
        const int ic = s.indices.componentType;
        if (ic != kUByte && ic != kUShort && ic != kUInt)
            fail(where + ": sparse indices must be unsigned byte, short or int");
        check_in_view(m, s.indices.bufferView, s.indices.byteOffset,
                      uint64_t(s.count) * component_size(ic), where + " sparse indices");
        check_in_view(m, s.values.bufferView, s.values.byteOffset, uint64_t(s.count) * elem,
                      where + " sparse values");
    }
}

const unsigned char* view_data(const Model& m, int view, size_t offset) {
    const auto& v = m.bufferViews[size_t(view)];
    return m.buffers[size_t(v.buffer)].data.data() + v.byteOffset + offset;
}

// One component, converted to float; normalized integers map to [0, 1] or [-1, 1].
float read_component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
    case kFloat: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
    }
    case kUByte:
        return normalized ? float(p[0]) / 255.0f : float(p[0]);
    case kByte: {
        float v = float(static_cast<int8_t>(p[0]));
        return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case kUShort: {
        uint16_t u;
        std::memcpy(&u, p, 2);
        return normalized ? float(u) / 65535.0f : float(u);
    }
    case kShort: {
        int16_t s;
        std::memcpy(&s, p, 2);
        return normalized ? std::max(float(s) / 32767.0f, -1.0f) : float(s);
    }
    case kUInt: {
        uint32_t u;
        std::memcpy(&u, p, 4);
        return float(u);
    }
    default:
        return 0.0f;
    }
}

uint32_t read_index(const unsigned char* p, int type) {
    if (type == kUByte) return p[0];
    if (type == kUShort) {
        uint16_t u;
        std::memcpy(&u, p, 2);
        return u;
    }
    uint32_t u;
    std::memcpy(&u, p, 4);
    return u;
}

// Sparse substitution indices: strictly increasing and below the accessor's count (spec).
std::vector<uint32_t> sparse_indices(const Model& m, size_t i) {
    const auto& a = m.accessors[i];
    const auto& s = a.sparse.indices;
    const unsigned char* p = view_data(m, s.bufferView, size_t(s.byteOffset));
    const size_t cs = component_size(s.componentType);
    std::vector<uint32_t> out(size_t(a.sparse.count));
    for (size_t k = 0; k < out.size(); ++k) {
        out[k] = read_index(p + k * cs, s.componentType);
        if (out[k] >= a.count || (k > 0 && out[k] <= out[k - 1]))
            fail("accessors[" + str(i) + "]: sparse indices must increase and stay below " +
                 str(a.count));
    }
    return out;
}

// A validated, non-matrix accessor as count x components floats, sparse values applied.
std::vector<float> read_floats(const Model& m, size_t i) {
    const auto& a = m.accessors[i];
    const size_t n = size_t(component_count(a.type));
    const size_t cs = component_size(a.componentType);
    std::vector<float> out(a.count * n, 0.0f);
    auto fill = [&](const unsigned char* p, size_t row) {
        for (size_t c = 0; c < n; ++c)
            out[row * n + c] = read_component(p + c * cs, a.componentType, a.normalized);
    };
    if (a.bufferView >= 0) {
        const auto& v = m.bufferViews[size_t(a.bufferView)];
        const size_t stride = v.byteStride != 0 ? v.byteStride : n * cs;
        const unsigned char* base = view_data(m, a.bufferView, a.byteOffset);
        for (size_t r = 0; r < a.count; ++r)
            fill(base + r * stride, r);
    }
    if (a.sparse.isSparse) {
        std::vector<uint32_t> rows = sparse_indices(m, i);
        const auto& s = a.sparse.values;
        const unsigned char* base = view_data(m, s.bufferView, size_t(s.byteOffset));
        for (size_t k = 0; k < rows.size(); ++k)
            fill(base + k * n * cs, rows[k]);
    }
    return out;
}

// A validated SCALAR unsigned accessor (indices).
std::vector<uint32_t> read_uints(const Model& m, size_t i) {
    const auto& a = m.accessors[i];
    const size_t cs = component_size(a.componentType);
    std::vector<uint32_t> out(a.count, 0);
    if (a.bufferView >= 0) {
        const auto& v = m.bufferViews[size_t(a.bufferView)];
        const size_t stride = v.byteStride != 0 ? v.byteStride : cs;
        const unsigned char* base = view_data(m, a.bufferView, a.byteOffset);
        for (size_t r = 0; r < a.count; ++r)
            out[r] = read_index(base + r * stride, a.componentType);
    }
    if (a.sparse.isSparse) {
        std::vector<uint32_t> rows = sparse_indices(m, i);
        const unsigned char* base =
            view_data(m, a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset));
        for (size_t k = 0; k < rows.size(); ++k)
            out[rows[k]] = read_index(base + k * cs, a.componentType);
    }
    return out;
}

// An accessor reference that must exist and must not be one of unknown type.
const tinygltf::Accessor& accessor_ref(const Model& m, int i, const std::set<int>& unknown,
                                       const std::string& where) {
    if (i < 0 || size_t(i) >= m.accessors.size())
        fail(where + ": accessor " + std::to_string(i) + " does not exist");
    if (unknown.count(i)) fail(where + ": accessor " + std::to_string(i) + " has an unknown type");
    return m.accessors[size_t(i)];
}

// ---- Extras and extension values --------------------------------------------------------------

// extras.drt (or an extension object): nullptr when absent, Error when not an object.
const Value* drt_object(const Value& extras, const std::string& where) {
    if (!extras.IsObject() || !extras.Has("drt")) return nullptr;
    const Value& v = extras.Get("drt");
    if (!v.IsObject()) fail(where + ": extras.drt must be an object");
    return &v;
}

std::optional<double> opt_number(const Value* obj, const char* key, const std::string& where) {
    if (!obj || !obj->IsObject() || !obj->Has(key)) return std::nullopt;
    const Value& v = obj->Get(key);
    if (!v.IsNumber() || !finite(v.GetNumberAsDouble()))
        fail(where + ": " + key + " must be a finite number");
    return v.GetNumberAsDouble();
}

const Value* extension(const tinygltf::ExtensionMap& ext, const char* name,
                       const std::string& where) {
    auto it = ext.find(name);
    if (it == ext.end()) return nullptr;
    if (!it->second.IsObject()) fail(where + ": " + name + " must be an object");
    return &it->second;
}

// A light index of node.extensions.KHR_lights_punctual, -1 when the node has none.
int node_light(const Model& m, size_t i) {
    const Value* e = extension(m.nodes[i].extensions, "KHR_lights_punctual", node_label(m, i));
    if (!e) return -1;
    const Value& l = e->Get("light");
    if (!l.IsInt() || l.GetNumberAsInt() < 0 || size_t(l.GetNumberAsInt()) >= m.lights.size())
        fail(node_label(m, i) + ": KHR_lights_punctual.light does not name an existing light");
    return l.GetNumberAsInt();
}

// ---- Nodes, hierarchy and animation -----------------------------------------------------------

NodeRest node_rest(const Model& m, size_t i) {
    const tinygltf::Node& n = m.nodes[i];
    const std::string where = node_label(m, i);
    if (!(n.matrix.empty() || n.matrix.size() == 16) ||
        !(n.translation.empty() || n.translation.size() == 3) ||
        !(n.rotation.empty() || n.rotation.size() == 4) ||
        !(n.scale.empty() || n.scale.size() == 3))
        fail(where + ": matrix/translation/rotation/scale has the wrong number of values");
    if (!all_finite(n.matrix) || !all_finite(n.translation) || !all_finite(n.rotation) ||
        !all_finite(n.scale))
        fail(where + ": transform contains NaN or infinite values");
    NodeRest r;
    if (!n.matrix.empty()) {
        r.has_matrix = true;
        for (int c = 0; c < 4; ++c)
            for (int k = 0; k < 4; ++k)
                r.matrix[c][k] = float(n.matrix[size_t(c * 4 + k)]);
    }
    if (!n.translation.empty())
        r.translation = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
    if (!n.scale.empty()) r.scale = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
    if (!n.rotation.empty()) {
        glm::quat q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]),
                    float(n.rotation[2]));
        float len = glm::length(q);
        if (!(len > 0.0f) || !std::isfinite(len))
            fail(where + ": rotation is not a unit quaternion");
        r.rotation = q / len;
    }
    return r;
}

// Validates node references and that the hierarchy is a forest; returns each node's parent.
std::vector<int32_t> validate_nodes(const Model& m) {
    const size_t n = m.nodes.size();
    std::vector<int32_t> parent(n, -1);
    for (size_t i = 0; i < n; ++i) {
        const tinygltf::Node& node = m.nodes[i];
        const std::string where = node_label(m, i);
        if (node.mesh >= int(m.meshes.size()) || node.mesh < -1)
            fail(where + ": mesh " + std::to_string(node.mesh) + " does not exist");
        if (node.camera >= int(m.cameras.size()) || node.camera < -1)
            fail(where + ": camera " + std::to_string(node.camera) + " does not exist");
        if (node.skin >= int(m.skins.size()) || node.skin < -1)
            fail(where + ": skin " + std::to_string(node.skin) + " does not exist");
        node_light(m, i);
        for (int c : node.children) {
            if (c < 0 || size_t(c) >= n)
                fail(where + ": child node " + std::to_string(c) + " does not exist");
            if (size_t(c) == i) fail(where + " is its own child (a loop in the node hierarchy)");
            if (parent[size_t(c)] >= 0)
                fail(node_label(m, size_t(c)) + " has two parents (" +
                     node_label(m, size_t(parent[size_t(c)])) + " and " + where + ")");
            parent[size_t(c)] = int32_t(i);
        }
    }
    // With at most one parent each, a node that no root reaches sits on a loop.
    std::vector<uint8_t> reached(n, 0);
    std::vector<size_t> stack;
    for (size_t i = 0; i < n; ++i)
        if (parent[i] < 0) stack.push_back(i);
    while (!stack.empty()) {
        size_t i = stack.back();
        stack.pop_back();
        reached[i] = 1;
        for (int c : m.nodes[i].children)
            stack.push_back(size_t(c));
    }
    for (size_t i = 0; i < n; ++i)
        if (!reached[i]) fail(node_label(m, i) + " is part of a loop in the node hierarchy");
    return parent;
}

// The roots drt renders: the default scene's, scenes[0]'s, or (no scenes) every root node.
// Returns the index of the scene used, -1 for none.
int scene_roots(const Model& m, const std::vector<int32_t>& parent, std::vector<int>& roots) {
    if (m.defaultScene >= int(m.scenes.size()) || m.defaultScene < -1)
        fail("scene " + std::to_string(m.defaultScene) + " does not exist");
    for (size_t s = 0; s < m.scenes.size(); ++s) {
        std::set<int> seen;
        for (int r : m.scenes[s].nodes) {
            const std::string where = "scenes[" + str(s) + "]";
            if (r < 0 || size_t(r) >= m.nodes.size())
                fail(where + ": node " + std::to_string(r) + " does not exist");
            if (parent[size_t(r)] >= 0)
                fail(where + " lists " + node_label(m, size_t(r)) + ", which is not a root node");
            if (!seen.insert(r).second)
                fail(where + " lists " + node_label(m, size_t(r)) + " twice");
        }
    }
    if (m.scenes.empty()) {
        for (size_t i = 0; i < m.nodes.size(); ++i)
            if (parent[i] < 0) roots.push_back(int(i));
        return -1;
    }
    int s = m.defaultScene >= 0 ? m.defaultScene : 0;
    roots = m.scenes[size_t(s)].nodes;
    return s;
}

// Depth-first pre-order from the roots, in list order: the order cameras are found in.
std::vector<size_t> traverse(const Model& m, const std::vector<int>& roots) {
    std::vector<size_t> order;
    std::vector<size_t> stack(roots.rbegin(), roots.rend());
    while (!stack.empty()) {
        size_t i = stack.back();
        stack.pop_back();
        order.push_back(i);
        const auto& ch = m.nodes[i].children;
        for (auto it = ch.rbegin(); it != ch.rend(); ++it)
            stack.push_back(size_t(*it));
    }
    return order;
}

Channel read_channel(const Model& m, size_t ai, const tinygltf::AnimationChannel& ch,
                     const std::set<int>& unknown, const std::vector<NodeRest>& rest) {
    const tinygltf::Animation& anim = m.animations[ai];
    const std::string where = label("animation", anim.name, ai);
    if (ch.sampler < 0 || size_t(ch.sampler) >= anim.samplers.size())
        fail(where + ": sampler " + std::to_string(ch.sampler) + " does not exist");
    const tinygltf::AnimationSampler& s = anim.samplers[size_t(ch.sampler)];
    Channel c;
    c.node = uint32_t(ch.target_node);
    c.path = ch.target_path == "translation" ? ChannelPath::Translation
             : ch.target_path == "rotation"  ? ChannelPath::Rotation
                                             : ChannelPath::Scale;
    if (s.interpolation == "LINEAR")
        c.interpolation = Interpolation::Linear;
    else if (s.interpolation == "STEP")
        c.interpolation = Interpolation::Step;
    else if (s.interpolation == "CUBICSPLINE")
        c.interpolation = Interpolation::CubicSpline;
    else
        fail(where + ": unknown interpolation \"" + s.interpolation + "\"");
    if (rest[c.node].has_matrix)
        fail(node_label(m, c.node) + " is animated but has a matrix (glTF requires TRS)");

    const auto& in = accessor_ref(m, s.input, unknown, where + " sampler input");
    if (in.type != TINYGLTF_TYPE_SCALAR || in.componentType != kFloat)
        fail(where + ": sampler input must be SCALAR FLOAT");
    c.times = read_floats(m, size_t(s.input));
    for (size_t k = 0; k < c.times.size(); ++k)
        if (!std::isfinite(c.times[k]) || (k > 0 && c.times[k] < c.times[k - 1]))
            fail(where + ": key times must be finite and increasing");

    const auto& out = accessor_ref(m, s.output, unknown, where + " sampler output");
    const bool rotation = c.path == ChannelPath::Rotation;
    const bool format_ok = rotation ? out.type == TINYGLTF_TYPE_VEC4 &&
                                          (out.componentType == kFloat ||
                                           (out.normalized && out.componentType != kUInt))
                                    : out.type == TINYGLTF_TYPE_VEC3 && out.componentType == kFloat;
    if (!format_ok)
        fail(where + ": " + ch.target_path + " output must be " +
             (rotation ? "VEC4 FLOAT or normalized integers" : "VEC3 FLOAT"));
    const size_t per_key = c.interpolation == Interpolation::CubicSpline ? 3 : 1;
    if (out.count != in.count * per_key)
        fail(where + ": sampler output has " + str(out.count) + " values for " + str(in.count) +
             " keys");
    std::vector<float> v = read_floats(m, size_t(s.output));
    const size_t n = rotation ? 4 : 3;
    for (size_t k = 0; k < in.count; ++k) {
        // CUBICSPLINE stores (in-tangent, value, out-tangent) per key: keep the value.
        const float* p = &v[(k * per_key + (per_key == 3 ? 1 : 0)) * n];
        glm::vec4 value(p[0], p[1], p[2], rotation ? p[3] : 0.0f);
        if (!all_finite(glm::vec3(value)) || !std::isfinite(value.w))
            fail(where + ": keyframe values contain NaN or infinite values");
        if (rotation) {
            float len = glm::length(value);
            if (!(len > 0.0f)) fail(where + ": a rotation keyframe is not a unit quaternion");
            value /= len;
        }
        c.values.push_back(value);
    }
    return c;
}

Rig build_rig(const Model& m, const std::vector<int32_t>& parent, const std::set<int>& unknown,
              Scene& scene, Warnings& warnings) {
    Rig rig;
    rig.parent = parent;
    for (size_t i = 0; i < m.nodes.size(); ++i)
        rig.rest.push_back(node_rest(m, i));
    std::set<uint32_t> moved;
    for (size_t ai = 0; ai < m.animations.size(); ++ai) {
        bool moves = false;
        for (const auto& ch : m.animations[ai].channels) {
            if (ch.target_node < 0 || size_t(ch.target_node) >= m.nodes.size())
                fail(label("animation", m.animations[ai].name, ai) + ": target node " +
                     std::to_string(ch.target_node) + " does not exist");
            if (ch.target_path == "weights") {
                warnings.add("morph target weight animations ignored");
                continue;
            }
            if (ch.target_path != "translation" && ch.target_path != "rotation" &&
                ch.target_path != "scale")
                fail(label("animation", m.animations[ai].name, ai) + ": unknown target path \"" +
                     ch.target_path + "\"");
            rig.channels.push_back(read_channel(m, ai, ch, unknown, rig.rest));
            if (rig.channels.back().interpolation == Interpolation::CubicSpline)
                warnings.add("CUBICSPLINE animation approximated as LINEAR");
            moved.insert(rig.channels.back().node);
            moves = true;
        }
        if (moves) ++scene.animation_count;
    }
    scene.animated_nodes = uint32_t(moved.size());
    return rig;
}

// ---- Materials --------------------------------------------------------------------------------

float unit_factor(double v, const std::string& where, const char* what) {
    if (!finite(v) || v < 0.0 || v > 1.0) fail(where + ": " + what + " must be in [0, 1]");
    return float(v);
}

Material convert_material(const Model& m, size_t i, Warnings& warnings) {
    const tinygltf::Material& g = m.materials[i];
    const std::string where = label("material", g.name, i);
    Material out;
    out.name = g.name;
    const auto& pbr = g.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4) fail(where + ": baseColorFactor needs 4 values");
    for (int c = 0; c < 3; ++c)
        out.base_color[c] = unit_factor(pbr.baseColorFactor[size_t(c)], where, "baseColorFactor");
    unit_factor(pbr.baseColorFactor[3], where, "baseColorFactor");
    out.metallic = unit_factor(pbr.metallicFactor, where, "metallicFactor");
    out.roughness = unit_factor(pbr.roughnessFactor, where, "roughnessFactor");
    if (g.emissiveFactor.size() != 3) fail(where + ": emissiveFactor needs 3 values");
    // glTF's schema bounds emissiveFactor by 1 (brighter is KHR_materials_emissive_strength's
    // job), but exporters write larger values; DESIGN.md defines the radiance as the product, so
    // drt takes them as given and says so.
    for (int c = 0; c < 3; ++c) {
        double e = g.emissiveFactor[size_t(c)];
        if (!finite(e) || e < 0.0) fail(where + ": emissiveFactor must be finite and >= 0");
        if (e > 1.0) warnings.add("emissiveFactor above 1 used as given");
        out.emission[c] = float(e);
    }

    const Value* strength = extension(g.extensions, "KHR_materials_emissive_strength", where);
    double s = opt_number(strength, "emissiveStrength", where).value_or(1.0);
    if (s < 0.0) fail(where + ": emissiveStrength must be >= 0");
    out.emission *= float(s);
    if (!all_finite(out.emission)) fail(where + ": emission overflows");

    const Value* transmission = extension(g.extensions, "KHR_materials_transmission", where);
    out.transmission =
        unit_factor(opt_number(transmission, "transmissionFactor", where).value_or(0.0), where,
                    "transmissionFactor");
    const Value* ior = extension(g.extensions, "KHR_materials_ior", where);
    double eta = opt_number(ior, "ior", where).value_or(1.5);
    if (eta < 1.0) fail(where + ": ior must be >= 1");
    out.ior = float(eta);
    out.double_sided = g.doubleSided;
    if (!g.alphaMode.empty() && g.alphaMode != "OPAQUE") warnings.add("alpha modes ignored");
    return out;
}

// ---- Meshes -----------------------------------------------------------------------------------

// What a primitive contributes, checked before any of its data is read.
struct PrimitivePlan {
    int position = -1;
    int normal = -1;
    int indices = -1;
    int mode = TINYGLTF_MODE_TRIANGLES;
    uint32_t material = 0;
    uint64_t triangles = 0;
};

PrimitivePlan plan_primitive(const Model& m, size_t mi, size_t pi, const std::set<int>& unknown,
                             Warnings& warnings, size_t& skipped_lines,
                             size_t& skipped_no_position) {
    const tinygltf::Primitive& p = m.meshes[mi].primitives[pi];
    const std::string where = mesh_label(m, mi, pi);
    PrimitivePlan plan;
    plan.mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (plan.mode > TINYGLTF_MODE_TRIANGLE_FAN)
        fail(where + ": unknown mode " + std::to_string(p.mode));
    for (const auto& [name, index] : p.attributes) {
        const auto& a = accessor_ref(m, index, unknown, where + " attribute " + name);
        if (name == "POSITION" || name == "NORMAL") {
            if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != kFloat)
                fail(where + ": " + name + " must be VEC3 FLOAT");
            (name == "POSITION" ? plan.position : plan.normal) = index;
        } else if (name.rfind("COLOR_", 0) == 0) {
            warnings.add("vertex colours ignored");
        } else if (name.rfind("TEXCOORD_", 0) == 0) {
            warnings.add("texture coordinates ignored");
        } else if (name == "TANGENT") {
            warnings.add("tangents ignored");
        } else if (name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0) {
            warnings.add("skinning attributes ignored");
        }
    }
    if (!p.targets.empty()) warnings.add("morph targets ignored");
    if (p.material >= int(m.materials.size()) || p.material < -1)
        fail(where + ": material " + std::to_string(p.material) + " does not exist");
    plan.material = uint32_t(p.material + 1);
    uint64_t vertices = plan.position >= 0 ? m.accessors[size_t(plan.position)].count : 0;
    if (plan.normal >= 0 && plan.position >= 0 &&
        m.accessors[size_t(plan.normal)].count != vertices)
        fail(where + ": NORMAL and POSITION have different counts");
    uint64_t n = vertices;
    if (p.indices >= 0 || p.indices < -1) {
        const auto& a = accessor_ref(m, p.indices, unknown, where + " indices");
        if (a.type != TINYGLTF_TYPE_SCALAR ||
            (a.componentType != kUByte && a.componentType != kUShort && a.componentType != kUInt))
            fail(where + ": indices must be SCALAR unsigned byte, short or int");
        plan.indices = p.indices;
        n = a.count;
    }
    if (plan.mode < TINYGLTF_MODE_TRIANGLES) {
        ++skipped_lines;
        plan.triangles = 0;
        return plan;
    }
    if (plan.position < 0) {
        ++skipped_no_position;
        return plan;
    }
    if (plan.mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0) fail(where + ": " + str(n) + " vertices do not make whole triangles");
        plan.triangles = n / 3;
    } else {
        plan.triangles = n >= 3 ? n - 2 : 0;
    }
    return plan;
}

struct LocalTriangle {
    glm::vec3 p[3];
    glm::vec3 n[3];
    bool has_normals = false;
    uint32_t material = 0;
};

// Corner k of triangle t of a list, strip or fan (strips alternate winding, as the spec says).
uint32_t corner(int mode, uint64_t t, int k) {
    if (mode == TINYGLTF_MODE_TRIANGLES) return uint32_t(3 * t + uint64_t(k));
    if (mode == TINYGLTF_MODE_TRIANGLE_FAN) return k == 0 ? 0 : uint32_t(t + uint64_t(k));
    if (t % 2 == 1 && k < 2) return uint32_t(t + uint64_t(1 - k));
    return uint32_t(t + uint64_t(k));
}

void decode_primitive(const Model& m, size_t mi, size_t pi, const PrimitivePlan& plan,
                      std::vector<LocalTriangle>& out) {
    if (plan.triangles == 0) return;
    const std::string where = mesh_label(m, mi, pi);
    std::vector<float> pos = read_floats(m, size_t(plan.position));
    if (!std::all_of(pos.begin(), pos.end(), [](float v) { return std::isfinite(v); }))
        fail(where + ": POSITION contains NaN or infinite values");
    std::vector<float> nor;
    if (plan.normal >= 0) {
        nor = read_floats(m, size_t(plan.normal));
        if (!std::all_of(nor.begin(), nor.end(), [](float v) { return std::isfinite(v); }))
            fail(where + ": NORMAL contains NaN or infinite values");
    }
    const size_t vertices = pos.size() / 3;
    std::vector<uint32_t> idx;
    if (plan.indices >= 0) {
        idx = read_uints(m, size_t(plan.indices));
        for (uint32_t v : idx)
            if (v >= vertices)
                fail(where + ": index " + str(v) + " is out of range (" + str(vertices) +
                     " vertices)");
    }
    for (uint64_t t = 0; t < plan.triangles; ++t) {
        LocalTriangle tri;
        tri.material = plan.material;
        tri.has_normals = plan.normal >= 0;
        for (int k = 0; k < 3; ++k) {
            uint32_t c = corner(plan.mode, t, k);
            uint32_t v = idx.empty() ? c : idx[c];
            tri.p[k] = glm::vec3(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
            if (tri.has_normals) tri.n[k] = glm::vec3(nor[3 * v], nor[3 * v + 1], nor[3 * v + 2]);
        }
        out.push_back(tri);
    }
}

std::string too_large(uint64_t triangles) {
    return "scene too large: " + str(triangles) + " triangles (drt's limit is " +
           str(kMaxSceneTriangles) + ", 128 MiB of 48-byte triangles)";
}

// Validates every mesh (used or not) and decodes it once, in its own space; instances share it.
std::vector<std::vector<LocalTriangle>> decode_meshes(const Model& m, const std::set<int>& unknown,
                                                      const std::vector<size_t>& order,
                                                      Warnings& warnings) {
    std::vector<std::vector<PrimitivePlan>> plans(m.meshes.size());
    std::vector<uint64_t> mesh_triangles(m.meshes.size(), 0);
    size_t skipped_lines = 0, skipped_no_position = 0;
    uint64_t all = 0;
    for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
        for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
            plans[mi].push_back(
                plan_primitive(m, mi, pi, unknown, warnings, skipped_lines, skipped_no_position));
            mesh_triangles[mi] += plans[mi].back().triangles;
        }
        all += mesh_triangles[mi];
        if (all > kMaxSceneTriangles) fail(too_large(all));
    }
    warnings.count("point and line primitives", skipped_lines, "skipped");
    warnings.count("primitives without POSITION", skipped_no_position, "skipped");
    uint64_t instanced = 0;
    for (size_t i : order) {
        if (m.nodes[i].mesh >= 0) instanced += mesh_triangles[size_t(m.nodes[i].mesh)];
        if (instanced > kMaxSceneTriangles) fail(too_large(instanced));
    }
    std::vector<std::vector<LocalTriangle>> meshes(m.meshes.size());
    for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
        meshes[mi].reserve(size_t(mesh_triangles[mi]));
        for (size_t pi = 0; pi < plans[mi].size(); ++pi)
            decode_primitive(m, mi, pi, plans[mi][pi], meshes[mi]);
    }
    return meshes;
}

// Unit normal of the triangle's counter-clockwise front; any unit vector when it has no area.
glm::vec3 face_normal(const glm::vec3 p[3]) {
    glm::vec3 c = glm::cross(p[1] - p[0], p[2] - p[0]);
    float len = glm::length(c);
    return len > 0.0f && std::isfinite(len) ? c / len : glm::vec3(0.0f, 0.0f, 1.0f);
}

void instance_mesh(const std::vector<LocalTriangle>& mesh, const glm::mat4& world, uint32_t node,
                   uint32_t motion, const std::string& where, Scene& scene) {
    const glm::mat3 linear(world);
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(linear));
    // A mirroring transform turns counter-clockwise into clockwise; swapping two corners keeps
    // the front face (emission, glass orientation) where the file meant it (glTF 3.7.2.1).
    const bool mirrored = glm::determinant(linear) < 0.0f;
    for (const LocalTriangle& lt : mesh) {
        Triangle t;
        t.material = lt.material;
        t.node = node;
        t.motion = motion;
        t.has_normals = lt.has_normals;
        for (int k = 0; k < 3; ++k) {
            t.p[k] = glm::vec3(world * glm::vec4(lt.p[k], 1.0f));
            if (!all_finite(t.p[k])) fail(where + ": transformed positions are not finite");
        }
        if (mirrored) std::swap(t.p[1], t.p[2]);
        const glm::vec3 face = face_normal(t.p);
        for (int k = 0; k < 3; ++k) {
            if (!lt.has_normals) {
                t.n[k] = face;
                continue;
            }
            int src = mirrored && k > 0 ? 3 - k : k;
            glm::vec3 n = normal_matrix * lt.n[src];
            float len = glm::length(n);
            t.n[k] = len > 0.0f && std::isfinite(len) ? n / len : face;
        }
        for (const glm::vec3& p : t.p) {
            scene.bounds_lo = glm::min(scene.bounds_lo, p);
            scene.bounds_hi = glm::max(scene.bounds_hi, p);
        }
        scene.triangles.push_back(t);
    }
}

// ---- Spheres, cameras, lights, background -----------------------------------------------------

// Node extras {"drt": {"sphere": {"radius": r, "material": m}}}; radius defaults to 1.
void add_sphere(const Model& m, size_t i, const glm::mat4& world, uint32_t motion, Scene& scene) {
    const std::string where = node_label(m, i);
    const Value* drt = drt_object(m.nodes[i].extras, where);
    if (!drt || !drt->Has("sphere")) return;
    const Value& s = drt->Get("sphere");
    if (!s.IsObject()) fail(where + ": extras.drt.sphere must be an object");
    double radius = opt_number(&s, "radius", where + " sphere").value_or(1.0);
    if (radius < 0.0) fail(where + ": sphere radius must be >= 0");
    Sphere sphere;
    sphere.node = uint32_t(i);
    sphere.motion = motion;
    if (s.Has("material")) {
        const Value& mv = s.Get("material");
        double mat = mv.IsNumber() ? mv.GetNumberAsDouble() : -1.0;
        if (mat < 0.0 || mat != std::floor(mat) || mat >= double(m.materials.size()))
            fail(where + ": sphere material does not name an existing material");
        sphere.material = uint32_t(mat) + 1;
    }
    // The radius scales with the node, which needs the same scale on every axis (no shear).
    glm::vec3 c[3] = {glm::vec3(world[0]), glm::vec3(world[1]), glm::vec3(world[2])};
    glm::vec3 len(glm::length(c[0]), glm::length(c[1]), glm::length(c[2]));
    float top = std::max({len.x, len.y, len.z});
    const float tol = 1e-4f * top;
    bool uniform = std::abs(len.x - len.y) <= tol && std::abs(len.y - len.z) <= tol &&
                   std::abs(len.x - len.z) <= tol && std::abs(glm::dot(c[0], c[1])) <= tol * top &&
                   std::abs(glm::dot(c[1], c[2])) <= tol * top &&
                   std::abs(glm::dot(c[0], c[2])) <= tol * top;
    if (!uniform)
        fail(where + ": a sphere needs a uniform scale, but the node's world scale is (" +
             std::to_string(len.x) + ", " + std::to_string(len.y) + ", " + std::to_string(len.z) +
             ")");
    sphere.center = glm::vec3(world[3]);
    sphere.radius = float(radius) * (len.x + len.y + len.z) / 3.0f;
    if (!all_finite(sphere.center) || !std::isfinite(sphere.radius))
        fail(where + ": sphere position or radius is not finite");
    scene.bounds_lo = glm::min(scene.bounds_lo, sphere.center - sphere.radius);
    scene.bounds_hi = glm::max(scene.bounds_hi, sphere.center + sphere.radius);
    scene.spheres.push_back(sphere);
}

void validate_cameras(const Model& m) {
    for (size_t i = 0; i < m.cameras.size(); ++i) {
        const auto& c = m.cameras[i];
        if (c.type != "perspective") continue;
        const std::string where = label("camera", c.name, i);
        if (!finite(c.perspective.yfov) || c.perspective.yfov <= 0.0 ||
            c.perspective.yfov >= std::numbers::pi)
            fail(where + ": yfov must be in (0, pi)");
        if (!finite(c.perspective.aspectRatio) || c.perspective.aspectRatio < 0.0)
            fail(where + ": aspectRatio must be > 0");
    }
}

bool is_perspective(const Model& m, size_t node) {
    int c = m.nodes[node].camera;
    return c >= 0 && m.cameras[size_t(c)].type == "perspective";
}

std::string camera_display(const Model& m, size_t node) {
    auto name = [](const std::string& s) { return s.empty() ? std::string("(unnamed)") : s; };
    return name(m.nodes[node].name) + "/" + name(m.cameras[size_t(m.nodes[node].camera)].name);
}

// The camera node: by node name, then camera name, else the first perspective camera found.
// Returns -1 when the scene has none and no name was asked for.
int choose_camera(const Model& m, const std::vector<size_t>& order, const std::string& wanted,
                  Scene& scene, Warnings& warnings) {
    std::vector<size_t> cameras;
    size_t orthographic = 0;
    for (size_t i : order) {
        if (m.nodes[i].camera < 0) continue;
        if (is_perspective(m, i)) {
            cameras.push_back(i);
            scene.camera_names.push_back(camera_display(m, i));
        } else {
            ++orthographic;
        }
    }
    warnings.count("orthographic cameras", orthographic, "ignored");
    if (wanted.empty()) return cameras.empty() ? -1 : int(cameras.front());
    for (size_t i : cameras)
        if (m.nodes[i].name == wanted) return int(i);
    for (size_t i : cameras)
        if (m.cameras[size_t(m.nodes[i].camera)].name == wanted) return int(i);
    std::string known;
    for (const auto& n : scene.camera_names)
        known += (known.empty() ? "" : ", ") + n;
    fail("no perspective camera named '" + wanted + "' (" +
         (known.empty() ? std::string("the scene has none") : "cameras: " + known) + ")");
}

// Thin lens and shutter from extras.drt of the camera object, else of its node.
void read_lens(const Model& m, size_t node, Camera& cam) {
    const auto& gc = m.cameras[size_t(m.nodes[node].camera)];
    std::string where = label("camera", gc.name, size_t(m.nodes[node].camera));
    const Value* drt = drt_object(gc.extras, where);
    if (!drt) {
        // Errors then name the node, whose extras the values came from.
        where = node_label(m, node);
        drt = drt_object(m.nodes[node].extras, where);
    }
    const double aperture = opt_number(drt, "apertureRadius", where).value_or(0.0);
    if (aperture < 0.0) fail(where + ": apertureRadius must be >= 0");
    std::optional<double> focus = opt_number(drt, "focusDistance", where);
    if (aperture > 0.0 && !focus)
        fail(where + ": focusDistance is required when apertureRadius > 0");
    if (focus && *focus <= 0.0) fail(where + ": focusDistance must be > 0");
    const double open = opt_number(drt, "shutterOpen", where).value_or(0.0);
    // A missing shutterClose means an instantaneous shutter at shutterOpen.
    const double close = opt_number(drt, "shutterClose", where).value_or(open);
    if (close < open) fail(where + ": shutterClose must be >= shutterOpen");
    cam.aperture_radius = float(aperture);
    cam.focus_distance = float(focus.value_or(1.0));
    cam.shutter_open = float(open);
    cam.shutter_close = float(close);
    cam.yfov = float(gc.perspective.yfov);
    cam.aspect = float(gc.perspective.aspectRatio);
    cam.camera_name = gc.name;
    cam.node_name = m.nodes[node].name;
}

// The node's world frame without its scale: forward = -Z, up = +Y, right = +X, orthonormal.
void camera_frame(const glm::mat4& world, const std::string& where, Camera& cam) {
    cam.position = glm::vec3(world[3]);
    glm::vec3 forward = -glm::vec3(world[2]);
    glm::vec3 up = glm::vec3(world[1]);
    float fl = glm::length(forward);
    glm::vec3 right = glm::cross(forward, up);
    float rl = glm::length(right);
    if (!(fl > 0.0f) || !(rl > 0.0f) || !std::isfinite(fl) || !std::isfinite(rl) ||
        !all_finite(cam.position))
        fail(where + ": camera node has a degenerate transform");
    cam.forward = forward / fl;
    cam.right = right / rl;
    cam.up = glm::cross(cam.right, cam.forward);
}

// No usable camera: look down -Z at the bounds' centre from far enough that the bounding
// sphere (centre c, radius r = half the bounds' diagonal; r = 1 for empty or zero-size bounds)
// fits the vertical field of view pi/4: position = c + (0, 0, r / sin(yfov / 2)).
void frame_bounds(Scene& scene) {
    Camera cam;
    cam.yfov = std::numbers::pi_v<float> / 4.0f;
    cam.aspect = 0.0f;
    glm::vec3 centre(0.0f);
    float r = 1.0f;
    const bool empty = scene.bounds_lo.x > scene.bounds_hi.x ||
                       scene.bounds_lo.y > scene.bounds_hi.y ||
                       scene.bounds_lo.z > scene.bounds_hi.z;
    if (!empty) {
        centre = 0.5f * (scene.bounds_lo + scene.bounds_hi);
        float half = 0.5f * glm::length(scene.bounds_hi - scene.bounds_lo);
        if (half > 0.0f && std::isfinite(half)) r = half;
    }
    cam.position = centre + glm::vec3(0.0f, 0.0f, r / std::sin(cam.yfov / 2.0f));
    scene.camera = cam;
    scene.default_camera = true;
}

void validate_lights(const Model& m, Warnings& warnings) {
    for (size_t i = 0; i < m.lights.size(); ++i) {
        const auto& l = m.lights[i];
        const std::string where = label("KHR_lights_punctual light", l.name, i);
        if (l.type != "point" && l.type != "spot" && l.type != "directional")
            fail(where + ": unknown type \"" + l.type + "\"");
        if (!(l.color.empty() || l.color.size() == 3)) fail(where + ": color needs 3 values");
        for (double c : l.color)
            if (!finite(c) || c < 0.0) fail(where + ": color must be finite and >= 0");
        if (!finite(l.intensity) || l.intensity < 0.0) fail(where + ": intensity must be >= 0");
        if (l.type == "spot") {
            const double inner = l.spot.innerConeAngle, outer = l.spot.outerConeAngle;
            if (!finite(inner) || inner < 0.0) fail(where + ": innerConeAngle must be >= 0");
            if (!finite(outer) || outer <= inner || outer > std::numbers::pi / 2.0)
                fail(where +
                     ": outerConeAngle must be greater than innerConeAngle and at most pi/2");
        }
        if (l.range != 0.0) warnings.add("light range ignored");
    }
}

PunctualLight convert_light(const Model& m, size_t li, const glm::mat4& world,
                            const std::string& where) {
    const auto& l = m.lights[li];
    PunctualLight out;
    out.name = l.name;
    out.kind = l.type == "spot"          ? PunctualKind::Spot
               : l.type == "directional" ? PunctualKind::Directional
                                         : PunctualKind::Point;
    glm::vec3 color =
        l.color.empty() ? glm::vec3(1.0f) : glm::vec3(l.color[0], l.color[1], l.color[2]);
    out.intensity = color * float(l.intensity);
    out.inner_cone = float(l.spot.innerConeAngle);
    out.outer_cone = float(l.spot.outerConeAngle);
    out.position = glm::vec3(world[3]);
    glm::vec3 d = -glm::vec3(world[2]);
    float len = glm::length(d);
    if (!(len > 0.0f) || !std::isfinite(len) || !all_finite(out.position) ||
        !all_finite(out.intensity))
        fail(where + ": light node has a degenerate transform");
    out.direction = d / len;
    return out;
}

// Motion tracks of the nodes (in `order`) whose world matrix changes while the shutter is open;
// returns each node's track index or STATIC. Nothing moves when the shutter is closed.
std::vector<uint32_t> motion_tracks(const Model& m, const Rig& rig, const std::vector<glm::mat4>& world_open,
                                    const std::vector<size_t>& order, Scene& scene) {
    std::vector<uint32_t> track(rig.rest.size(), STATIC);
    const float open = scene.camera.shutter_open, close = scene.camera.shutter_close;
    if (!(close > open) || rig.channels.empty()) return track;
    std::vector<std::vector<glm::mat4>> poses;
    std::vector<float> times = motion_sample_times(rig, open, close, poses);
    for (size_t i : order) {
        const glm::mat4 inverse_open = glm::inverse(world_open[i]);
        MotionTrack t;
        t.times = times;
        bool moves = false;
        for (size_t k = 0; k < times.size(); ++k) {
            if (!all_finite(poses[k][i]))
                fail(node_label(m, i) + ": animated transform is not finite");
            moves = moves || poses[k][i] != world_open[i];
            t.relative.push_back(poses[k][i] * inverse_open);
        }
        if (!moves) continue;
        t.relative[0] = glm::mat4(1.0f); // exactly: the scene is posed at shutter_open
        track[i] = uint32_t(scene.motions.size());
        scene.motions.push_back(std::move(t));
    }
    return track;
}

glm::vec3 read_background(const Model& m, int s) {
    if (s < 0) return glm::vec3(0.0f);
    const std::string where = label("scene", m.scenes[size_t(s)].name, size_t(s));
    const Value* drt = drt_object(m.scenes[size_t(s)].extras, where);
    if (!drt || !drt->Has("background")) return glm::vec3(0.0f);
    const Value& b = drt->Get("background");
    glm::vec3 out(0.0f);
    bool ok = b.IsArray() && b.ArrayLen() == 3;
    for (int c = 0; ok && c < 3; ++c) {
        const Value& v = b.Get(c);
        ok = v.IsNumber() && finite(v.GetNumberAsDouble()) && v.GetNumberAsDouble() >= 0.0;
        if (ok) out[c] = float(v.GetNumberAsDouble());
    }
    if (!ok || !all_finite(out))
        fail(where + ": extras.drt.background must be 3 finite numbers >= 0");
    return out;
}

void file_warnings(const Model& m, size_t unknown_types, Warnings& warnings) {
    if (!m.textures.empty())
        warnings.count("textures", m.textures.size(), "ignored");
    else
        warnings.count("images", m.images.size(), "ignored");
    warnings.count("skins", m.skins.size(), "ignored");
    warnings.count("accessors of unknown type", unknown_types, "ignored");
    for (const std::string& e : m.extensionsUsed)
        if (!kImplementedExtensions.count(e)) warnings.add("extension " + e + " ignored");
}

Scene build_scene(const Model& m, const std::set<int>& unknown, const LoadOptions& options,
                  Warnings& warnings) {
    Scene scene;
    validate_buffers(m);
    for (size_t i = 0; i < m.accessors.size(); ++i)
        if (!unknown.count(int(i))) validate_accessor(m, i);
    const std::vector<int32_t> parent = validate_nodes(m);
    std::vector<int> roots;
    const int scene_index = scene_roots(m, parent, roots);
    const std::vector<size_t> order = traverse(m, roots);
    validate_cameras(m);
    validate_lights(m, warnings);
    file_warnings(m, unknown.size(), warnings);

    scene.materials.push_back(Material{}); // drt's default: diffuse grey 0.8
    for (size_t i = 0; i < m.materials.size(); ++i)
        scene.materials.push_back(convert_material(m, i, warnings));
    const Rig rig = build_rig(m, parent, unknown, scene, warnings);
    const auto meshes = decode_meshes(m, unknown, order, warnings);
    scene.background = read_background(m, scene_index);

    const int cam_node = choose_camera(m, order, options.camera, scene, warnings);
    if (cam_node >= 0) read_lens(m, size_t(cam_node), scene.camera);
    // The scene is posed at the opening of the shutter; nodes that move while it is open get
    // a MotionTrack that carries that pose through the shutter interval.
    const std::vector<glm::mat4> world = pose_nodes(rig, scene.camera.shutter_open);
    const std::vector<uint32_t> track = motion_tracks(m, rig, world, order, scene);

    for (size_t i : order) {
        const tinygltf::Node& node = m.nodes[i];
        const std::string where = node_label(m, i);
        if (!all_finite(world[i])) fail(where + ": world transform is not finite");
        if (node.mesh >= 0)
            instance_mesh(meshes[size_t(node.mesh)], world[i], uint32_t(i), track[i], where,
                          scene);
        add_sphere(m, i, world[i], track[i], scene);
        int light = node_light(m, i);
        if (light >= 0) {
            scene.punctual_lights.push_back(convert_light(m, size_t(light), world[i], where));
            scene.punctual_lights.back().motion = track[i];
        }
    }
    if (cam_node >= 0) scene.camera.motion = track[size_t(cam_node)];
    if (uint64_t(scene.spheres.size()) * kGpuSphereBytes > kMaxBufferBytes)
        fail("scene too large: " + str(scene.spheres.size()) + " spheres");
    if (cam_node >= 0)
        camera_frame(world[size_t(cam_node)], node_label(m, size_t(cam_node)), scene.camera);
    else
        frame_bounds(scene);
    return scene;
}

} // namespace

Scene load_gltf(const std::string& path, const LoadOptions& options) {
    try {
        Warnings warnings;
        std::set<int> unknown_type_accessors;
        Model model = parse_model(path, unknown_type_accessors, warnings);
        Scene scene = build_scene(model, unknown_type_accessors, options, warnings);
        scene.warnings = std::move(warnings.list);
        return scene;
    } catch (const std::bad_alloc&) {
        throw Error(path + ": out of memory");
    } catch (const std::exception& e) {
        throw Error(path + ": " + one_line(e.what()));
    }
}

} // namespace drt
