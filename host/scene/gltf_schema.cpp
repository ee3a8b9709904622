// gltf_schema.cpp — the glTF 2.0 schema (specification/2.0/schema/*.schema.json, and those of
// the KHR extensions drt implements) and the spec's MUSTs that tinygltf does not check, applied
// to the JSON's own values before tinygltf converts them. tinygltf turns an absent index, -1,
// "x" and 4294967296 alike into -1 or a wrapped int, and a negative offset into its default, so
// only the JSON can tell them apart: every index is an integer inside its array, every offset,
// length and stride an integer in its range, alignment as "Data Alignment" asks, every number
// drt narrows fits a 32-bit float, cameras keep 0 < znear < zfar and aspectRatio > 0, and the
// files URIs name stay inside the scene's folder (files.cpp). Integers written as 1.0 or 1e2
// (the spec allows them; tinygltf drops them) are rewritten as integers. Ranges that the readers
// check with the object's name (materials.cpp, lights.cpp, cameras.cpp) stay there.
#include "scene/gltf_schema.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <map>

namespace drt::gltf {

// The extensions drt implements; a file may require only these.
const std::set<std::string> kImplementedExtensions = {
    "KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_transmission",
    "KHR_materials_ior", "KHR_texture_transform", "KHR_mesh_quantization",
    "KHR_draco_mesh_compression", "EXT_texture_webp", "EXT_meshopt_compression"};

int64_t integer_of(const json& v) {
    if (v.is_number_unsigned()) {
        uint64_t u = v.get<uint64_t>();
        return u > uint64_t(INT64_MAX) ? INT64_MAX : int64_t(u);
    }
    return v.get<int64_t>();
}

std::string describe(const json& v) {
    if (v.is_object()) return "an object";
    if (v.is_array()) return "an array";
    std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
}

std::string Schema::at(const std::string& place, const char* key) {
    return place.empty() ? std::string(key) : place + "." + key;
}

std::string Schema::at(const std::string& place, size_t i) {
    return place + "[" + str(i) + "]";
}

json* Schema::member(json& o, const char* key) {
    auto it = o.find(key);
    return it == o.end() ? nullptr : &*it;
}

size_t Schema::count(const char* array) const {
    auto it = doc_.find(array);
    return it != doc_.end() && it->is_array() ? it->size() : 0;
}

json* Schema::object(json& o, const char* key, const std::string& place, bool required) {
    json* v = member(o, key);
    if (!v) {
        if (required) fail(at(place, key) + " is missing");
        return nullptr;
    }
    if (!v->is_object()) fail(at(place, key) + ": " + describe(*v) + " is not an object");
    return v;
}

json* Schema::array(json& o, const char* key, const std::string& place, bool required) {
    json* v = member(o, key);
    if (!v) {
        if (required) fail(at(place, key) + " is missing");
        return nullptr;
    }
    if (!v->is_array()) fail(at(place, key) + ": " + describe(*v) + " is not an array");
    return v;
}

std::vector<std::pair<json*, std::string>>
Schema::objects(json& o, const char* key, const std::string& place, bool required) {
    std::vector<std::pair<json*, std::string>> out;
    json* a = array(o, key, place, required);
    if (!a) return out;
    for (size_t i = 0; i < a->size(); ++i) {
        const std::string p = at(at(place, key), i);
        if (!(*a)[i].is_object()) fail(p + ": " + describe((*a)[i]) + " is not an object");
        out.emplace_back(&(*a)[i], p);
    }
    return out;
}

int64_t Schema::integer_value(json& v, const std::string& place) {
    if (v.is_number_integer()) return integer_of(v);
    if (v.is_number_float()) {
        // The spec ("JSON Encoding") allows integers written as 100.0 or 1e2; tinygltf reads
        // them as absent, so they are rewritten as the integers they are.
        const double d = v.get<double>();
        if (d == std::floor(d) && std::abs(d) <= 9007199254740992.0) {
            v = d < 0 ? json(int64_t(d)) : json(uint64_t(d));
            report_.changed = true;
            return int64_t(d);
        }
    }
    fail(place + ": " + describe(v) + " is not an integer");
}

std::optional<int64_t> Schema::integer(json& o, const char* key, const std::string& place,
                                       bool required, int64_t lo, int64_t hi) {
    json* v = member(o, key);
    if (!v) {
        if (required) fail(at(place, key) + " is missing");
        return std::nullopt;
    }
    const int64_t i = integer_value(*v, at(place, key));
    if (i < lo || i > hi) {
        const std::string range = hi == INT64_MAX
                                      ? ">= " + std::to_string(lo)
                                      : std::to_string(lo) + " to " + std::to_string(hi);
        fail(at(place, key) + ": " + describe(*v) + " is out of range (" + range + ")");
    }
    return i;
}

void Schema::index_value(json& v, const std::string& place, const char* target, size_t n) {
    const int64_t i = integer_value(v, place);
    if (i < 0 || uint64_t(i) >= n)
        fail(place + ": " + describe(v) + " is not an index into " + target +
             (n == 0 ? std::string(" (there are none)") : " (0 to " + str(n - 1) + ")"));
}

std::optional<size_t> Schema::index(json& o, const char* key, const std::string& place,
                                    const char* target, size_t n, bool required) {
    json* v = member(o, key);
    if (!v) {
        if (required) fail(at(place, key) + " is missing");
        return std::nullopt;
    }
    index_value(*v, at(place, key), target, n);
    return size_t(integer_of(*v));
}

void Schema::indices(json& o, const char* key, const std::string& place, const char* target,
                     size_t n, bool required) {
    json* a = array(o, key, place, required);
    if (!a) return;
    for (size_t i = 0; i < a->size(); ++i)
        index_value((*a)[i], at(at(place, key), i), target, n);
}

double Schema::number_value(json& v, const std::string& place, const Range& r) {
    if (!v.is_number()) fail(place + ": " + describe(v) + " is not a number");
    const double d = v.get<double>();
    // Everything drt reads is narrowed to a 32-bit float; a larger value would become infinite.
    if (!(std::abs(d) <= double(FLT_MAX)))
        fail(place + ": " + describe(v) + " does not fit a 32-bit float (drt's limit is " +
             "magnitude 3.40282e+38)");
    const bool below = r.lo_open ? !(d > r.lo) : !(d >= r.lo);
    const bool above = r.hi_open ? !(d < r.hi) : !(d <= r.hi);
    if (below || above) fail(place + ": " + describe(v) + " is out of range (" + r.text() + ")");
    // tinygltf keeps numbers inside extras and extensions as an int when they are written as
    // integers, and casts them to 32 bits: a larger integer is rewritten as the double it is.
    if (v.is_number_integer() && (integer_of(v) > INT32_MAX || integer_of(v) < INT32_MIN)) {
        v = json(d);
        report_.changed = true;
    }
    return d;
}

std::optional<double> Schema::number(json& o, const char* key, const std::string& place,
                                     bool required, const Range& r) {
    json* v = member(o, key);
    if (!v) {
        if (required) fail(at(place, key) + " is missing");
        return std::nullopt;
    }
    return number_value(*v, at(place, key), r);
}

void Schema::numbers(json& o, const char* key, const std::string& place, size_t lo_count,
                     size_t hi_count, const Range& r) {
    json* a = array(o, key, place, false);
    if (!a) return;
    if (a->size() < lo_count || a->size() > hi_count)
        fail(at(place, key) + ": " + str(a->size()) + " values, not " +
             (lo_count == hi_count ? str(lo_count) : str(lo_count) + " to " + str(hi_count)));
    for (size_t i = 0; i < a->size(); ++i)
        number_value((*a)[i], at(at(place, key), i), r);
}

void Schema::boolean(json& o, const char* key, const std::string& place) {
    json* v = member(o, key);
    if (v && !v->is_boolean()) fail(at(place, key) + ": " + describe(*v) + " is not a boolean");
}

std::optional<std::string> Schema::string(json& o, const char* key, const std::string& place,
                                          bool required) {
    json* v = member(o, key);
    if (!v) {
        if (required) fail(at(place, key) + " is missing");
        return std::nullopt;
    }
    if (!v->is_string()) fail(at(place, key) + ": " + describe(*v) + " is not a string");
    return v->get<std::string>();
}

void Schema::common(json& o, const std::string& place, bool named) {
    if (named) string(o, "name", place, false);
    json* ext = object(o, "extensions", place, false);
    if (!ext) return;
    // extension.schema.json: every extension's value is an object (tinygltf skips others,
    // silently, so an implemented extension would vanish).
    for (auto& [name, value] : ext->items())
        if (!value.is_object())
            fail(at(place, "extensions") + "." + name + ": " + describe(value) +
                 " is not an object");
}

std::string Range::text() const {
    auto num = [](double v) {
        char b[32];
        std::snprintf(b, sizeof b, "%.9g", v);
        return std::string(b);
    };
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi)
        return std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
    if (has_lo) return std::string(lo_open ? "> " : ">= ") + num(lo);
    if (has_hi) return std::string(hi_open ? "< " : "<= ") + num(hi);
    return "any";
}

// ---- The document ------------------------------------------------------------------------------

void Schema::run() {
    if (!doc_.is_object()) fail("not glTF: the top level is not a JSON object");
    asset();
    json* required = array(doc_, "extensionsRequired", "", false);
    json* used = array(doc_, "extensionsUsed", "", false);
    for (json* list : {used, required}) {
        if (!list) continue;
        const char* key = list == used ? "extensionsUsed" : "extensionsRequired";
        for (size_t i = 0; i < list->size(); ++i)
            if (!(*list)[i].is_string())
                fail(at(std::string(key), i) + ": " + describe((*list)[i]) + " is not a string");
    }
    if (required) {
        for (const auto& e : *required)
            if (!kImplementedExtensions.count(e.get<std::string>()))
                fail("the file requires extension " + e.get<std::string>() +
                     ", which drt does not implement");
    }
    for (const char* a :
         {"accessors", "animations", "buffers", "bufferViews", "cameras", "images", "materials",
          "meshes", "nodes", "samplers", "scenes", "skins", "textures"})
        objects(doc_, a, "", false); // each an array of objects
    common(doc_, "", false);
    lights_ = 0;
    if (json* ext = member(doc_, "extensions"))
        if (json* l = member(*ext, "KHR_lights_punctual"))
            if (json* list = array(*l, "lights", "extensions.KHR_lights_punctual", true))
                lights_ = list->size();
    index(doc_, "scene", "", "scenes", count("scenes"), false);

    buffers();
    buffer_views();
    meshopt();
    accessors();
    animations();
    cameras();
    images_samplers_textures();
    materials();
    meshes();
    nodes();
    scenes_and_skins();
    lights();
    model_size();
}

void Schema::asset() {
    json* asset = member(doc_, "asset");
    if (!asset || !asset->is_object()) fail("not glTF: no \"asset\" object");
    json* version = member(*asset, "version");
    if (!version || !version->is_string()) fail("asset.version is missing");
    const std::string v = version->get<std::string>();
    size_t dot = v.find('.');
    auto digits = [](const std::string& s) {
        return !s.empty() &&
               std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (dot == std::string::npos || !digits(v.substr(0, dot)) || !digits(v.substr(dot + 1)))
        fail("asset.version \"" + v + "\" is not MAJOR.MINOR");
    if (v.substr(0, dot) != "2") fail("glTF version " + v + " is not supported (drt reads 2.x)");
    string(*asset, "minVersion", "asset", false);
    common(*asset, "asset", false);
}

namespace {

// "node 'lamp'" for a message whose place starts with nodes[3] and whose node has a name.
std::string named(const json& doc, const std::string& message) {
    static const std::map<std::string, std::string> kinds = {
        {"accessors", "accessor"},     {"animations", "animation"}, {"buffers", "buffer"},
        {"bufferViews", "bufferView"}, {"cameras", "camera"},       {"images", "image"},
        {"materials", "material"},     {"meshes", "mesh"},          {"nodes", "node"},
        {"samplers", "sampler"},       {"scenes", "scene"},         {"skins", "skin"},
        {"textures", "texture"}};
    const size_t open = message.find('['), close = message.find(']');
    if (open == std::string::npos || close == std::string::npos || close < open) return "";
    auto kind = kinds.find(message.substr(0, open));
    if (kind == kinds.end()) return "";
    const std::string digits = message.substr(open + 1, close - open - 1);
    if (digits.empty() || digits.size() > 9 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return "";
    auto list = doc.find(kind->first);
    const size_t i = std::stoul(digits);
    if (list == doc.end() || !list->is_array() || i >= list->size()) return "";
    const json& o = (*list)[i];
    auto name = o.is_object() ? o.find("name") : o.end();
    if (!o.is_object() || name == o.end() || !name->is_string() || name->get<std::string>().empty())
        return "";
    return kind->second + " '" + name->get<std::string>() + "'";
}

} // namespace

SchemaReport check_schema(json& doc) {
    SchemaReport report;
    try {
        Schema(doc, report).run();
    } catch (const Error& e) {
        // The place, then the object's name when it has one: "nodes[0].mesh (node 'lamp'): ..."
        std::string message = e.what();
        const std::string name = named(doc, message);
        const size_t colon = message.find(": ");
        if (name.empty() || colon == std::string::npos) throw;
        fail(message.substr(0, colon) + " (" + name + ")" + message.substr(colon));
    }
    return report;
}

} // namespace drt::gltf
