// stats.h — the --stats JSON of docs/conventions.md: width, height, spp, sampler, seconds_render (device
// work only), seconds_total, primary_rays, rays_total, device.
#pragma once

#include <cstdint>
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
};

void write_stats(const std::string& path, const RenderStats& stats);

} // namespace drt
