// partial.h — the partial render file (README "Rendering on a cluster"): an OpenEXR holding a
// piece of a render (a sample range, a region, or a checkpoint of either) exactly: per pixel
// the 128-bit fixed-point r, g, b sums as 4 UINT words each and the sample count, a FLOAT
// mean layer for EXR viewers, and header attributes naming the render it belongs to. The
// reader is defensive (it reads files from other machines and a fuzzer): anything unexpected
// is a drt::Error with one line, never a crash.
#pragma once

#include "render/film.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace drt {

struct PartialInfo {
    // The render the piece belongs to: partials merge, and a checkpoint resumes, only where
    // all of these agree (render_fields).
    std::string scene_hash; // 16 hex digits (app/identity.h)
    uint32_t width = 0, height = 0;
    uint32_t spp = 0;    // of the whole render (the stratification epoch)
    std::string sampler; // random | regular | jittered | sobol | adaptive
    uint32_t seed = 0;
    uint32_t max_bounces = 0;
    uint32_t light_samples = 0;
    std::string camera;      // --camera NAME, empty for the scene's first camera
    std::string camera_pose; // 16 hex digits: the packed camera (a viewer may move it)
    std::string adaptive;    // "threshold,depth" for the adaptive sampler, else empty

    // The piece: samples `range` of the pixels `region` (resolved: never Region{}).
    SampleRange range;
    Region region;

    // Where it was made: recorded, never compared (merge warns when devices differ).
    std::string scene;           // the scene's path as given
    std::string version;         // drt's
    std::string device;          // the Vulkan device and driver
    double seconds_render = 0.0; // device time of the passes
    uint64_t primary_rays = 0, rays_total = 0;
};

// The fields that must agree, as (name, value) in a fixed order: merge and --resume compare
// them and name the first that differs.
std::vector<std::pair<std::string, std::string>> render_fields(const PartialInfo& info);

struct Partial {
    PartialInfo info;
    std::vector<FilmPixel> film; // the region's pixels row by row
};

// What a reader accepts at most (a file claims sizes before it proves them).
struct PartialLimits {
    uint64_t max_pixels = uint64_t(1) << 28; // the largest frame, 16384^2 (app/options.h)
};

// Writes under a temporary name and renames (nothing is left under `path` or the temporary
// name when it fails).
void write_partial(const std::string& path, const Partial& partial);

// Reads and validates a partial (channels, types, sizes, attributes, counts no more than the
// range holds); `name` names it in errors.
Partial read_partial(const std::string& path, const PartialLimits& limits = {});
Partial read_partial_memory(const void* data, size_t size, const std::string& name = "<memory>",
                            const PartialLimits& limits = {});
// The header alone, validated as read_partial does (no pixels are read).
PartialInfo read_partial_info(const std::string& path);

} // namespace drt
