// options.h — the command line of docs/conventions.md ("Command line"): parsing, defaults and range
// checks. Every bad value is a drt::Error with one line that names the option.
#pragma once

#include "render/film.h"
#include "scene/scene.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace drt {

struct Options {
    std::string command; // render | view | info | merge
    std::string scene;
    std::string out;        // --out IMAGE.exr (render)
    std::string png;        // --png PREVIEW.png
    std::string stats;      // --stats STATS.json
    std::string camera;     // --camera NAME
    std::string device;     // --device SUBSTRING
    std::string screenshot; // --screenshot SHOT.png (view)
    uint32_t spp = 64;
    bool spp_given = false; // --spp on the command line: the viewer stops accumulating there
    std::optional<uint32_t> width;
    std::optional<uint32_t> height;
    uint32_t sampler = 2; // gpu::SAMPLER_JITTERED
    uint32_t max_bounces = 8;
    uint32_t seed = 0;
    uint32_t light_samples = 1;      // --light-samples N: area-light samples per hit, 0 = BSDF only
    float adaptive_threshold = 0.3f; // --adaptive-threshold T: subdivide where corners differ
    uint32_t adaptive_depth = 3;     // --adaptive-depth D: down to 2^-D of a pixel
    uint32_t frames = 0;             // --frames N (view, scripted)
    float exposure = 0.0f;           // --exposure EV for PNG previews and the viewer
    bool validate = false;           // --validate: Vulkan validation layers on
    // Pieces of a render (README "Rendering on a cluster"); either makes --out a partial.
    std::optional<SampleRange> sample_range; // --sample-range A:B, within [0, spp]
    std::optional<Region> region;            // --region X0,Y0,X1,Y1
    std::optional<double> checkpoint;        // --checkpoint SECONDS (0: on SIGINT/SIGTERM only)
    std::string resume;                      // --resume PARTIAL.exr
    std::vector<std::string> parts;          // merge: the partials
    bool check = false;                      // merge --check: report coverage, write nothing
    // The environment (docs/conventions.md, "Background"): an equirectangular map, its turn
    // about +Y, a factor on its radiance (or on the uniform background's), a uniform
    // background instead of the scene's.
    std::string env;              // --env FILE.exr|FILE.hdr
    float env_rotate = 0.0f;      // --env-rotate DEG
    float env_intensity = 1.0f;   // --env-intensity K
    std::optional<std::array<float, 3>> background; // --background R,G,B
    BackgroundSampling sample_background = BackgroundSampling::Auto; // --sample-background
    Guiding guiding = Guiding::Auto; // --guide: diffuse bounces aimed at mirror and glass spheres
};

// Limits, with their reasons.
inline constexpr uint32_t MAX_SPP = 1u << 20;     // sample counts are exact in a float sum
inline constexpr uint32_t MAX_IMAGE_SIZE = 16384; // per side; 16384^2 x 32 B of accumulation
inline constexpr uint32_t MAX_BOUNCES = 1024;
inline constexpr float MAX_RADIANCE = 1e9f;          // --background, --env-intensity

Options parse_options(int argc, char** argv);
std::string usage();
const char* sampler_name(uint32_t sampler);

// Where --checkpoint keeps the render of --out IMAGE.exr: IMAGE.partial.exr.
std::string checkpoint_path(const std::string& out);

// Image size from the options and the camera's aspect ratio (0 = none): docs/conventions.md's rule.
void resolve_size(const Options& options, float aspect, uint32_t& width, uint32_t& height);

} // namespace drt
