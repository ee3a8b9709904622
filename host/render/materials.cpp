// materials.cpp — packs the Scene's materials into the records shaders/materials.glsl scatters
// with (docs/conventions.md, "Materials"): albedo, emission, metallic, roughness,
// transmission, ior, the double-sided flag, the alpha mode and cutoff, the normal map's scale, in the Scene's order (index 0: drt's default).
#include "render/materials.h"

namespace drt {

std::vector<gpu::Material> pack_materials(const std::vector<Material>& materials) {
    std::vector<gpu::Material> out;
    out.reserve(materials.size());
    for (const Material& m : materials) {
        gpu::Material g{};
        g.base_color = glm::vec4(m.base_color, m.alpha);
        g.emission = glm::vec4(m.emission, 0.0f);
        g.metallic = m.metallic;
        g.roughness = m.roughness;
        g.transmission = m.transmission;
        g.ior = m.ior;
        g.flags = m.double_sided ? gpu::MATERIAL_DOUBLE_SIDED : 0u;
        if (m.alpha_mode == AlphaMode::Mask) g.flags |= gpu::MATERIAL_ALPHA_MASK;
        if (m.alpha_mode == AlphaMode::Blend) g.flags |= gpu::MATERIAL_ALPHA_BLEND;
        g.alpha_cutoff = m.alpha_cutoff;
        g.normal_scale = m.normal_scale;
        out.push_back(g);
    }
    return out;
}

} // namespace drt
