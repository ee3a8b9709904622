// gltf_schema.h — the checks on a glTF document's own JSON values (gltf_schema.cpp: the
// helpers and the document's top level; gltf_schema_objects.cpp: each kind of object). Every
// refusal is one line naming the place (meshes[3].primitives[0].indices), the value and what
// it should be. Internal to host/scene.
#pragma once

#include "scene/gltf_internal.h"

#include <nlohmann/json.hpp>

#include <limits>
#include <optional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace drt::gltf {

using json = nlohmann::json;

// The extensions drt implements; a file may require only these.
extern const std::set<std::string> kImplementedExtensions;

struct SchemaReport {
    // The JSON was rewritten (integers written as 1.0, large integers in extension values,
    // accessors of unknown type) and must be serialised again for tinygltf.
    bool changed = false;
    // Accessors whose type no glTF version defines (a validator warning): rewritten as SCALAR
    // for tinygltf, remembered, and any use of one is an Error.
    std::set<int> unknown_type_accessors;
    // The relative paths (percent-decoded) that buffers and images name.
    std::vector<std::string> buffer_files, image_files;
    // The index accessors of Draco-compressed primitives, by (mesh, primitive): taken out of
    // the primitive for tinygltf, which wants every index accessor backed by a bufferView (a
    // Draco one has none until decode_draco gives it one); decode_draco puts them back.
    std::map<std::pair<size_t, size_t>, int> draco_indices;
    // EXT_meshopt_compression's placeholder buffers (no data, only a byteLength), by index:
    // given one byte of data for tinygltf, which wants every buffer of a .gltf to have a URI;
    // decode_meshopt makes them their real length and fills them.
    std::map<size_t, uint64_t> meshopt_placeholders;
};

// Checks the document and rewrites what must be rewritten for tinygltf (see SchemaReport).
SchemaReport check_schema(json& doc);

// A value's short description for a message: the number or string as JSON, else its kind.
std::string describe(const json& v);
// An integer JSON value, saturated to int64 (2^63 and above read as INT64_MAX).
int64_t integer_of(const json& v);

// An interval of allowed numbers; the bounds are inclusive unless open.
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false;
    bool hi_open = false;
    std::string text() const;
};
inline constexpr Range kAny{};
inline constexpr Range kNonNegative{0.0};
inline constexpr Range kPositive{0.0, std::numeric_limits<double>::infinity(), true};

class Schema {
  public:
    Schema(json& doc, SchemaReport& report) : doc_(doc), report_(report) {}
    void run();

  private:
    json& doc_;
    SchemaReport& report_;
    size_t lights_ = 0; // KHR_lights_punctual lights

    static std::string at(const std::string& place, const char* key);
    static std::string at(const std::string& place, size_t i);
    static json* member(json& o, const char* key);
    size_t count(const char* array) const; // elements of a top-level array, 0 when absent

    // Each returns nullptr / nullopt when the member is absent and not required; a member of
    // the wrong type or out of range is an Error.
    json* object(json& o, const char* key, const std::string& place, bool required);
    json* array(json& o, const char* key, const std::string& place, bool required);
    std::vector<std::pair<json*, std::string>> objects(json& o, const char* key,
                                                       const std::string& place, bool required);
    int64_t integer_value(json& v, const std::string& place);
    std::optional<int64_t> integer(json& o, const char* key, const std::string& place,
                                   bool required, int64_t lo, int64_t hi);
    void index_value(json& v, const std::string& place, const char* target, size_t n);
    std::optional<size_t> index(json& o, const char* key, const std::string& place,
                                const char* target, size_t n, bool required);
    void indices(json& o, const char* key, const std::string& place, const char* target, size_t n,
                 bool required);
    double number_value(json& v, const std::string& place, const Range& r);
    std::optional<double> number(json& o, const char* key, const std::string& place, bool required,
                                 const Range& r = kAny);
    void numbers(json& o, const char* key, const std::string& place, size_t lo_count,
                 size_t hi_count, const Range& r = kAny);
    void boolean(json& o, const char* key, const std::string& place);
    std::optional<std::string> string(json& o, const char* key, const std::string& place,
                                      bool required);
    // name (for children of the root) and extensions, whose values must be objects.
    void common(json& o, const std::string& place, bool named = true);
    void texture_info(json& o, const char* key, const std::string& place);
    // Checks o's "uri" (files.cpp) and records the file it names, if it is not a data URI.
    void uri(json& o, const std::string& place, std::vector<std::string>& files);

    // gltf_schema.cpp
    void asset();
    // gltf_schema_objects.cpp, in the order run() calls them
    void buffers();
    void buffer_views();
    void accessors();
    void animations();
    void cameras();
    void images_samplers_textures();
    void materials();
    void meshes();
    void meshopt();
    void draco(json& primitive, const json& attributes, const std::string& place, size_t mesh,
               size_t primitive_index);
    void nodes();
    void node_extras(json& node, const std::string& place);
    // extras.drt of an object: nullptr when absent, Error when not an object.
    json* drt_extras(json& o, const std::string& place);
    // The lens and shutter of extras.drt, on a camera or on its node (docs/conventions.md,
    // "Camera").
    void lens(json& o, const std::string& place);
    void scenes_and_skins();
    void lights();
    void model_size();
};

} // namespace drt::gltf
