// identity.cpp — content hashes (FNV-1a 64: cheap, stable, written down in a line, so any
// tool can recompute one), the version string and the partial header of a render.
#include "app/identity.h"

#include "app/options.h"
#include "drt_version.h"
#include "error.h"
#include "vk/context.h"

#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

namespace drt {

namespace {

struct Fnv1a {
    uint64_t h = 0xcbf29ce484222325ull;
    void add(const void* data, size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < n; ++i)
            h = (h ^ p[i]) * 0x100000001b3ull;
    }
    std::string hex() const {
        char s[17];
        std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
        return s;
    }
};

std::vector<char> read_all(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error("cannot read " + path + " to hash it");
    std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (f.bad()) throw Error("cannot read " + path + " to hash it");
    return bytes;
}

void add_file(Fnv1a& h, const std::vector<char>& bytes) {
    const uint64_t n = bytes.size();
    unsigned char len[8];
    for (int i = 0; i < 8; ++i)
        len[i] = static_cast<unsigned char>(n >> (8 * i));
    h.add(len, 8);
    h.add(bytes.data(), bytes.size());
}

// The JSON of a .gltf, or of a .glb's first chunk; empty if there is none.
std::string gltf_json(const std::vector<char>& bytes) {
    auto u32 = [&](size_t at) {
        uint32_t v = 0;
        for (int i = 0; i < 4; ++i)
            v |= uint32_t(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
        return v;
    };
    if (bytes.size() >= 20 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
        const uint32_t length = u32(12), type = u32(16);
        if (type != 0x4E4F534Au || length > bytes.size() - 20) return {};
        return std::string(bytes.data() + 20, length);
    }
    return std::string(bytes.begin(), bytes.end());
}

// A glTF URI (RFC 3986, percent-encoded) as a file name.
std::string decode_uri(const std::string& uri) {
    std::string out;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uint8_t(uri[i + 1])) &&
            std::isxdigit(uint8_t(uri[i + 2]))) {
            out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

} // namespace

std::string scene_hash(const std::string& path) {
    Fnv1a h;
    const std::vector<char> bytes = read_all(path);
    add_file(h, bytes);
    const nlohmann::json j = nlohmann::json::parse(gltf_json(bytes), nullptr, false);
    if (j.is_object()) {
        const std::filesystem::path dir = std::filesystem::path(path).parent_path();
        for (const char* list : {"buffers", "images"}) {
            if (!j.contains(list) || !j[list].is_array()) continue;
            for (const auto& item : j[list]) {
                if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string())
                    continue;
                const std::string uri = item["uri"];
                if (uri.rfind("data:", 0) == 0 || uri.find("://") != std::string::npos) continue;
                const std::filesystem::path file = dir / decode_uri(uri);
                // An image drt ignores may be missing (the loader only warns about textures).
                if (std::string(list) == "images" && !std::filesystem::exists(file)) continue;
                add_file(h, read_all(file.string()));
            }
        }
    }
    return h.hex();
}

std::string content_hash(const Options& o) {
    const std::string scene = scene_hash(o.scene);
    if (o.env.empty() && !o.background && o.env_rotate == 0.0f && o.env_intensity == 1.0f &&
        o.sample_background == BackgroundSampling::Auto && o.guiding == Guiding::Auto)
        return scene;
    Fnv1a h;
    h.add(scene.data(), scene.size());
    if (!o.env.empty()) add_file(h, read_all(o.env));
    h.add(&o.env_rotate, sizeof(o.env_rotate));
    h.add(&o.env_intensity, sizeof(o.env_intensity));
    if (o.background) h.add(o.background->data(), sizeof(float) * 3);
    // Another estimator of the same image: pieces rendered with and without it do not mix.
    // (Auto is decided by the scene, which the hash already covers.)
    if (o.sample_background != BackgroundSampling::Auto) {
        const char* mode = o.sample_background == BackgroundSampling::On ? "sample-background on"
                                                                         : "sample-background off";
        h.add(mode, std::strlen(mode));
    }
    if (o.guiding == Guiding::Off) {
        const char* mode = "guide off";
        h.add(mode, std::strlen(mode));
    }
    return h.hex();
}

std::string camera_pose_hash(const gpu::SceneGlobals& g) {
    Fnv1a h;
    for (const glm::vec4* v :
         {&g.camera_position, &g.camera_right, &g.camera_up, &g.camera_forward})
        h.add(v, sizeof(*v));
    for (const float* f : {&g.view_half_height, &g.aspect, &g.aperture_radius, &g.focus_distance,
                           &g.shutter_open, &g.shutter_close})
        h.add(f, sizeof(*f));
    h.add(&g.camera_motion, sizeof(g.camera_motion));
    // Only when set, so a perspective camera's hash is what it was before orthographic ones.
    if (g.orthographic) h.add(&g.orthographic, sizeof(g.orthographic));
    return h.hex();
}

const char* drt_version() {
    return DRT_VERSION;
}

std::string device_description(const vk::Context& ctx) {
    const VkPhysicalDeviceProperties& p = ctx.properties;
    char ids[96];
    std::snprintf(ids, sizeof ids, " [%04x:%04x] driver %u.%u.%u", p.vendorID, p.deviceID,
                  VK_API_VERSION_MAJOR(p.driverVersion), VK_API_VERSION_MINOR(p.driverVersion),
                  VK_API_VERSION_PATCH(p.driverVersion));
    return ctx.device_name() + ids;
}

PartialInfo identify_render(const std::string& scene_path, const std::string& hash,
                            const std::string& camera_name, const RenderSettings& s,
                            const gpu::SceneGlobals& g, uint32_t end, const std::string& device) {
    PartialInfo i;
    i.scene_hash = hash;
    i.width = s.width;
    i.height = s.height;
    i.spp = s.spp;
    i.sampler = sampler_name(s.sampler);
    i.seed = s.seed;
    i.max_bounces = s.max_bounces;
    i.light_samples = s.light_samples;
    i.camera = camera_name;
    i.camera_pose = camera_pose_hash(g);
    if (s.sampler == gpu::SAMPLER_ADAPTIVE) {
        char a[48];
        std::snprintf(a, sizeof a, "%.9g,%u", double(s.adaptive.threshold), s.adaptive.depth);
        i.adaptive = a;
    }
    i.range = SampleRange{s.first_sample, end};
    i.region = resolve_region(s.region, s.width, s.height);
    i.scene = scene_path;
    i.version = DRT_VERSION;
    i.device = device;
    return i;
}

} // namespace drt
