// guiding.cpp — the guided bounce's targets (guiding.h). Any choice is unbiased (the kernel
// weighs by the mixture's density); this one picks the spheres whose caustics the cosine lobe
// finds only by chance, and leaves every other scene's kernel without the mixture (its
// SPEC_GUIDE_TARGETS is then 0, and the code is compiled out).
#include "render/guiding.h"

#include <algorithm>

namespace drt {

std::vector<uint32_t> guide_targets(const FlatScene& flat, Guiding guiding) {
    std::vector<uint32_t> targets;
    if (guiding == Guiding::Off || flat.lights.empty()) return targets;
    for (uint32_t i = 0; i < flat.spheres.size(); ++i) {
        const gpu::Sphere& s = flat.spheres[i];
        const gpu::Material& m = flat.materials[s.material];
        // The lobe choice of shaders/materials.glsl: glass with probability transmission,
        // then metal with probability metallic. Glass balls are not targets: guided toward
        // them, tools/race's checker scene kept its error (0.953 of Mitsuba's against 0.948)
        // and scenes/glass.gltf its pixels' variance (1.00x) for 1.16x the time. A glass
        // ball focuses its caustic close under it, where its cone is wide and the cosine lobe
        // finds it; a mirror spreads its light far, where the ball looks small.
        const float mirror = (1.0f - m.transmission) * m.metallic;
        if (s.light == gpu::NONE && s.motion == gpu::NONE && s.radius > 0.0f &&
            m.roughness <= 0.0f && mirror >= 0.5f)
            targets.push_back(i);
    }
    // The largest first, then in scene order.
    std::stable_sort(targets.begin(), targets.end(), [&](uint32_t a, uint32_t b) {
        return flat.spheres[a].radius > flat.spheres[b].radius;
    });
    if (targets.size() > gpu::GUIDE_TARGETS_MAX) targets.resize(gpu::GUIDE_TARGETS_MAX);
    std::sort(targets.begin(), targets.end());
    return targets;
}

} // namespace drt
