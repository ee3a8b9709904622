// stats.cpp — writes RenderStats as JSON (nlohmann::json).
#include "app/stats.h"

#include "error.h"

#include <fstream>
#include <nlohmann/json.hpp>

namespace drt {

void write_stats(const std::string& path, const RenderStats& s) {
    nlohmann::json j = {{"width", s.width},
                        {"height", s.height},
                        {"spp", s.spp},
                        {"sampler", s.sampler},
                        {"seconds_render", s.seconds_render},
                        {"seconds_total", s.seconds_total},
                        {"primary_rays", s.primary_rays},
                        {"rays_total", s.rays_total},
                        {"device", s.device},
                        {"seconds_load", s.seconds_load},
                        {"seconds_device", s.seconds_device},
                        {"seconds_bvh", s.seconds_bvh},
                        {"seconds_pipelines", s.seconds_pipelines},
                        {"seconds_passes", s.seconds_passes},
                        {"seconds_write", s.seconds_write}};
    if (s.pieces) j["pieces"] = *s.pieces;
    std::ofstream f(path);
    if (!f) throw Error("cannot write " + path);
    f << j.dump(2) << "\n";
    if (!f) throw Error("cannot write " + path);
}

} // namespace drt
