// materials.cpp — glTF materials as drt's Material (docs/conventions.md, "Materials"):
// pbrMetallicRoughness factors, emission with KHR_materials_emissive_strength,
// KHR_materials_transmission and KHR_materials_ior; the glTF schema's defaults for what a material
// leaves out; the base colour, metallic-roughness, emissive and normal textures (textures.cpp
// makes the slots) and the alpha mode. occlusionTexture is ignored on purpose: the path tracer
// traces occlusion (`drt info` says so); transmissionTexture is ignored with a warning.
#include "scene/gltf_internal.h"

namespace drt::gltf {

namespace {

float unit_factor(double v, const std::string& where, const char* what) {
    if (!finite(v) || v < 0.0 || v > 1.0) fail(where + ": " + what + " must be in [0, 1]");
    return float(v);
}

} // namespace

Material convert_material(const Model& m, size_t i, const Scene& scene, Warnings& warnings) {
    const tinygltf::Material& g = m.materials[i];
    const std::string where = label("material", g.name, i);
    Material out;
    out.name = g.name;
    const auto& pbr = g.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4) fail(where + ": baseColorFactor needs 4 values");
    for (int c = 0; c < 3; ++c)
        out.base_color[c] = unit_factor(pbr.baseColorFactor[size_t(c)], where, "baseColorFactor");
    out.alpha = unit_factor(pbr.baseColorFactor[3], where, "baseColorFactor");
    out.metallic = unit_factor(pbr.metallicFactor, where, "metallicFactor");
    out.roughness = unit_factor(pbr.roughnessFactor, where, "roughnessFactor");
    if (g.emissiveFactor.size() != 3) fail(where + ": emissiveFactor needs 3 values");
    // glTF's schema bounds emissiveFactor by 1 (brighter is KHR_materials_emissive_strength's
    // job), but exporters write larger values; docs/conventions.md defines the radiance as the
    // product, so drt takes them as given and says so.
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
    // KHR_materials_ior allows 0 as "positive infinity", where Fresnel MUST be 1: an index so
    // large that the exact Fresnel of shaders/materials.glsl is 1 in float at every angle (rs
    // and rp are -1 and 1 to 18 digits), and whose square still fits a float.
    if (eta == 0.0) eta = INFINITE_IOR;
    if (eta < 1.0) fail(where + ": ior must be 0 or >= 1");
    out.ior = float(eta);
    out.double_sided = g.doubleSided;

    auto slot = [&](const tinygltf::TextureInfo& t, const char* what) {
        return texture_slot(m, scene, t, t.texCoord, where + " " + what, warnings);
    };
    out.base_color_texture = slot(pbr.baseColorTexture, "baseColorTexture");
    out.metallic_roughness_texture = slot(pbr.metallicRoughnessTexture, "metallicRoughnessTexture");
    out.emissive_texture = slot(g.emissiveTexture, "emissiveTexture");
    tinygltf::TextureInfo normal;
    normal.index = g.normalTexture.index;
    normal.texCoord = g.normalTexture.texCoord;
    normal.extensions = g.normalTexture.extensions;
    out.normal_texture = slot(normal, "normalTexture");
    if (!finite(g.normalTexture.scale)) fail(where + ": normalTexture scale must be finite");
    out.normal_scale = float(g.normalTexture.scale);
    if (transmission && transmission->Has("transmissionTexture"))
        warnings.add("transmissionTexture ignored (transmissionFactor used)");

    // Alpha (glTF 2.0 spec 3.9.4): OPAQUE ignores it, MASK cuts out below alphaCutoff, BLEND
    // is stochastic transparency in drt (docs/conventions.md, "Textures").
    if (g.alphaMode == "MASK") out.alpha_mode = AlphaMode::Mask;
    else if (g.alphaMode == "BLEND") out.alpha_mode = AlphaMode::Blend;
    else if (!g.alphaMode.empty() && g.alphaMode != "OPAQUE")
        fail(where + ": alphaMode \"" + g.alphaMode + "\" is not OPAQUE, MASK or BLEND");
    if (!finite(g.alphaCutoff) || g.alphaCutoff < 0.0) fail(where + ": alphaCutoff must be >= 0");
    out.alpha_cutoff = float(g.alphaCutoff);
    return out;
}

} // namespace drt::gltf
