// extras.cpp — the JSON values drt reads from tinygltf::Value: a node's, camera's or scene's
// extras.drt object (drt's own conventions, docs/conventions.md, "Scene conventions") and extension
// objects (KHR_materials_*, KHR_lights_punctual). Each reader names the place when a value is
// wrong.
#include "scene/gltf_internal.h"

namespace drt::gltf {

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

} // namespace drt::gltf
