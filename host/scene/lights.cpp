// lights.cpp — KHR_lights_punctual lights (point, spot, directional; the extension's spec for
// cones and units, taken radiometrically: docs/conventions.md, "Punctual lights") placed by their
// nodes, and the background colour in the scene's extras.drt (docs/conventions.md, "Background").
#include "scene/gltf_internal.h"

#include <numbers>

namespace drt::gltf {

// A light index of node.extensions.KHR_lights_punctual, -1 when the node has none.
int node_light(const Model& m, size_t i) {
    if (m.nodes[i].extensions.empty()) return -1;
    const Value* e = extension(m.nodes[i].extensions, "KHR_lights_punctual", node_label(m, i));
    if (!e) return -1;
    const Value& l = e->Get("light");
    if (!l.IsInt() || l.GetNumberAsInt() < 0 || size_t(l.GetNumberAsInt()) >= m.lights.size())
        fail(node_label(m, i) + ": KHR_lights_punctual.light does not name an existing light");
    return l.GetNumberAsInt();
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
    if (!all_finite(out.intensity))
        fail(label("KHR_lights_punctual light", l.name, li) +
             ": color x intensity overflows a 32-bit float");
    out.inner_cone = float(l.spot.innerConeAngle);
    out.outer_cone = float(l.spot.outerConeAngle);
    out.position = glm::vec3(world[3]);
    glm::vec3 d = -glm::vec3(world[2]);
    float len = glm::length(d);
    if (!(len > 0.0f) || !std::isfinite(len) || !all_finite(out.position))
        fail(where + ": light node has a degenerate transform");
    out.direction = d / len;
    return out;
}

std::optional<glm::vec3> read_background(const Model& m, int s) {
    if (s < 0) return std::nullopt;
    const std::string where = label("scene", m.scenes[size_t(s)].name, size_t(s));
    const Value* drt = drt_object(m.scenes[size_t(s)].extras, where);
    if (!drt || !drt->Has("background")) return std::nullopt;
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

} // namespace drt::gltf
