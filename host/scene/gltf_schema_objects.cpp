// gltf_schema_objects.cpp — the schema of each kind of glTF object (accessor.schema.json,
// node.schema.json, ...; KHR_lights_punctual's light.schema.json; drt's own extras from
// docs/conventions.md), checked on the JSON by the helpers of gltf_schema.cpp, and the estimate
// of tinygltf's model size against limits::kMaxModelBytes.
#include "scene/gltf_schema.h"

#include <numbers>

namespace drt::gltf {

namespace {

const std::set<std::string> kAccessorTypes = {"SCALAR", "VEC2", "VEC3", "VEC4",
                                              "MAT2",   "MAT3", "MAT4"};

uint64_t unsigned_member(const json& o, const char* key) {
    auto it = o.find(key);
    return it != o.end() && it->is_number_unsigned() ? it->get<uint64_t>() : 0;
}

size_t size_of_member(const json& o, const char* key) {
    auto it = o.find(key);
    return it != o.end() ? it->size() : 0;
}

} // namespace

void Schema::uri(json& o, const std::string& place, std::vector<std::string>& files) {
    const std::string u = o["uri"].get<std::string>();
    if (u.rfind("data:", 0) != 0) files.push_back(check_uri(u, at(place, "uri")));
}

void Schema::texture_info(json& o, const char* key, const std::string& place) {
    json* t = object(o, key, place, false);
    if (!t) return;
    const std::string p = at(place, key);
    common(*t, p, false);
    index(*t, "index", p, "textures", count("textures"), true);
    integer(*t, "texCoord", p, false, 0, INT32_MAX);
}

void Schema::buffers() {
    uint64_t total = 0;
    for (auto& [b, p] : objects(doc_, "buffers", "", false)) {
        common(*b, p);
        total += uint64_t(*integer(*b, "byteLength", p, true, 1, INT64_MAX));
        if (total > limits::kMaxBuffersBytes)
            fail(p + ": the buffers up to here hold " + str(total) + " bytes, over drt's limit " +
                 "of " + str(limits::kMaxBuffersBytes >> 20) + " MiB for all buffers together");
        if (string(*b, "uri", p, false)) uri(*b, p, report_.buffer_files);
    }
}

void Schema::buffer_views() {
    for (auto& [v, p] : objects(doc_, "bufferViews", "", false)) {
        common(*v, p);
        index(*v, "buffer", p, "buffers", count("buffers"), true);
        integer(*v, "byteOffset", p, false, 0, INT64_MAX);
        integer(*v, "byteLength", p, true, 1, INT64_MAX);
        // A byteStride of 0 is not "absent": tinygltf reads both as 0 (tightly packed).
        std::optional<int64_t> stride = integer(*v, "byteStride", p, false, 4, 252);
        if (stride && *stride % 4 != 0)
            fail(at(p, "byteStride") + ": " + std::to_string(*stride) + " is not a multiple of 4");
        integer(*v, "target", p, false, INT32_MIN, INT32_MAX);
        // Inside its buffer (whose data tinygltf makes exactly byteLength long): tinygltf itself
        // takes image data from a view without this check.
        const size_t b = size_t(integer_of((*v)["buffer"]));
        const json& buffer = doc_["buffers"][b];
        const uint64_t size = unsigned_member(buffer, "byteLength");
        const uint64_t offset = unsigned_member(*v, "byteOffset"),
                       length = unsigned_member(*v, "byteLength");
        if (offset > size || length > size - offset)
            fail(p + ": bytes " + str(offset) + " + " + str(length) + " run past the end of " +
                 "buffers[" + str(b) + "] (" + str(size) + " bytes)");
    }
}

// EXT_meshopt_compression on bufferViews: each compressed view's source range and layout, with
// the rules the extension says must hold; then its placeholder buffers (see SchemaReport).
void Schema::meshopt() {
    const char* kExt = "EXT_meshopt_compression";
    const size_t nb = count("buffers");
    for (auto& [v, p] : objects(doc_, "bufferViews", "", false)) {
        json* ext = member(*v, "extensions");
        json* c = ext ? member(*ext, kExt) : nullptr;
        if (!c) continue;
        const std::string q = at(at(p, "extensions"), kExt);
        if (!c->is_object()) fail(q + ": " + describe(*c) + " is not an object");
        const size_t b = *index(*c, "buffer", q, "buffers", nb, true);
        const int64_t offset = integer(*c, "byteOffset", q, false, 0, INT64_MAX).value_or(0);
        const int64_t length = *integer(*c, "byteLength", q, true, 1, INT64_MAX);
        const int64_t stride = *integer(*c, "byteStride", q, true, 1, 256);
        const int64_t n = *integer(*c, "count", q, true, 1, INT64_MAX);
        const std::string mode = *string(*c, "mode", q, true);
        const std::string filter = string(*c, "filter", q, false).value_or("NONE");
        const uint64_t size = unsigned_member(doc_["buffers"][b], "byteLength");
        if (uint64_t(offset) > size || uint64_t(length) > size - uint64_t(offset))
            fail(q + ": bytes " + str(uint64_t(offset)) + " + " + str(uint64_t(length)) +
                 " run past the end of buffers[" + str(b) + "] (" + str(size) + " bytes)");
        if (member(*v, "byteStride") && integer_of((*v)["byteStride"]) != stride)
            fail(q + ".byteStride: " + std::to_string(stride) + " is not the view's byteStride");
        if (uint64_t(n) > UINT64_MAX / uint64_t(stride) ||
            unsigned_member(*v, "byteLength") != uint64_t(n) * uint64_t(stride))
            fail(q + ": count x byteStride is not the view's byteLength");
        const bool indices = mode == "TRIANGLES" || mode == "INDICES";
        if (mode != "ATTRIBUTES" && !indices)
            fail(q + ".mode: \"" + mode + "\" is not ATTRIBUTES, TRIANGLES or INDICES");
        if (mode == "ATTRIBUTES" && stride % 4 != 0)
            fail(q + ".byteStride: " + std::to_string(stride) + " is not a multiple of 4");
        if (mode == "TRIANGLES" && n % 3 != 0) fail(q + ".count: not whole triangles");
        if (indices && stride != 2 && stride != 4)
            fail(q + ".byteStride: indices are 2 or 4 bytes, not " + std::to_string(stride));
        if (filter != "NONE" && filter != "OCTAHEDRAL" && filter != "QUATERNION" &&
            filter != "EXPONENTIAL")
            fail(q + ".filter: \"" + filter + "\" is not NONE, OCTAHEDRAL, QUATERNION or " +
                 "EXPONENTIAL");
        const bool fits = filter == "NONE" ||
                          (!indices && ((filter == "OCTAHEDRAL" && (stride == 4 || stride == 8)) ||
                                        (filter == "QUATERNION" && stride == 8) ||
                                        (filter == "EXPONENTIAL" && stride % 4 == 0)));
        if (!fits)
            fail(q + ".filter: \"" + filter + "\" does not apply to mode " + mode +
                 " with byteStride " + std::to_string(stride));
    }
    size_t b = 0;
    for (auto& [buffer, p] : objects(doc_, "buffers", "", false)) {
        json* ext = member(*buffer, "extensions");
        json* c = ext ? member(*ext, kExt) : nullptr;
        if (c && !member(*buffer, "uri")) {
            report_.meshopt_placeholders[b] = unsigned_member(*buffer, "byteLength");
            (*buffer)["uri"] = "data:application/octet-stream;base64,AA==";
            (*buffer)["byteLength"] = 1;
            report_.changed = true;
        }
        ++b;
    }
}

void Schema::accessors() {
    const json* views = member(doc_, "bufferViews"); // an array of objects, buffer_views()
    const size_t nv = count("bufferViews");
    const auto list = objects(doc_, "accessors", "", false);
    for (size_t i = 0; i < list.size(); ++i) {
        json& a = *list[i].first;
        const std::string& p = list[i].second;
        common(a, p);
        std::optional<size_t> view = index(a, "bufferView", p, "bufferViews", nv, false);
        std::optional<int64_t> offset = integer(a, "byteOffset", p, false, 0, INT64_MAX);
        if (offset && !view) fail(p + ": byteOffset without bufferView");
        const int64_t type = *integer(a, "componentType", p, true, INT32_MIN, INT32_MAX);
        const size_t size = component_size(int(type)); // within int32 (checked above)
        if (size == 0)
            fail(at(p, "componentType") + ": " + std::to_string(type) +
                 " is not a glTF 2.0 component type (5120, 5121, 5122, 5123, 5125, 5126)");
        boolean(a, "normalized", p);
        integer(a, "count", p, true, 1, INT64_MAX);
        const std::string t = *string(a, "type", p, true);
        if (!kAccessorTypes.count(t)) {
            // An accessor of unknown type (a validator warning) would make tinygltf refuse the
            // whole file: it becomes SCALAR for tinygltf and drt refuses any use of it.
            a["type"] = "SCALAR";
            report_.unknown_type_accessors.insert(int(i));
            report_.changed = true;
        }
        numbers(a, "max", p, 1, 16);
        numbers(a, "min", p, 1, 16);
        // "Data Alignment": the offset into the view and into the buffer are multiples of the
        // component size.
        if (view) {
            const uint64_t in_view = uint64_t(offset.value_or(0));
            const uint64_t in_buffer = unsigned_member((*views)[*view], "byteOffset") + in_view;
            if (in_view % size != 0)
                fail(at(p, "byteOffset") + ": " + str(in_view) +
                     " is not a multiple of the component size " + str(size));
            if (in_buffer % size != 0)
                fail(p + ": its offset into the buffer, " + str(in_buffer) + " (bufferViews[" +
                     str(*view) + "].byteOffset + byteOffset), is not a multiple of the " +
                     "component size " + str(size));
        }
        json* sparse = object(a, "sparse", p, false);
        if (!sparse) continue;
        const std::string s = at(p, "sparse");
        common(*sparse, s, false);
        // tinygltf keeps the sparse count and offsets as 32-bit ints.
        integer(*sparse, "count", s, true, 1, INT32_MAX);
        json* ind = object(*sparse, "indices", s, true);
        const std::string si = at(s, "indices");
        common(*ind, si, false);
        index(*ind, "bufferView", si, "bufferViews", nv, true);
        integer(*ind, "byteOffset", si, false, 0, INT32_MAX);
        const int64_t it = *integer(*ind, "componentType", si, true, INT32_MIN, INT32_MAX);
        if (it != kUByte && it != kUShort && it != kUInt)
            fail(at(si, "componentType") + ": " + std::to_string(it) +
                 " is not an unsigned byte, short or int (5121, 5123, 5125)");
        json* val = object(*sparse, "values", s, true);
        const std::string sv = at(s, "values");
        common(*val, sv, false);
        index(*val, "bufferView", sv, "bufferViews", nv, true);
        integer(*val, "byteOffset", sv, false, 0, INT32_MAX);
    }
}

void Schema::animations() {
    for (auto& [an, p] : objects(doc_, "animations", "", false)) {
        common(*an, p);
        const auto samplers = objects(*an, "samplers", p, true);
        for (auto& [s, sp] : samplers) {
            common(*s, sp, false);
            index(*s, "input", sp, "accessors", count("accessors"), true);
            index(*s, "output", sp, "accessors", count("accessors"), true);
            string(*s, "interpolation", sp, false);
        }
        for (auto& [c, cp] : objects(*an, "channels", p, true)) {
            common(*c, cp, false);
            index(*c, "sampler", cp, "the animation's samplers", samplers.size(), true);
            json* target = object(*c, "target", cp, true);
            const std::string tp = at(cp, "target");
            common(*target, tp, false);
            index(*target, "node", tp, "nodes", count("nodes"), false);
            string(*target, "path", tp, true);
        }
    }
}

void Schema::cameras() {
    for (auto& [c, p] : objects(doc_, "cameras", "", false)) {
        common(*c, p);
        const std::string type = *string(*c, "type", p, true);
        json* persp = object(*c, "perspective", p, false);
        json* ortho = object(*c, "orthographic", p, false);
        if (persp && ortho) fail(p + ": both perspective and orthographic are given");
        if (type == "perspective") {
            if (!persp) fail(at(p, "perspective") + " is missing");
            const std::string q = at(p, "perspective");
            common(*persp, q, false);
            number(*persp, "yfov", q, true, kPositive);
            number(*persp, "aspectRatio", q, false, kPositive);
            const double znear = *number(*persp, "znear", q, true, kPositive);
            std::optional<double> zfar = number(*persp, "zfar", q, false, kPositive);
            if (zfar && !(*zfar > znear))
                fail(at(q, "zfar") + ": " + describe((*persp)["zfar"]) +
                     " is not greater than znear " + describe((*persp)["znear"]));
        } else if (type == "orthographic") {
            if (!ortho) fail(at(p, "orthographic") + " is missing");
            const std::string q = at(p, "orthographic");
            common(*ortho, q, false);
            for (const char* mag : {"xmag", "ymag"})
                if (*number(*ortho, mag, q, true) == 0.0) fail(at(q, mag) + ": must not be 0");
            const double znear = *number(*ortho, "znear", q, true, kNonNegative);
            const double zfar = *number(*ortho, "zfar", q, true, kPositive);
            if (!(zfar > znear))
                fail(at(q, "zfar") + ": " + describe((*ortho)["zfar"]) +
                     " is not greater than znear " + describe((*ortho)["znear"]));
        } else {
            fail(at(p, "type") + ": \"" + type + "\" is neither perspective nor orthographic");
        }
        lens(*c, p);
    }
}

void Schema::images_samplers_textures() {
    for (auto& [im, p] : objects(doc_, "images", "", false)) {
        common(*im, p);
        if (string(*im, "uri", p, false)) {
            uri(*im, p, report_.image_files);
            // tinygltf decodes the data URIs of the types it knows only; a WebP's base64 is
            // handed to it as plain bytes (decode_image tells WebP by its magic).
            const std::string webp = "data:image/webp;base64,";
            std::string& u = (*im)["uri"].get_ref<std::string&>();
            if (u.rfind(webp, 0) == 0) {
                u = "data:application/octet-stream;base64," + u.substr(webp.size());
                report_.changed = true;
            }
        }
        string(*im, "mimeType", p, false);
        index(*im, "bufferView", p, "bufferViews", count("bufferViews"), false);
    }
    for (auto& [s, p] : objects(doc_, "samplers", "", false)) {
        common(*s, p);
        for (const char* k : {"magFilter", "minFilter", "wrapS", "wrapT"})
            integer(*s, k, p, false, INT32_MIN, INT32_MAX);
    }
    for (auto& [t, p] : objects(doc_, "textures", "", false)) {
        common(*t, p);
        index(*t, "sampler", p, "samplers", count("samplers"), false);
        index(*t, "source", p, "images", count("images"), false);
        // EXT_texture_webp: a WebP image to use in place of (or without) the core source.
        if (json* ext = member(*t, "extensions"))
            if (json* webp = member(*ext, "EXT_texture_webp")) {
                const std::string q = at(at(p, "extensions"), "EXT_texture_webp");
                if (!webp->is_object()) fail(q + ": " + describe(*webp) + " is not an object");
                index(*webp, "source", q, "images", count("images"), true);
            }
    }
}

void Schema::materials() {
    for (auto& [m, p] : objects(doc_, "materials", "", false)) {
        common(*m, p);
        if (json* pbr = object(*m, "pbrMetallicRoughness", p, false)) {
            const std::string q = at(p, "pbrMetallicRoughness");
            common(*pbr, q, false);
            numbers(*pbr, "baseColorFactor", q, 4, 4);
            number(*pbr, "metallicFactor", q, false);
            number(*pbr, "roughnessFactor", q, false);
            texture_info(*pbr, "baseColorTexture", q);
            texture_info(*pbr, "metallicRoughnessTexture", q);
        }
        texture_info(*m, "normalTexture", p);
        if (json* t = member(*m, "normalTexture"))
            number(*t, "scale", at(p, "normalTexture"), false);
        texture_info(*m, "occlusionTexture", p);
        if (json* t = member(*m, "occlusionTexture"))
            number(*t, "strength", at(p, "occlusionTexture"), false);
        texture_info(*m, "emissiveTexture", p);
        numbers(*m, "emissiveFactor", p, 3, 3);
        string(*m, "alphaMode", p, false);
        number(*m, "alphaCutoff", p, false, kNonNegative);
        boolean(*m, "doubleSided", p);
        json* ext = member(*m, "extensions");
        if (!ext) continue;
        const std::string e = at(p, "extensions");
        if (json* s = member(*ext, "KHR_materials_emissive_strength"))
            number(*s, "emissiveStrength", at(e, "KHR_materials_emissive_strength"), false);
        if (json* t = member(*ext, "KHR_materials_transmission")) {
            number(*t, "transmissionFactor", at(e, "KHR_materials_transmission"), false);
            texture_info(*t, "transmissionTexture", at(e, "KHR_materials_transmission"));
        }
        if (json* i = member(*ext, "KHR_materials_ior"))
            number(*i, "ior", at(e, "KHR_materials_ior"), false);
    }
}

void Schema::meshes() {
    const json* accessors = member(doc_, "accessors"); // an array of objects, accessors()
    const size_t na = count("accessors");
    size_t mesh = 0;
    for (auto& [m, p] : objects(doc_, "meshes", "", false)) {
        common(*m, p);
        numbers(*m, "weights", p, 0, SIZE_MAX);
        size_t primitive = 0;
        for (auto& [pr, q] : objects(*m, "primitives", p, true)) {
            common(*pr, q, false);
            json* attributes = object(*pr, "attributes", q, true);
            for (auto& [name, v] : attributes->items()) {
                const std::string a = at(q, "attributes") + "." + name;
                index_value(v, a, "accessors", na);
                // "Data Alignment": vertex attributes start on 4-byte boundaries in their view.
                const json& acc = (*accessors)[size_t(integer_of(v))];
                const uint64_t offset = unsigned_member(acc, "byteOffset");
                if (offset % 4 != 0)
                    fail(a + ": accessors[" + str(size_t(integer_of(v))) + "].byteOffset " +
                         str(offset) + " is not a multiple of 4 (vertex attributes are " +
                         "4-byte aligned)");
            }
            index(*pr, "indices", q, "accessors", na, false);
            index(*pr, "material", q, "materials", count("materials"), false);
            integer(*pr, "mode", q, false, 0, 6);
            for (auto& [t, tq] : objects(*pr, "targets", q, false))
                for (auto& [name, v] : t->items())
                    index_value(v, tq + "." + name, "accessors", na);
            draco(*pr, *attributes, q, mesh, primitive);
            ++primitive;
        }
        ++mesh;
    }
}

// KHR_draco_mesh_compression on a primitive: its bufferView, and its attributes, each the id
// of a Draco attribute and one of the primitive's. Its indices wait in the report (see
// SchemaReport::draco_indices) while tinygltf parses.
void Schema::draco(json& primitive, const json& attributes, const std::string& place, size_t mesh,
                   size_t primitive_index) {
    json* ext = member(primitive, "extensions");
    json* d = ext ? member(*ext, "KHR_draco_mesh_compression") : nullptr;
    if (!d) return;
    const std::string q = at(at(place, "extensions"), "KHR_draco_mesh_compression");
    if (!d->is_object()) fail(q + ": " + describe(*d) + " is not an object");
    index(*d, "bufferView", q, "bufferViews", count("bufferViews"), true);
    for (auto& [name, v] : object(*d, "attributes", q, true)->items()) {
        const std::string a = at(q, "attributes") + "." + name;
        if (integer_value(v, a) < 0) fail(a + ": " + describe(v) + " is not a Draco attribute id");
        if (!attributes.contains(name)) fail(a + ": the primitive has no " + name + " attribute");
    }
    if (json* indices = member(primitive, "indices")) {
        report_.draco_indices[{mesh, primitive_index}] = int(integer_of(*indices));
        primitive.erase("indices");
        report_.changed = true;
    }
}

void Schema::nodes() {
    const size_t n = count("nodes");
    for (auto& [node, p] : objects(doc_, "nodes", "", false)) {
        common(*node, p);
        index(*node, "camera", p, "cameras", count("cameras"), false);
        std::optional<size_t> skin = index(*node, "skin", p, "skins", count("skins"), false);
        std::optional<size_t> mesh = index(*node, "mesh", p, "meshes", count("meshes"), false);
        indices(*node, "children", p, "nodes", n, false);
        numbers(*node, "matrix", p, 16, 16);
        numbers(*node, "rotation", p, 4, 4);
        numbers(*node, "scale", p, 3, 3);
        numbers(*node, "translation", p, 3, 3);
        numbers(*node, "weights", p, 0, SIZE_MAX);
        if (member(*node, "matrix") &&
            (member(*node, "translation") || member(*node, "rotation") || member(*node, "scale")))
            fail(p +
                 ": a matrix and translation, rotation or scale (glTF allows one or the other)");
        if (skin && !mesh) fail(at(p, "skin") + ": a skin needs a mesh on the same node");
        if (member(*node, "weights") && !mesh)
            fail(at(p, "weights") + ": morph weights need a mesh on the same node");
        if (json* ext = member(*node, "extensions"))
            if (json* l = member(*ext, "KHR_lights_punctual"))
                index(*l, "light", at(at(p, "extensions"), "KHR_lights_punctual"),
                      "KHR_lights_punctual lights", lights_, true);
        node_extras(*node, p);
    }
}

// extras.drt of a node: a sphere (docs/conventions.md, "Geometry"), the lens and shutter of its
// camera.
void Schema::node_extras(json& node, const std::string& place) {
    json* d = drt_extras(node, place);
    if (!d) return;
    const std::string q = at(at(place, "extras"), "drt");
    if (json* s = object(*d, "sphere", q, false)) {
        number(*s, "radius", at(q, "sphere"), false);
        index(*s, "material", at(q, "sphere"), "materials", count("materials"), false);
    }
    lens(node, place);
}

json* Schema::drt_extras(json& o, const std::string& place) {
    json* extras = member(o, "extras");
    if (!extras || !extras->is_object()) return nullptr;
    return object(*extras, "drt", at(place, "extras"), false);
}

void Schema::lens(json& o, const std::string& place) {
    json* d = drt_extras(o, place);
    if (!d) return;
    const std::string q = at(at(place, "extras"), "drt");
    for (const char* k : {"apertureRadius", "focusDistance", "shutterOpen", "shutterClose"})
        number(*d, k, q, false);
}

void Schema::scenes_and_skins() {
    for (auto& [s, p] : objects(doc_, "scenes", "", false)) {
        common(*s, p);
        indices(*s, "nodes", p, "nodes", count("nodes"), false);
        if (json* d = drt_extras(*s, p)) {
            const std::string q = at(at(p, "extras"), "drt");
            json* b = member(*d, "background");
            if (b && !(b->is_array() && b->size() == 3))
                fail(at(q, "background") + ": " + describe(*b) + " is not 3 numbers");
            numbers(*d, "background", q, 3, 3);
        }
    }
    for (auto& [s, p] : objects(doc_, "skins", "", false)) {
        common(*s, p);
        index(*s, "inverseBindMatrices", p, "accessors", count("accessors"), false);
        index(*s, "skeleton", p, "nodes", count("nodes"), false);
        indices(*s, "joints", p, "nodes", count("nodes"), true);
    }
}

void Schema::lights() {
    json* ext = member(doc_, "extensions");
    json* l = ext ? member(*ext, "KHR_lights_punctual") : nullptr;
    if (!l) return;
    common(*l, "extensions.KHR_lights_punctual", false);
    for (auto& [light, p] : objects(*l, "lights", "extensions.KHR_lights_punctual", true)) {
        common(*light, p);
        numbers(*light, "color", p, 3, 3);
        number(*light, "intensity", p, false);
        string(*light, "type", p, true);
        number(*light, "range", p, false, kPositive);
        if (json* spot = object(*light, "spot", p, false)) {
            common(*spot, at(p, "spot"), false);
            number(*spot, "innerConeAngle", at(p, "spot"), false);
            number(*spot, "outerConeAngle", at(p, "spot"), false);
        }
    }
}

void Schema::model_size() {
    uint64_t bytes = 0;
    auto add = [&](const char* array, size_t each) { bytes += uint64_t(count(array)) * each; };
    add("accessors", sizeof(tinygltf::Accessor));
    add("animations", sizeof(tinygltf::Animation));
    add("buffers", sizeof(tinygltf::Buffer));
    add("bufferViews", sizeof(tinygltf::BufferView));
    add("cameras", sizeof(tinygltf::Camera));
    add("images", sizeof(tinygltf::Image));
    add("materials", sizeof(tinygltf::Material));
    add("meshes", sizeof(tinygltf::Mesh));
    add("nodes", sizeof(tinygltf::Node));
    add("samplers", sizeof(tinygltf::Sampler));
    add("scenes", sizeof(tinygltf::Scene));
    add("skins", sizeof(tinygltf::Skin));
    add("textures", sizeof(tinygltf::Texture));
    bytes += uint64_t(lights_) * sizeof(tinygltf::Light);
    for (auto& [m, p] : objects(doc_, "meshes", "", false))
        bytes += size_of_member(*m, "primitives") * sizeof(tinygltf::Primitive);
    for (auto& [a, p] : objects(doc_, "animations", "", false))
        bytes += size_of_member(*a, "channels") * sizeof(tinygltf::AnimationChannel) +
                 size_of_member(*a, "samplers") * sizeof(tinygltf::AnimationSampler);
    // Every value inside extras and extensions becomes a tinygltf::Value. The walk keeps its
    // own stack: the depth is bounded (json_scan.cpp), but the recursion would not need to be.
    uint64_t values = 0;
    std::vector<std::pair<const json*, bool>> stack = {{&doc_, false}};
    while (!stack.empty()) {
        auto [v, inside] = stack.back();
        stack.pop_back();
        values += inside;
        if (v->is_object()) {
            for (auto it = v->begin(); it != v->end(); ++it)
                stack.emplace_back(&*it,
                                   inside || it.key() == "extras" || it.key() == "extensions");
        } else if (v->is_array()) {
            for (const json& e : *v)
                stack.emplace_back(&e, inside);
        }
    }
    bytes += values * sizeof(tinygltf::Value);
    if (bytes > limits::kMaxModelBytes)
        fail("the file describes about " + str(bytes >> 20) + " MiB of tinygltf objects (" +
             "drt's limit is " + str(limits::kMaxModelBytes >> 20) + " MiB; a material alone " +
             "takes " + str(sizeof(tinygltf::Material)) + " bytes, a node " +
             str(sizeof(tinygltf::Node)) + ")");
}

} // namespace drt::gltf
