// stats.h — the --stats JSON of docs/conventions.md: width, height, spp, sampler,
// seconds_render (device work only), seconds_total, primary_rays, rays_total, device, and the
// start-up split: seconds_load (reading and hashing the scene), seconds_device (the Vulkan
// instance and device), seconds_bvh (flattening and the BVH), seconds_pipelines (uploads and
// pipeline creation), seconds_passes (wall time of the passes), seconds_write (the outputs).
// drt merge writes the same keys for the merged render (sums over its pieces) plus pieces.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace drt {

struct RenderStats {
    uint32_t width = 0;
    uint32_t height = 0;
    uint32_t spp = 0;
    std::string sampler;
    double seconds_render = 0.0;
    double seconds_total = 0.0;
    uint64_t primary_rays = 0;
    uint64_t rays_total = 0;
    std::string device;
    double seconds_load = 0.0;
    double seconds_device = 0.0;
    double seconds_bvh = 0.0;
    double seconds_pipelines = 0.0;
    double seconds_passes = 0.0;
    double seconds_write = 0.0;
    std::optional<uint32_t> pieces; // drt merge: the partials merged
};

void write_stats(const std::string& path, const RenderStats& stats);

} // namespace drt
