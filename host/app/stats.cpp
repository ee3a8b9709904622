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
                        {"device", s.device}};
    std::ofstream f(path);
    if (!f) throw Error("cannot write " + path);
    f << j.dump(2) << "\n";
    if (!f) throw Error("cannot write " + path);
}

} // namespace drt
