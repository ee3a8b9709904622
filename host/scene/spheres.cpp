// spheres.cpp — drt's analytic spheres: a node's extras.drt.sphere (docs/conventions.md,
// "Geometry"), centred at the node's world origin, its radius scaled by the node's world scale,
// which must be uniform.
#include "scene/gltf_internal.h"

#include <algorithm>

namespace drt::gltf {

// Node extras {"drt": {"sphere": {"radius": r, "material": m}}}; radius defaults to 1.
bool has_sphere(const Model& m, size_t i) {
    if (!m.nodes[i].extras.IsObject()) return false;
    const Value* drt = drt_object(m.nodes[i].extras, node_label(m, i));
    return drt && drt->Has("sphere");
}

void add_sphere(const Model& m, size_t i, const glm::mat4& world, uint32_t motion, Scene& scene) {
    const std::string where = node_label(m, i);
    if (!has_sphere(m, i)) return;
    const Value* drt = drt_object(m.nodes[i].extras, where);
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
    // The radius scales with the node, which needs the same scale on every axis (no shear),
    // at the opening of the shutter and at every key of its motion through it (a scale that
    // turns non-uniform while the shutter is open is as much an error).
    auto scales = [](const glm::mat4& w) {
        return glm::vec3(glm::length(glm::vec3(w[0])), glm::length(glm::vec3(w[1])),
                         glm::length(glm::vec3(w[2])));
    };
    auto uniform = [&](const glm::mat4& w) {
        glm::vec3 c[3] = {glm::vec3(w[0]), glm::vec3(w[1]), glm::vec3(w[2])};
        glm::vec3 len = scales(w);
        float top = std::max({len.x, len.y, len.z});
        const float tol = 1e-4f * top;
        return std::abs(len.x - len.y) <= tol && std::abs(len.y - len.z) <= tol &&
               std::abs(len.x - len.z) <= tol && std::abs(glm::dot(c[0], c[1])) <= tol * top &&
               std::abs(glm::dot(c[1], c[2])) <= tol * top &&
               std::abs(glm::dot(c[0], c[2])) <= tol * top;
    };
    auto refuse = [&](const glm::mat4& w, const std::string& when) {
        glm::vec3 len = scales(w);
        fail(where + ": a sphere needs a uniform scale, but the node's world scale is (" +
             std::to_string(len.x) + ", " + std::to_string(len.y) + ", " + std::to_string(len.z) +
             ")" + when);
    };
    if (!uniform(world)) refuse(world, "");
    if (motion != STATIC && motion < scene.motions.size()) {
        const MotionTrack& track = scene.motions[motion];
        for (size_t k = 0; k < track.relative.size(); ++k)
            if (const glm::mat4 w = track.relative[k] * world; !uniform(w))
                refuse(w, " at time " + std::to_string(track.times[k]) + ", within the shutter");
    }
    const glm::vec3 len = scales(world);
    sphere.center = glm::vec3(world[3]);
    sphere.radius = float(radius) * (len.x + len.y + len.z) / 3.0f;
    if (!all_finite(sphere.center) || !std::isfinite(sphere.radius))
        fail(where + ": sphere position or radius is not finite");
    // alphaMode (docs/conventions.md, "Textures"): a sphere takes no texture, so its coverage is
    // its factor's alpha everywhere. Under MASK below the cutoff every ray passes it: it is cut
    // out whole, and not loaded. Under BLEND each of a ray's two crossings is a coin
    // (shaders/bvh.glsl), and a light's sample is weighed by alpha; a double-sided emitter would
    // also shine from its far side through the near one, which no light sample reaches.
    const Material& mat = scene.materials[sphere.material];
    if (mat.alpha_mode == AlphaMode::Mask && mat.alpha < mat.alpha_cutoff) return;
    if (mat.alpha_mode == AlphaMode::Blend && mat.emits() && mat.double_sided)
        fail(where + ": a double-sided emissive sphere with alphaMode BLEND is not supported "
                     "(make it single-sided, or MASK or OPAQUE)");
    scene.bounds_lo = glm::min(scene.bounds_lo, sphere.center - sphere.radius);
    scene.bounds_hi = glm::max(scene.bounds_hi, sphere.center + sphere.radius);
    scene.spheres.push_back(sphere);
}

} // namespace drt::gltf
