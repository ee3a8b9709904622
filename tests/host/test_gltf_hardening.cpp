// test_gltf_hardening.cpp — the loader as attack surface (docs/reliability.md): JSON nesting
// and size limits on the raw bytes, the glTF schema checked on the JSON's own values (indices,
// offsets, strides, alignment, float range, camera bounds, key times), the files a scene may
// reach, the resource limits, motion that costs what moves, and every fuzzer reproducer in
// tests/data/gltf/fuzz refused in one line. Expected limits come from host/scene/limits.h;
// expected validity from the glTF 2.0 schema (specification/2.0/schema) and spec.
#include "scene/gltf.h"
#include "scene/limits.h"
#include "temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <vector>

namespace {

using drt::Scene;
using nlohmann::json;
namespace fs = std::filesystem;

// ---- Building documents ------------------------------------------------------------------------

std::string base64(const std::vector<unsigned char>& data) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < data.size(); i += 3) {
        uint32_t v = uint32_t(data[i]) << 16;
        if (i + 1 < data.size()) v |= uint32_t(data[i + 1]) << 8;
        if (i + 2 < data.size()) v |= data[i + 2];
        out += digits[(v >> 18) & 63];
        out += digits[(v >> 12) & 63];
        out += i + 1 < data.size() ? digits[(v >> 6) & 63] : '=';
        out += i + 2 < data.size() ? digits[v & 63] : '=';
    }
    return out;
}

// Binary data built view by view, each view 4-byte aligned.
struct Bytes {
    std::vector<unsigned char> data;
    json views = json::array();
    size_t add(const void* p, size_t n) {
        while (data.size() % 4)
            data.push_back(0);
        const size_t at = data.size();
        data.insert(data.end(), static_cast<const unsigned char*>(p),
                    static_cast<const unsigned char*>(p) + n);
        views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", n}});
        return views.size() - 1;
    }
    template <typename T> size_t add(const std::vector<T>& v) {
        return add(v.data(), v.size() * sizeof(T));
    }
    json buffer() const {
        return {{"byteLength", data.size()},
                {"uri", "data:application/octet-stream;base64," + base64(data)}};
    }
};

// A valid document that uses every kind of object drt reads (and some it ignores): a triangle
// with normals, indices and a sparse copy of its positions, a material with textures and the
// three KHR_materials extensions, a camera with lens and shutter [0, 1], a spot light, a sphere,
// a skin, and a rotation of the triangle's node from key time 0 to `times.back()`.
json base_doc(std::vector<float> times = {0.0f, 1.0f}, size_t per_key = 1) {
    Bytes b;
    const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::vector<float> nor = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    const std::vector<uint16_t> idx = {0, 1, 2, 0}; // 8 bytes: the fourth pads the view
    std::vector<float> rot; // per_key values a key (3: CUBICSPLINE's tangents and value)
    for (size_t k = 0; k < times.size() * per_key; ++k) {
        const float a = 0.5f * std::numbers::pi_v<float> * float(k / per_key); // 90 degrees a key
        rot.insert(rot.end(), {0.0f, 0.0f, std::sin(a / 2), std::cos(a / 2)});
    }
    const std::vector<uint16_t> sparse_idx = {1, 0};
    const std::vector<float> sparse_val = {2, 0, 0};
    const std::vector<float> bind = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const size_t v_pos = b.add(pos), v_nor = b.add(nor), v_idx = b.add(idx), v_t = b.add(times),
                 v_rot = b.add(rot), v_si = b.add(sparse_idx), v_sv = b.add(sparse_val),
                 v_bind = b.add(bind);
    json doc;
    doc["asset"] = {{"version", "2.0"}};
    doc["extensionsUsed"] = {"KHR_lights_punctual", "KHR_materials_emissive_strength",
                             "KHR_materials_transmission", "KHR_materials_ior"};
    doc["buffers"] = {b.buffer()};
    doc["bufferViews"] = b.views;
    doc["bufferViews"][v_pos]["byteStride"] = 12;
    doc["bufferViews"][v_pos]["target"] = 34962;
    doc["accessors"] = {
        {{"bufferView", v_pos},
         {"componentType", 5126},
         {"count", 3},
         {"type", "VEC3"},
         {"min", {0, 0, 0}},
         {"max", {1, 1, 0}}},
        {{"bufferView", v_nor}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
        {{"bufferView", v_idx}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}},
        {{"bufferView", v_t}, {"componentType", 5126}, {"count", times.size()}, {"type", "SCALAR"}},
        {{"bufferView", v_rot},
         {"componentType", 5126},
         {"count", times.size() * per_key},
         {"type", "VEC4"}},
        {{"bufferView", v_pos},
         {"componentType", 5126},
         {"count", 3},
         {"type", "VEC3"},
         {"sparse",
          {{"count", 1},
           {"indices", {{"bufferView", v_si}, {"componentType", 5123}}},
           {"values", {{"bufferView", v_sv}}}}}},
        {{"bufferView", v_bind}, {"componentType", 5126}, {"count", 1}, {"type", "MAT4"}}};
    doc["meshes"] = {{{"name", "tri"},
                      {"primitives",
                       {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}},
                         {"indices", 2},
                         {"material", 0},
                         {"mode", 4}},
                        {{"attributes", {{"POSITION", 5}}}}}}}};
    doc["materials"] = {{{"name", "mat"},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.5, 0.5, 0.5, 1}},
                           {"metallicFactor", 0},
                           {"roughnessFactor", 1},
                           {"baseColorTexture", {{"index", 0}}}}},
                         {"normalTexture", {{"index", 0}, {"scale", 1}}},
                         {"emissiveFactor", {0.1, 0.1, 0.1}},
                         {"extensions",
                          {{"KHR_materials_emissive_strength", {{"emissiveStrength", 2}}},
                           {"KHR_materials_transmission", {{"transmissionFactor", 0.5}}},
                           {"KHR_materials_ior", {{"ior", 1.4}}}}}}};
    doc["textures"] = {{{"source", 0}, {"sampler", 0}}};
    doc["images"] = {{{"uri", "data:image/png;base64,AAAA"}}};
    doc["samplers"] = {{{"magFilter", 9729}}};
    doc["cameras"] = {
        {{"name", "cam"},
         {"type", "perspective"},
         {"perspective", {{"yfov", 0.8}, {"aspectRatio", 1.5}, {"znear", 0.1}, {"zfar", 100}}},
         {"extras",
          {{"drt",
            {{"apertureRadius", 0.01},
             {"focusDistance", 5},
             {"shutterOpen", 0},
             {"shutterClose", 1}}}}}}};
    doc["extensions"] = {{"KHR_lights_punctual",
                          {{"lights",
                            {{{"type", "spot"},
                              {"color", {1, 1, 1}},
                              {"intensity", 10},
                              {"range", 5},
                              {"spot", {{"innerConeAngle", 0.1}, {"outerConeAngle", 0.5}}}}}}}}};
    doc["nodes"] = {{{"name", "spinner"}, {"mesh", 0}, {"skin", 0}},
                    {{"name", "eye"}, {"camera", 0}, {"translation", {0, 0, 5}}},
                    {{"name", "lamp"},
                     {"translation", {0, 3, 0}},
                     {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
                    {{"name", "ball"},
                     {"translation", {3, 0, 0}},
                     {"extras", {{"drt", {{"sphere", {{"radius", 0.5}, {"material", 0}}}}}}}},
                    {{"name", "joint"}}};
    // tinygltf 2.7 requires inverseBindMatrices, which the schema makes optional.
    doc["skins"] = {{{"joints", {4}}, {"inverseBindMatrices", 6}}};
    doc["animations"] = {
        {{"samplers", {{{"input", 3}, {"output", 4}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}}}}}};
    doc["scenes"] = {
        {{"nodes", {0, 1, 2, 3, 4}}, {"extras", {{"drt", {{"background", {0.1, 0.2, 0.3}}}}}}}};
    doc["scene"] = 0;
    return doc;
}

Scene load_text(const std::string& text, const std::string& name = "doc.gltf") {
    return drt::load_gltf_memory(
        std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(text.data()),
                                       text.size()),
        name);
}

Scene load_doc(const json& doc) {
    return load_text(doc.dump());
}

// The one-line message of the refusal, "" when it loads.
std::string refusal(const std::string& text, const std::string& name = "doc.gltf") {
    try {
        load_text(text, name);
    } catch (const drt::Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        EXPECT_EQ(what.rfind(name + ": ", 0), 0u) << what;
        return what;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "not a drt::Error: " << e.what();
        return e.what();
    }
    return "";
}

#define EXPECT_REFUSED(text, fragment)                                                             \
    do {                                                                                           \
        const std::string message_ = refusal(text);                                                \
        EXPECT_NE(message_.find(fragment), std::string::npos)                                      \
            << "wanted \"" << (fragment) << "\" in: '" << message_ << "'";                         \
    } while (0)

// "/meshes/0/primitives/0/indices" as drt names the place: "meshes[0].primitives[0].indices".
std::string place(const std::string& pointer) {
    std::string out;
    size_t i = 1;
    while (i <= pointer.size()) {
        size_t j = pointer.find('/', i);
        if (j == std::string::npos) j = pointer.size();
        const std::string token = pointer.substr(i, j - i);
        const bool number =
            !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
        if (number) {
            out += '[';
            out += token;
            out += ']';
        } else {
            if (!out.empty()) out += '.';
            out += token;
        }
        i = j + 1;
    }
    return out;
}

json with(json doc, const std::string& pointer, const json& value) {
    doc[json::json_pointer(pointer)] = value;
    return doc;
}

// ---- The base document -------------------------------------------------------------------------

TEST(GltfHardening, TheBaseDocumentLoadsWithEveryFeature) {
    // Every refusal below changes one value of this document, so this proves it is the change
    // that is refused.
    Scene s = load_doc(base_doc());
    EXPECT_EQ(s.triangles.size(), 2u);
    EXPECT_EQ(s.spheres.size(), 1u);
    ASSERT_EQ(s.punctual_lights.size(), 1u);
    EXPECT_EQ(s.camera.node_name, "eye");
    EXPECT_FLOAT_EQ(s.camera.shutter_close, 1.0f);
    ASSERT_EQ(s.motions.size(), 1u); // the spinner turns; nothing else moves
    EXPECT_EQ(s.triangles[0].motion, 0u);
    EXPECT_EQ(s.spheres[0].motion, drt::STATIC);
    // The sparse copy: vertex 1 replaced by (2, 0, 0).
    EXPECT_EQ(s.triangles[1].p[1], glm::vec3(2, 0, 0));
}

// ---- Indices -----------------------------------------------------------------------------------

TEST(GltfHardening, EveryIndexMustBeAnIntegerInsideItsArray) {
    // glTFid.schema.json: an integer >= 0; and it must name an element that exists. tinygltf
    // reads -1, "x", 1.5 and 4294967296 (truncated to 32 bits: 0) alike, so each was a silent
    // default or a wrong object before.
    const char* pointers[] = {
        "/scene",
        "/scenes/0/nodes/0",
        "/nodes/0/mesh",
        "/nodes/0/skin",
        "/nodes/1/camera",
        "/nodes/0/children/0",
        "/nodes/2/extensions/KHR_lights_punctual/light",
        "/nodes/3/extras/drt/sphere/material",
        "/meshes/0/primitives/0/indices",
        "/meshes/0/primitives/0/material",
        "/meshes/0/primitives/0/attributes/POSITION",
        "/accessors/0/bufferView",
        "/accessors/5/sparse/indices/bufferView",
        "/accessors/5/sparse/values/bufferView",
        "/bufferViews/0/buffer",
        "/animations/0/channels/0/sampler",
        "/animations/0/channels/0/target/node",
        "/animations/0/samplers/0/input",
        "/animations/0/samplers/0/output",
        "/textures/0/source",
        "/textures/0/sampler",
        "/materials/0/normalTexture/index",
        "/materials/0/pbrMetallicRoughness/baseColorTexture/index",
        "/skins/0/joints/0",
    };
    const json bad[] = {-1, 4294967296ull, 18446744073709551615ull, "x", 1.5, 99};
    const char* shown[] = {"-1", "4294967296", "18446744073709551615", "\"x\"", "1.5", "99"};
    for (const char* p : pointers) {
        for (size_t v = 0; v < std::size(bad); ++v) {
            SCOPED_TRACE(std::string(p) + " = " + shown[v]);
            const std::string message = refusal(with(base_doc(), p, bad[v]).dump());
            EXPECT_NE(message.find(place(p)), std::string::npos) << message;
            EXPECT_NE(message.find(shown[v]), std::string::npos) << message;
        }
    }
}

TEST(GltfHardening, AbsentIndicesStayAbsentAndMinusOneIsRefused) {
    // tinygltf marks "no indices" with -1 itself: only the JSON can tell them apart.
    json doc = base_doc();
    doc["meshes"][0]["primitives"][0].erase("indices");
    EXPECT_EQ(load_doc(doc).triangles.size(), 2u);
    EXPECT_REFUSED(with(base_doc(), "/meshes/0/primitives/0/indices", -1).dump(),
                   "meshes[0].primitives[0].indices (mesh 'tri'): -1 is not an index into "
                   "accessors (0 to 6)");
    EXPECT_REFUSED(with(base_doc(), "/nodes/0/mesh", "x").dump(),
                   "nodes[0].mesh (node 'spinner'): \"x\" is not an integer");
    EXPECT_REFUSED(
        with(base_doc(), "/nodes/0/mesh", 4294967296ull).dump(),
        "nodes[0].mesh (node 'spinner'): 4294967296 is not an index into meshes (0 to 0)");
}

TEST(GltfHardening, IntegersWrittenAsDecimalsAreTheIntegersTheyAre) {
    // The spec's "JSON Encoding": 100, 100.0 and 1e2 are the same integer. tinygltf drops the
    // decimal forms (the mesh vanished, the offset read 0); drt rewrites them first.
    const Scene base = load_doc(base_doc());
    json doc = base_doc();
    doc["nodes"][0]["mesh"] = 0.0;
    doc["meshes"][0]["primitives"][0]["indices"] = 2.0;
    doc["accessors"][0]["count"] = 3e0;
    doc["bufferViews"][1]["byteOffset"] = double(doc["bufferViews"][1]["byteOffset"].get<int>());
    doc["scene"] = 0.0;
    const Scene s = load_doc(doc);
    ASSERT_EQ(s.triangles.size(), base.triangles.size());
    for (size_t i = 0; i < s.triangles.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(s.triangles[i].p[k], base.triangles[i].p[k]);
            EXPECT_EQ(s.triangles[i].n[k], base.triangles[i].n[k]);
        }
    EXPECT_REFUSED(with(base_doc(), "/nodes/0/mesh", 0.5).dump(), "0.5 is not an integer");
}

// ---- Offsets, lengths, strides, alignment ------------------------------------------------------

TEST(GltfHardening, OffsetsLengthsAndStridesMustBeInRange) {
    // bufferView.schema.json and accessor.schema.json bounds.
    EXPECT_REFUSED(with(base_doc(), "/bufferViews/0/byteOffset", -4).dump(),
                   "bufferViews[0].byteOffset: -4 is out of range (>= 0)");
    EXPECT_REFUSED(with(base_doc(), "/accessors/0/byteOffset", -4).dump(),
                   "accessors[0].byteOffset: -4 is out of range (>= 0)");
    EXPECT_REFUSED(with(base_doc(), "/bufferViews/0/byteStride", 0).dump(),
                   "bufferViews[0].byteStride: 0 is out of range (4 to 252)");
    EXPECT_REFUSED(with(base_doc(), "/bufferViews/0/byteStride", 14).dump(),
                   "bufferViews[0].byteStride: 14 is not a multiple of 4");
    EXPECT_REFUSED(with(base_doc(), "/bufferViews/0/byteLength", 0).dump(),
                   "bufferViews[0].byteLength: 0 is out of range (>= 1)");
    EXPECT_REFUSED(with(base_doc(), "/buffers/0/byteLength", "36").dump(),
                   "buffers[0].byteLength: \"36\" is not an integer");
    EXPECT_REFUSED(with(base_doc(), "/accessors/0/count", 0).dump(),
                   "accessors[0].count: 0 is out of range (>= 1)");
    EXPECT_REFUSED(with(base_doc(), "/accessors/5/sparse/count", 4294967297ull).dump(),
                   "accessors[5].sparse.count: 4294967297 is out of range (1 to 2147483647)");
    EXPECT_REFUSED(with(base_doc(), "/meshes/0/primitives/0/mode", -1).dump(),
                   "meshes[0].primitives[0].mode (mesh 'tri'): -1 is out of range (0 to 6)");
    EXPECT_REFUSED(with(base_doc(), "/accessors/0/componentType", 5124).dump(),
                   "accessors[0].componentType: 5124 is not a glTF 2.0 component type");
}

TEST(GltfHardening, AccessorsAreAlignedAsTheSpecAsks) {
    // Spec, "Data Alignment": accessor.byteOffset and bufferView.byteOffset + accessor.byteOffset
    // are multiples of the component size; vertex attributes start at multiples of 4.
    EXPECT_REFUSED(with(base_doc(), "/accessors/1/byteOffset", 2).dump(),
                   "accessors[1].byteOffset: 2 is not a multiple of the component size 4");
    json doc = base_doc();
    doc["bufferViews"][1]["byteOffset"] = doc["bufferViews"][1]["byteOffset"].get<int>() + 2;
    EXPECT_REFUSED(doc.dump(), "(bufferViews[1].byteOffset + byteOffset), is not a multiple of "
                               "the component size 4");
    // Indices (2-byte components) at offset 1, then at offset 2 as a vertex attribute.
    EXPECT_REFUSED(with(base_doc(), "/accessors/2/byteOffset", 1).dump(),
                   "accessors[2].byteOffset: 1 is not a multiple of the component size 2");
    doc = with(base_doc(), "/accessors/2/byteOffset", 2);
    doc["accessors"][2]["count"] = 2;
    doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2;
    EXPECT_REFUSED(doc.dump(), "attributes.TEXCOORD_0 (mesh 'tri'): accessors[2].byteOffset 2 is "
                               "not a multiple of 4");
}

// ---- Numbers -----------------------------------------------------------------------------------

TEST(GltfHardening, NumbersMustFitAFloat) {
    // drt narrows every number it reads to a 32-bit float (FLT_MAX = 3.40282e+38); 1e39 is
    // finite as a double, infinite as a float. apertureRadius 1e39 rendered a black image with
    // exit 0, and a light intensity of 1e308 said "degenerate transform".
    const std::pair<const char*, const char*> cases[] = {
        {"/cameras/0/extras/drt/apertureRadius", "apertureRadius"},
        {"/cameras/0/extras/drt/shutterClose", "shutterClose"},
        {"/cameras/0/perspective/zfar", "zfar"},
        {"/nodes/1/translation/0", "translation[0]"},
        {"/nodes/3/extras/drt/sphere/radius", "radius"},
        {"/extensions/KHR_lights_punctual/lights/0/intensity", "intensity"},
        {"/materials/0/extensions/KHR_materials_emissive_strength/emissiveStrength",
         "emissiveStrength"},
        {"/scenes/0/extras/drt/background/1", "background[1]"},
    };
    for (const auto& [pointer, name] : cases) {
        SCOPED_TRACE(pointer);
        const std::string message = refusal(with(base_doc(), pointer, 1e39).dump());
        EXPECT_NE(message.find(name), std::string::npos) << message;
        EXPECT_NE(message.find("1e+39 does not fit a 32-bit float"), std::string::npos) << message;
    }
    EXPECT_REFUSED(
        with(base_doc(), "/extensions/KHR_lights_punctual/lights/0/intensity", 1e308).dump(),
        "lights[0].intensity: 1e+308 does not fit a 32-bit float");
    // Each factor fits, their product does not: the light's own name, not its node's transform.
    json doc = with(base_doc(), "/extensions/KHR_lights_punctual/lights/0/intensity", 3e38);
    doc["extensions"]["KHR_lights_punctual"]["lights"][0]["color"] = {1, 2, 1};
    EXPECT_REFUSED(doc.dump(), "light 0: color x intensity overflows a 32-bit float");
    // Integers too large for tinygltf's 32-bit ints inside extension values keep their value.
    doc =
        with(base_doc(), "/materials/0/extensions/KHR_materials_emissive_strength/emissiveStrength",
             4294967296ull);
    EXPECT_FLOAT_EQ(load_doc(doc).materials[1].emission.x, 0.1f * 4294967296.0f);
}

TEST(GltfHardening, AnIorOfZeroIsInfiniteAndBelowOneIsRefused) {
    // material.KHR_materials_ior.schema.json: ior is 0 or >= 1; 0 is "positive infinity",
    // where the Fresnel term "MUST evaluate to 1.0" (ShaderMaterials.FresnelIsOneForIorZero).
    const char* ior = "/materials/0/extensions/KHR_materials_ior/ior";
    EXPECT_EQ(load_doc(with(base_doc(), ior, 0)).materials[1].ior, drt::INFINITE_IOR);
    EXPECT_FLOAT_EQ(load_doc(with(base_doc(), ior, 1)).materials[1].ior, 1.0f);
    EXPECT_REFUSED(with(base_doc(), ior, 0.5).dump(), "ior must be 0 or >= 1");
}

TEST(GltfHardening, CamerasKeepTheirSchemaBounds) {
    // camera.perspective.schema.json: aspectRatio > 0, yfov > 0, znear > 0, zfar > znear;
    // camera.orthographic.schema.json: xmag, ymag != 0, zfar > znear >= 0; one projection only.
    EXPECT_REFUSED(with(base_doc(), "/cameras/0/perspective/aspectRatio", 0).dump(),
                   "cameras[0].perspective.aspectRatio (camera 'cam'): 0 is out of range (> 0)");
    EXPECT_REFUSED(with(base_doc(), "/cameras/0/perspective/yfov", 0).dump(), "yfov");
    EXPECT_REFUSED(with(base_doc(), "/cameras/0/perspective/znear", 0).dump(),
                   "znear (camera 'cam'): 0 is out of range (> 0)");
    EXPECT_REFUSED(with(base_doc(), "/cameras/0/perspective/znear", 200).dump(),
                   "zfar (camera 'cam'): 100 is not greater than znear 200");
    EXPECT_REFUSED(with(base_doc(), "/cameras/0/type", "fisheye").dump(),
                   "\"fisheye\" is neither perspective nor orthographic");
    EXPECT_REFUSED(with(base_doc(), "/cameras/0/orthographic",
                        json{{"xmag", 1}, {"ymag", 1}, {"znear", 0}, {"zfar", 1}})
                       .dump(),
                   "both perspective and orthographic");
    json ortho = {{"type", "orthographic"},
                  {"orthographic", {{"xmag", 0}, {"ymag", 1}, {"znear", 0}, {"zfar", 1}}}};
    EXPECT_REFUSED(with(base_doc(), "/cameras/1", ortho).dump(), "xmag: must not be 0");
    ortho["orthographic"]["xmag"] = 1;
    ortho["orthographic"]["zfar"] = 0.0;
    EXPECT_REFUSED(with(base_doc(), "/cameras/1", ortho).dump(), "zfar");
    ortho["orthographic"]["zfar"] = 2;
    EXPECT_EQ(refusal(with(base_doc(), "/cameras/1", ortho).dump()), "");
    // Negative magnifications, which the schema allows ("SHOULD NOT"), would mirror the image.
    ortho["orthographic"]["ymag"] = -1;
    EXPECT_REFUSED(with(base_doc(), "/cameras/1", ortho).dump(), "xmag and ymag must be > 0");
}

TEST(GltfHardening, KeyTimesIncreaseStrictlyFromZero) {
    // animation.sampler.schema.json: time[0] >= 0 and time[n + 1] > time[n].
    EXPECT_EQ(refusal(base_doc({0.0f, 0.5f, 1.0f}).dump()), "");
    EXPECT_REFUSED(base_doc({0.0f, 0.5f, 0.5f}).dump(),
                   "key time 2 (0.500000 s) does not come after key 1 (0.500000 s)");
    EXPECT_REFUSED(base_doc({0.0f, 1.0f, 0.5f}).dump(), "does not come after key 1");
    EXPECT_REFUSED(base_doc({-1.0f, 1.0f}).dump(), "key time 0 is -1.000000, below 0");
    EXPECT_REFUSED(base_doc({0.0f, std::nanf("")}).dump(), "key time 1 is not finite");
    json doc = base_doc({0.0f}, 3); // (in-tangent, value, out-tangent) of one key
    doc["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";
    const std::string message = refusal(doc.dump());
    EXPECT_NE(message.find("CUBICSPLINE sampler needs at least two keys"), std::string::npos)
        << message;
}

TEST(GltfHardening, NodesHaveAMatrixOrTrsAndDependenciesTheirMesh) {
    // node.schema.json: not both matrix and TRS; skin and weights need a mesh.
    EXPECT_REFUSED(
        with(base_doc(), "/nodes/1/matrix", json{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1})
            .dump(),
        "nodes[1] (node 'eye'): a matrix and translation, rotation or scale");
    EXPECT_REFUSED(with(base_doc(), "/nodes/4/skin", 0).dump(), "a skin needs a mesh");
    EXPECT_REFUSED(with(base_doc(), "/nodes/0/extensions/KHR_lights_punctual", 3).dump(),
                   "nodes[0].extensions.KHR_lights_punctual (node 'spinner'): 3 is not an object");
}

// ---- JSON depth and size -----------------------------------------------------------------------

std::string nested(const std::string& open, const std::string& close, size_t depth,
                   const std::string& inner = "") {
    std::string s;
    s.reserve(depth * (open.size() + close.size()) + inner.size());
    for (size_t i = 0; i < depth; ++i)
        s += open;
    s += inner;
    for (size_t i = 0; i < depth; ++i)
        s += close;
    return s;
}

TEST(GltfHardening, DeepNestingIsOneErrorNotAStackOverflow) {
    // tinygltf converts extras and extension values recursively: 15,000 levels overflowed the
    // stack (SIGSEGV, nothing on stderr). The depth is refused on the raw bytes, before any
    // parser runs. The document itself is depth 1, so extras may nest kMaxJsonDepth - 1 levels.
    const size_t limit = drt::limits::kMaxJsonDepth;
    auto with_extras = [](const std::string& extras) {
        return R"({"asset": {"version": "2.0"}, "extras": )" + extras + "}";
    };
    EXPECT_EQ(refusal(with_extras(nested("[", "]", limit - 1))), "");
    const std::string expected =
        "JSON nests deeper than drt's limit of " + std::to_string(limit) + " levels";
    EXPECT_REFUSED(with_extras(nested("[", "]", limit)), expected);
    EXPECT_REFUSED(with_extras(nested("[", "]", 100000)), expected);
    EXPECT_REFUSED(with_extras(nested("{\"a\":", "}", 100000, "1")), expected);
    EXPECT_REFUSED(R"({"asset": {"version": "2.0"}, "nodes": [{"extensions": {"X": )" +
                       nested("{\"a\":", "}", 15000, "1") + "}}]}",
                   expected);
    // Brackets inside strings (escaped quotes too) are not nesting.
    EXPECT_EQ(refusal(with_extras("\"\\\"" + std::string(100000, '[') + "\"")), "");
}

TEST(GltfHardening, DeepNestingInAGlbIsRefusedToo) {
    std::string text =
        R"({"asset": {"version": "2.0"}, "extras": )" + nested("[", "]", 20000) + "}";
    while (text.size() % 4)
        text += ' ';
    std::string glb = "glTF";
    auto put = [&](uint32_t v) {
        for (int i = 0; i < 4; ++i)
            glb += char(v >> (8 * i));
    };
    put(2);
    put(uint32_t(20 + text.size()));
    put(uint32_t(text.size()));
    put(0x4E4F534Au);
    glb += text;
    EXPECT_NE(refusal(glb, "deep.glb").find("JSON nests deeper"), std::string::npos);
}

TEST(GltfHardening, TooManyJsonValuesAreRefusedBeforeParsing) {
    const uint64_t limit = drt::limits::kMaxJsonValues;
    std::string text = R"({"asset": {"version": "2.0"}, "extras": [)";
    text.reserve(text.size() + 2 * limit + 8);
    for (uint64_t i = 0; i < limit; ++i)
        text += "0,";
    text += "0]}";
    EXPECT_REFUSED(text, "JSON has more than drt's limit of " + std::to_string(limit) + " values");
}

TEST(GltfHardening, ModelsTooLargeForTinygltfAreRefusedBeforeItBuildsThem) {
    // 1.1 million "{}" materials: 3.3 MB of JSON, 2.2 GB of tinygltf::Material (2144 bytes each).
    std::string text = R"({"asset": {"version": "2.0"}, "materials": [)";
    for (int i = 0; i < 1100000; ++i)
        text += i ? ",{}" : "{}";
    text += "]}";
    EXPECT_REFUSED(text, "MiB of tinygltf objects (drt's limit is 2048 MiB");
}

// ---- Files a scene may reach -------------------------------------------------------------------

class GltfFileAccess : public ::testing::Test {
  protected:
    // A scene folder (scene.gltf is written by scene()) with mesh.bin, a subfolder and a file
    // outside it.
    fs::path folder = drt::test::temp_dir("files/scene");
    fs::path outside = drt::test::temp_dir("files/outside");
    std::vector<unsigned char> bin;
    void SetUp() override {
        const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        bin.assign(reinterpret_cast<const unsigned char*>(pos),
                   reinterpret_cast<const unsigned char*>(pos) + sizeof pos);
        write(folder / "mesh.bin", bin);
        write(outside / "mesh.bin", bin);
        fs::create_directories(folder / "sub");
    }
    static void write(const fs::path& p, const std::vector<unsigned char>& bytes) {
        std::ofstream(p, std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    }
    // A scene whose triangle's buffer is `uri`; returns its path.
    std::string scene(const std::string& uri) {
        json doc = {
            {"asset", {{"version", "2.0"}}},
            {"buffers", {{{"byteLength", bin.size()}, {"uri", uri}}}},
            {"bufferViews", {{{"buffer", 0}, {"byteLength", bin.size()}}}},
            {"accessors",
             {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}},
            {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
            {"nodes", {{{"mesh", 0}}}}};
        const std::string path = (folder / "scene.gltf").string();
        std::ofstream(path) << doc.dump();
        return path;
    }
    std::string error(const std::string& uri) {
        try {
            drt::load_gltf(scene(uri));
        } catch (const drt::Error& e) {
            return e.what();
        }
        return "";
    }
};

TEST_F(GltfFileAccess, RelativeUrisInsideTheFolderLoad) {
    EXPECT_EQ(drt::load_gltf(scene("mesh.bin")).triangles.size(), 1u);
    EXPECT_EQ(drt::load_gltf(scene("sub/../mesh.bin")).triangles.size(), 1u);
    EXPECT_EQ(drt::load_gltf(scene("./mesh.bin")).triangles.size(), 1u);
    // A symbolic link inside the folder is followed: whoever made the folder chose it.
    fs::remove(folder / "link.bin");
    fs::create_symlink(outside / "mesh.bin", folder / "link.bin");
    EXPECT_EQ(drt::load_gltf(scene("link.bin")).triangles.size(), 1u);
}

TEST_F(GltfFileAccess, UrisThatLeaveTheFolderAreRefusedBeforeAnythingIsOpened) {
    const std::string outside_rel = "../outside/mesh.bin"; // exists, and has the right size
    EXPECT_NE(error(outside_rel)
                  .find("buffers[0].uri: \"../outside/mesh.bin\" leaves the scene's "
                        "folder"),
              std::string::npos);
    EXPECT_NE(error("../../../../etc/passwd").find("leaves the scene's folder"), std::string::npos);
    EXPECT_NE(error("sub/../../outside/mesh.bin").find("leaves"), std::string::npos);
    EXPECT_NE(error("%2e%2e/outside/mesh.bin").find("leaves"), std::string::npos); // decoded
    EXPECT_NE(error("/etc/passwd").find("is an absolute path"), std::string::npos);
    EXPECT_NE(error("file:///etc/passwd").find("names a scheme"), std::string::npos);
    EXPECT_NE(error("mesh%zz.bin").find("malformed percent-escape"), std::string::npos);
    EXPECT_NE(error("mesh%00.bin").find("control character"), std::string::npos);
}

TEST_F(GltfFileAccess, WhatAUriNamesMustBeARegularFileWithinTheSizeLimit) {
    // A directory said "out of memory" before (tinygltf's reader sized it as a huge file).
    EXPECT_NE(error("sub").find("is a directory, not a file"), std::string::npos) << error("sub");
    // A FIFO would block the reader for ever.
    fs::remove(folder / "fifo.bin");
    ASSERT_EQ(::mkfifo((folder / "fifo.bin").c_str(), 0600), 0);
    EXPECT_NE(error("fifo.bin").find("is not a regular file"), std::string::npos);
    // A sparse file one byte over the limit, refused by its size before it is read.
    const fs::path big = folder / "big.bin";
    { std::ofstream(big.string()); }
    fs::resize_file(big, drt::limits::kMaxFileBytes + 1);
    EXPECT_NE(error("big.bin").find("larger than drt's limit of 1024 MiB"), std::string::npos);
    fs::remove(big);
}

TEST_F(GltfFileAccess, TheSceneFileItselfHasTheSizeLimit) {
    const fs::path big = folder / "big.gltf";
    { std::ofstream(big.string()); }
    fs::resize_file(big, drt::limits::kMaxFileBytes + 1);
    try {
        drt::load_gltf(big.string());
        ADD_FAILURE() << "loaded";
    } catch (const drt::Error& e) {
        EXPECT_NE(std::string(e.what()).find("file larger than drt's limit of 1024 MiB"),
                  std::string::npos)
            << e.what();
    }
    fs::remove(big);
}

TEST_F(GltfFileAccess, AFileInMemoryReachesNoFiles) {
    std::ifstream f(scene("mesh.bin"));
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_NE(refusal(text).find("File not found"), std::string::npos);
}

// ---- Motion costs what moves -------------------------------------------------------------------

// A rotating node (two keys, 0 to 180 degrees about +Z over the shutter [0, 1]) that carries a
// triangle, a camera, and `empty` nodes that carry nothing, as `children` of the rotating node
// or as roots.
std::string spinning_scene(size_t empty, bool children, bool spinning = true) {
    Bytes b;
    const std::vector<float> pos = {1, 0, 0, 2, 0, 0, 1, 1, 0}, times = {0, 1};
    const std::vector<float> rot = {0, 0, 0, 1, 0, 0, 1, 0}; // identity, 180 degrees about +Z
    b.add(pos);
    b.add(times);
    b.add(rot);
    json doc;
    doc["asset"] = {{"version", "2.0"}};
    doc["buffers"] = {b.buffer()};
    doc["bufferViews"] = b.views;
    doc["accessors"] = {
        {{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}},
        {{"bufferView", 2}, {"componentType", 5126}, {"count", 2}, {"type", "VEC4"}}};
    doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}};
    doc["cameras"] = {{{"type", "perspective"},
                       {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}},
                       {"extras", {{"drt", {{"shutterOpen", 0}, {"shutterClose", 1}}}}}}};
    if (spinning)
        doc["animations"] = {
            {{"samplers", {{{"input", 1}, {"output", 2}}}},
             {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}}}}}};
    // Written as text: building 250,000 json objects would cost the test more than the load.
    std::string nodes = R"([{"mesh": 0)";
    if (children && empty > 0) {
        nodes += R"(, "children": [)";
        for (size_t i = 0; i < empty; ++i) {
            nodes += i ? "," : "";
            nodes += std::to_string(2 + i);
        }
        nodes += "]";
    }
    nodes += R"(}, {"camera": 0, "translation": [0, 0, 5]})";
    std::string roots = "[0, 1";
    for (size_t i = 0; i < empty; ++i) {
        nodes += ",{}";
        if (!children) {
            roots += ",";
            roots += std::to_string(2 + i);
        }
    }
    nodes += "]";
    roots += "]";
    doc["nodes"] = "NODES";
    doc["scenes"] = {{{"nodes", "ROOTS"}}};
    std::string text = doc.dump();
    text.replace(text.find("\"NODES\""), 7, nodes);
    text.replace(text.find("\"ROOTS\""), 7, roots);
    return text;
}

double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_THREAD, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Peak resident memory (VmHWM) since the last reset, in bytes; reset_peak() restarts it
// (Linux: writing 5 to /proc/self/clear_refs). -1 when the kernel offers neither.
bool reset_peak() {
    std::ofstream f("/proc/self/clear_refs");
    f << "5";
    return bool(f.flush());
}
long long peak_bytes() {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
    return -1;
}
long long resident_bytes() {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
    return -1;
}

#ifdef DRT_SANITIZED
constexpr double kSlowdown = 6.0; // ASan and UBSan: time and memory budgets scaled
#else
constexpr double kSlowdown = 1.0;
#endif

TEST(GltfMotion, QuarterMillionEmptyNodesAndATwoKeyRotationCostLittle) {
    // Before, a rotation active during the shutter posed every node at every sample time
    // (keys x all nodes x 120 bytes): this scene exhausted 4 GiB in 12 s. Now only the rotating
    // node's triangle is posed. Budgets: CPU time of this thread against the same load without
    // the animation, and the growth of the peak resident size (the whole load: JSON,
    // tinygltf's 250,000 nodes, the scene).
    for (bool children : {false, true}) {
        SCOPED_TRACE(children ? "empty children of the rotating node" : "empty roots");
        // The still twin first, timed the same way: the build machines' speed drifts by a third
        // within an hour (a fixed budget of 1 s failed a CI run at 1.0009 s), the two loads a
        // second apart drift together.
        double still_seconds = 0.0;
        {
            const std::string still = spinning_scene(250000, children, false);
            const double t0 = cpu_seconds();
            const Scene twin = load_text(still);
            still_seconds = cpu_seconds() - t0;
            ASSERT_TRUE(twin.motions.empty());
        }
        const std::string text = spinning_scene(250000, children);
        const bool measured = reset_peak();
        const long long before = resident_bytes();
        const double t0 = cpu_seconds();
        const Scene s = load_text(text);
        const double seconds = cpu_seconds() - t0;
        const long long grown = peak_bytes() - before;
        std::printf("[ motion ] 250,000 empty nodes: %.2f s CPU (%.2f s still), peak +%lld MiB\n",
                    seconds, still_seconds, grown >> 20);
        // The regression took 12 s, 20 times the still load; the rotation costs at most half
        // as much again as reading the nodes, with a quarter of a second for the timer's noise.
        EXPECT_LT(seconds, 1.5 * still_seconds + 0.25 * kSlowdown);
        if (measured) {
            EXPECT_LT(grown, (512ll << 20) * (long long)kSlowdown);
        }
        ASSERT_EQ(s.motions.size(), 1u); // the triangle; the camera does not move
        ASSERT_EQ(s.triangles.size(), 1u);
        EXPECT_EQ(s.triangles[0].motion, 0u);
        EXPECT_EQ(s.camera.motion, drt::STATIC);
        // At the shutter's close the triangle has turned by 180 degrees about +Z: the relative
        // matrix maps (1, 0, 0) to (-1, 0, 0).
        const glm::vec4 p = s.motions[0].relative.back() * glm::vec4(1, 0, 0, 1);
        EXPECT_NEAR(p.x, -1.0f, 1e-5f);
        EXPECT_NEAR(p.y, 0.0f, 1e-5f);
        // 180 degrees in steps of at most MOTION_MAX_STEP_DEGREES (1): 256 intervals.
        EXPECT_EQ(s.motions[0].times.size(), 257u);
    }
}

TEST(GltfMotion, OnlyWhatCarriesSomethingGetsATrack) {
    // A moving empty parent with a mesh, a sphere, a light and an empty child; a static mesh
    // beside it. Tracks: the three children that carry something, in traversal order.
    Bytes b;
    const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0}, times = {0, 1};
    const std::vector<float> moves = {0, 0, 0, 2, 0, 0};
    b.add(pos);
    b.add(times);
    b.add(moves);
    json doc;
    doc["asset"] = {{"version", "2.0"}};
    doc["buffers"] = {b.buffer()};
    doc["bufferViews"] = b.views;
    doc["accessors"] = {
        {{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}},
        {{"bufferView", 2}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}}};
    doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}};
    doc["extensions"] = {{"KHR_lights_punctual", {{"lights", {{{"type", "point"}}}}}}};
    doc["cameras"] = {{{"type", "perspective"},
                       {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}},
                       {"extras", {{"drt", {{"shutterOpen", 0}, {"shutterClose", 1}}}}}}};
    doc["nodes"] = {{{"name", "mover"}, {"children", {1, 2, 3, 4}}},
                    {{"mesh", 0}},
                    {{"extras", {{"drt", {{"sphere", {{"radius", 1}}}}}}}},
                    {{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
                    json::object(),
                    {{"mesh", 0}, {"translation", {0, 5, 0}}},
                    {{"camera", 0}, {"translation", {0, 0, 9}}}};
    doc["animations"] = {
        {{"samplers", {{{"input", 1}, {"output", 2}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}}}};
    doc["scenes"] = {{{"nodes", {0, 5, 6}}}};
    const Scene s = load_doc(doc);
    ASSERT_EQ(s.motions.size(), 3u);
    ASSERT_EQ(s.triangles.size(), 2u);
    EXPECT_EQ(s.triangles[0].motion, 0u);
    EXPECT_EQ(s.triangles[1].motion, drt::STATIC); // the static mesh
    EXPECT_EQ(s.spheres.at(0).motion, 1u);
    EXPECT_EQ(s.punctual_lights.at(0).motion, 2u);
    EXPECT_EQ(s.camera.motion, drt::STATIC);
    // LINEAR translation by (2, 0, 0) over the shutter: two keys, the last a translation by 2.
    for (const drt::MotionTrack& t : s.motions) {
        ASSERT_EQ(t.times.size(), 2u);
        EXPECT_EQ(t.relative.back()[3], glm::vec4(2, 0, 0, 1));
    }
}

TEST(GltfMotion, MotionKeysBeyondTheGpuBufferAreRefusedBeforeAllocation) {
    // 600 moving meshes x 4000 key times = 2.4 million keys, over kMaxMotionKeys (2^21: 128 MiB
    // of 64-byte keys).
    const size_t keys = 4000, meshes = 600;
    Bytes b;
    std::vector<float> times, values;
    for (size_t k = 0; k < keys; ++k) {
        times.push_back(float(k) / float(keys - 1));
        values.insert(values.end(), {float(k), 0, 0});
    }
    const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    b.add(pos);
    b.add(times);
    b.add(values);
    json doc;
    doc["asset"] = {{"version", "2.0"}};
    doc["buffers"] = {b.buffer()};
    doc["bufferViews"] = b.views;
    doc["accessors"] = {
        {{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", keys}, {"type", "SCALAR"}},
        {{"bufferView", 2}, {"componentType", 5126}, {"count", keys}, {"type", "VEC3"}}};
    doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}};
    doc["cameras"] = {{{"type", "perspective"},
                       {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}},
                       {"extras", {{"drt", {{"shutterOpen", 0}, {"shutterClose", 1}}}}}}};
    json nodes = {{{"children", json::array()}}, {{"camera", 0}}};
    for (size_t i = 0; i < meshes; ++i) {
        nodes[0]["children"].push_back(2 + i);
        nodes.push_back({{"mesh", 0}});
    }
    doc["nodes"] = nodes;
    doc["animations"] = {
        {{"samplers", {{{"input", 1}, {"output", 2}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}}}};
    doc["scenes"] = {{{"nodes", {0, 1}}}};
    EXPECT_REFUSED(doc.dump(), "motion blur needs 2400000 keys (600 moving nodes x 4000 sample "
                               "times), over drt's limit of 2097152");
}

// ---- Work sized by what is used ----------------------------------------------------------------

TEST(GltfWork, PrimitivesSharingOneLargeAccessorDecodeItOnce) {
    // 2000 one-triangle primitives indexing one POSITION accessor of a million vertices (all
    // zeros, no bufferView): read once, 12 MB, not 2000 times (24 GB of reads before).
    Bytes b;
    const std::vector<uint16_t> idx = {0, 1, 2, 0};
    b.add(idx);
    json doc;
    doc["asset"] = {{"version", "2.0"}};
    doc["buffers"] = {b.buffer()};
    doc["bufferViews"] = b.views;
    doc["accessors"] = {
        {{"componentType", 5126}, {"count", 1000000}, {"type", "VEC3"}},
        {{"bufferView", 0}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}};
    json prims = json::array();
    for (int i = 0; i < 2000; ++i)
        prims.push_back({{"attributes", {{"POSITION", 0}}}, {"indices", 1}});
    doc["meshes"] = {{{"primitives", prims}}};
    doc["nodes"] = {{{"mesh", 0}}};
    const double t0 = cpu_seconds();
    const Scene s = load_doc(doc);
    const double seconds = cpu_seconds() - t0;
    EXPECT_EQ(s.triangles.size(), 2000u);
    EXPECT_LT(seconds, 1.0 * kSlowdown);
}

TEST(GltfWork, ChannelsSharingAnAccessorCountEachTimeTheyUseIt) {
    // 500 channels of one 10,000-key sampler: 5 million keys, each channel keeping its own copy,
    // over kMaxAnimationKeys (2^22).
    Bytes b;
    std::vector<float> times, values;
    for (int k = 0; k < 10000; ++k) {
        times.push_back(float(k));
        values.insert(values.end(), {float(k), 0, 0});
    }
    b.add(times);
    b.add(values);
    json doc;
    doc["asset"] = {{"version", "2.0"}};
    doc["buffers"] = {b.buffer()};
    doc["bufferViews"] = b.views;
    doc["accessors"] = {
        {{"bufferView", 0}, {"componentType", 5126}, {"count", 10000}, {"type", "SCALAR"}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 10000}, {"type", "VEC3"}}};
    json nodes = json::array(), channels = json::array();
    for (int i = 0; i < 500; ++i) {
        nodes.push_back(json::object());
        channels.push_back({{"sampler", 0}, {"target", {{"node", i}, {"path", "translation"}}}});
    }
    doc["nodes"] = nodes;
    doc["animations"] = {{{"samplers", {{{"input", 0}, {"output", 1}}}}, {"channels", channels}}};
    EXPECT_REFUSED(doc.dump(), "keys in all, over drt's limit of 4194304 (channels that share an "
                               "accessor count it again)");
}

TEST(GltfWork, BuffersTogetherHaveTheFileLimit) {
    // Three buffers of 400 MB (they may all name one file): refused from the JSON, before any
    // file is read.
    json doc = {{"asset", {{"version", "2.0"}}}, {"buffers", json::array()}};
    for (int i = 0; i < 3; ++i)
        doc["buffers"].push_back({{"byteLength", 400000000}, {"uri", "big.bin"}});
    EXPECT_REFUSED(doc.dump(), "buffers[2]: the buffers up to here hold 1200000000 bytes, over "
                               "drt's limit of 1024 MiB");
}

TEST(GltfWork, ImageFilesThatAreNotRegularFilesAreNotOpened) {
    // 1000 images naming a FIFO (which a read would block on) load at once: files.cpp refuses
    // what is not a regular file before opening it, and the one texture a material uses is
    // one warning, its material falling back to its factors.
    const fs::path dir = drt::test::temp_dir("images");
    fs::remove(dir / "texture.png");
    ASSERT_EQ(::mkfifo((dir / "texture.png").c_str(), 0600), 0);
    json doc = {{"asset", {{"version", "2.0"}}}, {"images", json::array()}};
    for (int i = 0; i < 1000; ++i)
        doc["images"].push_back({{"uri", "texture.png"}});
    doc["textures"] = {{{"source", 0}}};
    doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    const std::string path = (dir / "textured.gltf").string();
    std::ofstream(path) << doc.dump();
    const Scene s = drt::load_gltf(path);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0],
              "image \"texture.png\" cannot be read; its materials use their factors");
    EXPECT_FALSE(s.materials[1].base_color_texture.used());
}

TEST(GltfWork, ManyScenesCostTheirListsNotScenesTimesNodes) {
    // 50,000 scenes of one root each among 50,000 nodes: the duplicate check is per list.
    std::string text = R"({"asset": {"version": "2.0"}, "nodes": [{})";
    for (int i = 1; i < 50000; ++i)
        text += ",{}";
    text += R"(], "scenes": [{"nodes": [0]})";
    for (int i = 1; i < 50000; ++i) {
        text += R"(,{"nodes": [)";
        text += std::to_string(i);
        text += "]}";
    }
    text += "]}";
    const double t0 = cpu_seconds();
    EXPECT_EQ(refusal(text), "");
    EXPECT_LT(cpu_seconds() - t0, 1.0 * kSlowdown);
}

// ---- The command line --------------------------------------------------------------------------

TEST(GltfHardening, TheCommandLineRefusesHostileFilesInOneLine) {
    // build/drt as a user runs it: exit 1, not a signal; one line; no image left behind.
    const std::string dir = drt::test::temp_dir("cli_hostile").string();
    const std::vector<std::pair<std::string, std::string>> files = {
        {"deep.gltf",
         R"({"asset": {"version": "2.0"}, "extras": )" + nested("[", "]", 100000) + "}"},
        {"indices.gltf", with(base_doc(), "/meshes/0/primitives/0/indices", -1).dump()},
        {"aperture.gltf", with(base_doc(), "/cameras/0/extras/drt/apertureRadius", 1e39).dump()},
    };
    for (const auto& [name, text] : files) {
        SCOPED_TRACE(name);
        const std::string path = dir + "/" + name, out = dir + "/out.exr", err = dir + "/err.txt";
        std::ofstream(path) << text;
        fs::remove(out);
        const int status = std::system(
            (std::string(DRT_BINARY) + " render " + path + " --out " + out + " 2>" + err).c_str());
        ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal";
        EXPECT_EQ(WEXITSTATUS(status), 1);
        std::ifstream f(err);
        const std::string message((std::istreambuf_iterator<char>(f)),
                                  std::istreambuf_iterator<char>());
        EXPECT_EQ(message.rfind("drt: error: ", 0), 0u) << message;
        EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
        EXPECT_FALSE(fs::exists(out));
    }
}

// ---- Fuzzer reproducers ------------------------------------------------------------------------

TEST(GltfHardening, EveryFuzzerReproducerIsRefusedCleanly) {
    // Each input the fuzzers (tests/fuzz) crashed or hung drt with, and what drt says now.
    // docs/reliability.md tells what each one found.
    const std::map<std::string, std::string> expected = {
#include "../data/gltf/fuzz/expected.inc"
    };
    const fs::path dir = fs::path(DRT_TEST_DATA) / "gltf" / "fuzz";
    std::set<std::string> seen;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name == "expected.inc" || name == "README.md") continue;
        seen.insert(name);
        SCOPED_TRACE(name);
        auto it = expected.find(name);
        ASSERT_NE(it, expected.end()) << "a reproducer without an expected message in expected.inc";
        try {
            drt::load_gltf(entry.path().string());
            ADD_FAILURE() << "loaded";
        } catch (const drt::Error& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.find('\n'), std::string::npos);
            EXPECT_NE(what.find(it->second), std::string::npos) << what;
        }
    }
    for (const auto& [name, message] : expected)
        EXPECT_TRUE(seen.count(name)) << name << " is expected but missing";
    EXPECT_FALSE(expected.empty());
}

} // namespace
