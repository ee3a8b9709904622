// stats.cpp — writes RenderStats as JSON (nlohmann::json).
#include "app/stats.h"

#include "error.h"
#include "image/image_io.h"

#include <cstdio>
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
    // Like every file drt writes: a temporary name, then the rename (never a half-written file).
    const std::string tmp = temporary_path(path);
    {
        std::ofstream f(tmp);
        if (f) f << j.dump(2) << "\n";
        if (!f) {
            std::remove(tmp.c_str());
            throw Error("cannot write " + path);
        }
    }
    commit_temporary(tmp, path);
}

} // namespace drt
