// options.cpp — argument parsing by hand: a dozen options do not need a framework.
#include "app/options.h"

#include "error.h"
#include "layout.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <string_view>
#include <utility>

namespace drt {

std::string usage() {
    return "usage:\n"
           "  drt render SCENE.gltf --out IMAGE.exr [--spp N] [--width W] [--height H]\n"
           "             [--sampler random|regular|jittered|adaptive|sobol] [--max-bounces B]\n"
           "             [--seed S] [--camera NAME] [--stats STATS.json] [--png PREVIEW.png]\n"
           "             [--light-samples N] [--adaptive-threshold T] [--adaptive-depth D]\n"
           "             [--exposure EV] [--device SUBSTRING] [--validate]\n"
           "             [--sample-range A:B] [--region X0,Y0,X1,Y1] [--checkpoint SECONDS]\n"
           "             [--resume IMAGE.partial.exr]\n"
           "             [--env MAP.exr|MAP.hdr] [--env-rotate DEG] [--env-intensity K]\n"
           "             [--background R,G,B] [--sample-background auto|on|off]\n"
           "             [--guide auto|off]\n"
           "  drt view   SCENE.gltf [same options] [--frames N --screenshot SHOT.png]\n"
           "  drt info   SCENE.gltf\n"
           "  drt merge  PARTIAL.exr... --out IMAGE.exr [--png P] [--stats S] [--exposure EV]\n"
           "  drt merge  PARTIAL.exr... --check\n";
}

const char* sampler_name(uint32_t sampler) {
    switch (sampler) {
    case gpu::SAMPLER_RANDOM:
        return "random";
    case gpu::SAMPLER_REGULAR:
        return "regular";
    case gpu::SAMPLER_JITTERED:
        return "jittered";
    case gpu::SAMPLER_SOBOL:
        return "sobol";
    case gpu::SAMPLER_ADAPTIVE:
        return "adaptive";
    }
    return "?";
}

static uint32_t parse_uint(const std::string& option, const std::string& value, uint32_t lo,
                           uint32_t hi) {
    char* end = nullptr;
    errno = 0;
    unsigned long long v = std::strtoull(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || value[0] == '-' || errno == ERANGE || v < lo || v > hi)
        throw Error(option + " wants a whole number in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "], got '" + value + "'");
    return static_cast<uint32_t>(v);
}

static float parse_float(const std::string& option, const std::string& value, float lo, float hi) {
    char* end = nullptr;
    float v = std::strtof(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
        throw Error(option + " wants a number in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "], got '" + value + "'");
    return v;
}

// "A:B" and "X0,Y0,X1,Y1": whole numbers and separators only.
static std::vector<uint32_t> parse_list(const std::string& option, const std::string& value,
                                        char sep, size_t n, const char* form) {
    std::vector<uint32_t> out;
    size_t start = 0;
    for (;;) {
        const size_t stop = std::min(value.find(sep, start), value.size());
        const std::string part = value.substr(start, stop - start);
        char* end = nullptr;
        errno = 0;
        unsigned long long v = std::strtoull(part.c_str(), &end, 10);
        if (part.empty() || *end != '\0' || !std::isdigit(static_cast<unsigned char>(part[0])) ||
            errno == ERANGE || v > UINT32_MAX || out.size() == n)
            throw Error(option + " wants " + form + ", got '" + value + "'");
        out.push_back(static_cast<uint32_t>(v));
        if (stop == value.size()) break;
        start = stop + 1;
    }
    if (out.size() != n) throw Error(option + " wants " + form + ", got '" + value + "'");
    return out;
}

std::string checkpoint_path(const std::string& out) {
    const std::string ext = ".exr";
    if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0)
        return out.substr(0, out.size() - ext.size()) + ".partial.exr";
    return out + ".partial.exr";
}

// "R,G,B": three numbers in [0, MAX_RADIANCE].
// One of an option's named values; anything else is refused with the names, in their order.
template <typename T>
static T parse_choice(const std::string& option, const std::string& value,
                      std::initializer_list<std::pair<const char*, T>> choices) {
    std::string names;
    size_t i = 0;
    for (const auto& [name, v] : choices) {
        if (value == name) return v;
        names += i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ";
        names += name;
        ++i;
    }
    throw Error(option + " wants " + names + ", got '" + value + "'");
}

static std::array<float, 3> parse_rgb(const std::string& option, const std::string& value) {
    std::array<float, 3> rgb{};
    size_t start = 0;
    for (int c = 0; c < 3; ++c) {
        size_t comma = value.find(',', start);
        if ((c < 2) != (comma != std::string::npos))
            throw Error(option + " wants three numbers R,G,B, got '" + value + "'");
        std::string part = value.substr(start, c < 2 ? comma - start : std::string::npos);
        char* end = nullptr;
        float v = std::strtof(part.c_str(), &end);
        if (part.empty() || *end != '\0' || !std::isfinite(v) || v < 0.0f || v > MAX_RADIANCE)
            throw Error(option + " wants three numbers R,G,B in [0, 1e9], got '" + value + "'");
        rgb[c] = v;
        start = comma + 1;
    }
    return rgb;
}

Options parse_options(int argc, char** argv) {
    Options o;
    if (argc < 2)
        throw Error("no command given: drt render|view|info SCENE.gltf ... (drt --help for usage)");
    o.command = argv[1];
    if (o.command == "-h" || o.command == "--help" || o.command == "help") {
        o.command = "help";
        return o;
    }
    if (o.command != "render" && o.command != "view" && o.command != "info" && o.command != "merge")
        throw Error("unknown command '" + o.command + "' (render, view, info or merge)");
    const bool merge = o.command == "merge";
    for (int i = 2; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw Error(a + " needs a value");
            return argv[++i];
        };
        if (merge && a != "--out" && a != "--png" && a != "--stats" && a != "--exposure" &&
            a != "--check" && !a.empty() && a[0] == '-')
            throw Error("merge takes --out, --png, --stats, --exposure and --check, not " + a);
        if (a == "--out")
            o.out = value();
        else if (a == "--png")
            o.png = value();
        else if (a == "--stats")
            o.stats = value();
        else if (a == "--camera")
            o.camera = value();
        else if (a == "--device")
            o.device = value();
        else if (a == "--screenshot")
            o.screenshot = value();
        else if (a == "--spp") {
            o.spp = parse_uint(a, value(), 1, MAX_SPP);
            o.spp_given = true;
        } else if (a == "--width")
            o.width = parse_uint(a, value(), 1, MAX_IMAGE_SIZE);
        else if (a == "--height")
            o.height = parse_uint(a, value(), 1, MAX_IMAGE_SIZE);
        else if (a == "--max-bounces")
            o.max_bounces = parse_uint(a, value(), 0, MAX_BOUNCES);
        else if (a == "--seed")
            o.seed = parse_uint(a, value(), 0, UINT32_MAX);
        else if (a == "--light-samples")
            o.light_samples = parse_uint(a, value(), 0, 64);
        else if (a == "--adaptive-threshold")
            o.adaptive_threshold = parse_float(a, value(), 0.0f, 3.0f);
        else if (a == "--adaptive-depth")
            o.adaptive_depth = parse_uint(a, value(), 0, gpu::ADAPTIVE_MAX_DEPTH);
        else if (a == "--frames")
            o.frames = parse_uint(a, value(), 1, 1u << 20);
        else if (a == "--exposure")
            o.exposure = parse_float(a, value(), -32.0f, 32.0f);
        else if (a == "--validate")
            o.validate = true;
        else if (a == "--check")
            o.check = true;
        else if (a == "--sample-range") {
            auto v = parse_list(a, value(), ':', 2, "A:B (samples A to B - 1)");
            o.sample_range = SampleRange{v[0], v[1]};
        } else if (a == "--region") {
            auto v = parse_list(a, value(), ',', 4, "X0,Y0,X1,Y1 (X1 and Y1 exclusive)");
            o.region = Region{v[0], v[1], v[2], v[3]};
            if (o.region->x0 >= o.region->x1 || o.region->y0 >= o.region->y1)
                throw Error("--region " + o.region->str() + " is empty (X0 < X1 and Y0 < Y1)");
        } else if (a == "--checkpoint") {
            o.checkpoint = parse_float(a, value(), 0.0f, 1e6f);
        } else if (a == "--resume")
            o.resume = value();
        else if (a == "--env") o.env = value();
        else if (a == "--env-rotate") o.env_rotate = parse_float(a, value(), -3600.0f, 3600.0f);
        else if (a == "--env-intensity")
            o.env_intensity = parse_float(a, value(), 0.0f, MAX_RADIANCE);
        else if (a == "--background") o.background = parse_rgb(a, value());
        else if (a == "--sample-background")
            o.sample_background = parse_choice<BackgroundSampling>(
                a, value(),
                {{"auto", BackgroundSampling::Auto}, {"on", BackgroundSampling::On},
                 {"off", BackgroundSampling::Off}});
        else if (a == "--guide")
            o.guiding = parse_choice<Guiding>(a, value(),
                                              {{"auto", Guiding::Auto}, {"off", Guiding::Off}});
        else if (a == "--sampler")
            o.sampler = parse_choice<uint32_t>(a, value(),
                                               {{"random", gpu::SAMPLER_RANDOM},
                                                {"regular", gpu::SAMPLER_REGULAR},
                                                {"jittered", gpu::SAMPLER_JITTERED},
                                                {"adaptive", gpu::SAMPLER_ADAPTIVE},
                                                {"sobol", gpu::SAMPLER_SOBOL}});
        else if (!a.empty() && a[0] == '-') {
            throw Error("unknown option '" + a + "'");
        } else if (merge) {
            o.parts.push_back(a);
        } else if (o.scene.empty()) {
            o.scene = a;
        } else {
            throw Error("unexpected argument '" + a + "' (one scene at a time)");
        }
    }
    if (merge) {
        if (o.parts.empty())
            throw Error("merge needs the partials to merge (drt --help for usage)");
        if (o.out.empty() && !o.check) throw Error("merge needs --out IMAGE.exr (or --check)");
        return o;
    }
    if (o.scene.empty()) throw Error("no scene given (drt --help for usage)");
    if (o.command != "render" && (o.sample_range || o.region || o.checkpoint || !o.resume.empty()))
        throw Error("--sample-range, --region, --checkpoint and --resume are for drt render");
    if (o.sample_range &&
        (o.sample_range->begin >= o.sample_range->end || o.sample_range->end > o.spp))
        throw Error("--sample-range " + o.sample_range->str() + " wants A < B <= --spp " +
                    std::to_string(o.spp));
    if (o.sample_range && o.sampler == gpu::SAMPLER_ADAPTIVE)
        throw Error("--sampler adaptive splits by --region only: its refinement is not a "
                    "function of the sample index (drop --sample-range)");
    if (o.command == "render" && o.out.empty()) throw Error("render needs --out IMAGE.exr");
    if (o.sampler == gpu::SAMPLER_REGULAR) {
        uint32_t n = static_cast<uint32_t>(std::lround(std::sqrt(double(o.spp))));
        if (n * n != o.spp)
            throw Error("--sampler regular traces an n x n grid: --spp must be a square (1, 4, 9, "
                        "16, ...), got " +
                        std::to_string(o.spp));
    }
    if (!o.env.empty() && o.background)
        throw Error("--env and --background both set the environment: give one");
    if (o.env.empty() && o.env_rotate != 0.0f)
        throw Error("--env-rotate turns an environment map: give --env MAP.exr|MAP.hdr too");
    if (o.command == "view" && o.screenshot.empty() != (o.frames == 0) && !o.screenshot.empty())
        throw Error("--screenshot needs --frames N");
    return o;
}

void resolve_size(const Options& o, float aspect, uint32_t& width, uint32_t& height) {
    auto clamp_side = [](double v) {
        return static_cast<uint32_t>(std::clamp(std::lround(v), 1l, long(MAX_IMAGE_SIZE)));
    };
    if (o.width && o.height) {
        width = *o.width;
        height = *o.height;
    } else if (o.width) {
        width = *o.width;
        height = aspect > 0.0f ? clamp_side(width / aspect) : width;
    } else if (o.height) {
        height = *o.height;
        width = aspect > 0.0f ? clamp_side(height * aspect) : height;
    } else {
        width = 512;
        height = aspect > 0.0f ? clamp_side(512.0 / aspect) : 512;
    }
}

} // namespace drt
