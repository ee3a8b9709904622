// gltf.cpp — the entry points load_gltf and load_gltf_memory: reads the file (files.cpp), tells
// GLB from JSON by the magic and unpacks the GLB container (glTF 2.0 spec, chapter 4), scans the
// raw JSON (json_scan.cpp) and checks its schema (gltf_schema*.cpp), parses it with tinygltf,
// then build_scene puts the Scene together from the readers of the other files here (accessors,
// nodes, materials, meshes, spheres, cameras, lights) following docs/conventions.md's scene
// conventions; every ignored feature is listed once in Scene::warnings.
#include "scene/gltf.h"

#include "scene/gltf_schema.h"

#include <algorithm>
#include <cstring>
#include <set>

namespace drt {
namespace gltf {
namespace {

// tinygltf and nlohmann report several lines; the CLI prints one.
std::string one_line(const std::string& s) {
    std::string out;
    bool gap = false;
    for (char c : s) {
        if (c == '\n' || c == '\r') {
            gap = !out.empty();
            continue;
        }
        if (gap) out += "; ";
        gap = false;
        out += c;
    }
    return out;
}

// ---- The GLB container ------------------------------------------------------------------------

uint32_t le32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
void put_le32(std::vector<unsigned char>& out, uint32_t v) {
    for (int i = 0; i < 4; ++i)
        out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}

bool is_glb(const std::vector<unsigned char>& bytes) {
    return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

// The GLB container (glTF 2.0 spec 4.4): a 12-byte header (magic "glTF", version, total length),
// then chunks of an 8-byte header (length, type) and their data, each padded to 4 bytes; the
// first chunk is JSON.
constexpr size_t kGlbHeaderBytes = 12;
constexpr size_t kGlbChunkHeaderBytes = 8;
constexpr size_t kGlbJsonStart = kGlbHeaderBytes + kGlbChunkHeaderBytes;
constexpr uint32_t kGlbVersion = 2;
constexpr uint32_t kGlbChunkJson = 0x4E4F534Au; // "JSON", little-endian
constexpr size_t kGlbChunkAlignment = 4;

// The JSON chunk of a GLB: [offset, offset + length) of the file.
struct GlbJson {
    size_t offset = 0;
    size_t length = 0;
};

GlbJson glb_json_chunk(const std::vector<unsigned char>& bytes) {
    if (bytes.size() < kGlbJsonStart) fail("GLB file truncated (no header and JSON chunk)");
    uint32_t version = le32(&bytes[4]);
    if (version != kGlbVersion)
        fail("GLB container version " + str(version) + " (drt reads version " + str(kGlbVersion) +
             ")");
    uint32_t total = le32(&bytes[8]);
    if (total > bytes.size()) fail("GLB file truncated (header says " + str(total) + " bytes)");
    uint32_t chunk = le32(&bytes[kGlbHeaderBytes]);
    if (le32(&bytes[kGlbHeaderBytes + 4]) != kGlbChunkJson) fail("GLB's first chunk is not JSON");
    if (uint64_t(chunk) + kGlbJsonStart > total)
        fail("GLB JSON chunk runs past the end of the file");
    return {kGlbJsonStart, chunk};
}

// A GLB with its JSON chunk replaced (padded with spaces to 4 bytes, as the spec asks) and the
// chunks after it copied unchanged.
std::vector<unsigned char> rebuild_glb(const std::vector<unsigned char>& bytes, GlbJson old,
                                       std::string json) {
    while (json.size() % kGlbChunkAlignment)
        json += ' ';
    size_t rest = old.offset + old.length;
    size_t total = kGlbJsonStart + json.size() + (le32(&bytes[8]) - rest);
    if (total >= (1ull << 32)) fail("file larger than 4 GiB");
    std::vector<unsigned char> out(bytes.begin(), bytes.begin() + 8);
    put_le32(out, uint32_t(total));
    put_le32(out, uint32_t(json.size()));
    put_le32(out, kGlbChunkJson);
    out.insert(out.end(), json.begin(), json.end());
    out.insert(out.end(), bytes.begin() + long(rest), bytes.begin() + long(le32(&bytes[8])));
    return out;
}

// tinygltf's warnings about image files it could not read (LoadExternalFile, ParseImage):
// convert_images says it once per image, in its own words.
std::string without_image_warnings(const std::string& warn) {
    std::string out;
    size_t start = 0;
    while (start < warn.size()) {
        size_t end = warn.find('\n', start);
        if (end == std::string::npos) end = warn.size();
        const std::string line = warn.substr(start, end - start);
        const bool image = line.find("for image[") != std::string::npos ||
                           line.rfind("File not found", 0) == 0 ||
                           line.rfind("File read error", 0) == 0;
        if (!image && !line.empty()) out += line + "\n";
        start = end + 1;
    }
    return out;
}

json parse_json(const std::string& text) {
    try {
        return json::parse(text);
    } catch (const json::exception& e) {
        std::string what = e.what();
        size_t bracket = what.find("] ");
        if (bracket != std::string::npos) what = what.substr(bracket + 2);
        fail("not glTF: malformed JSON (" + one_line(what) + ")");
    }
}

// The file's bytes (a .gltf's JSON or a GLB) as a tinygltf Model, after the checks tinygltf
// does not make: the JSON's depth and size on its raw text (json_scan.cpp), then its schema
// (gltf_schema.cpp), which may rewrite it. External files are read as `access` allows.
Model parse_model(std::vector<unsigned char> bytes, FileAccess& access,
                  std::set<int>& unknown_type_accessors, DracoIndices& draco_indices,
                  MeshoptPlaceholders& meshopt, ImageStore& images, Warnings& warnings) {
    const bool glb = is_glb(bytes);
    GlbJson chunk{0, bytes.size()};
    if (glb) chunk = glb_json_chunk(bytes);

    std::string text(reinterpret_cast<const char*>(bytes.data()) + chunk.offset, chunk.length);
    // GLB writers pad the JSON chunk; some pad with NULs, which JSON does not allow.
    while (!text.empty() && (text.back() == '\0' || text.back() == ' '))
        text.pop_back();
    scan_json(text);
    {
        json doc = parse_json(text);
        SchemaReport report = check_schema(doc);
        unknown_type_accessors = std::move(report.unknown_type_accessors);
        draco_indices = std::move(report.draco_indices);
        meshopt = std::move(report.meshopt_placeholders);
        if (report.changed) {
            text = doc.dump();
            if (glb) bytes = rebuild_glb(bytes, chunk, text);
        }
    } // the document is freed before tinygltf parses its own

    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(decode_image, &images);
    loader.SetFsCallbacks(file_callbacks(access));
    Model model;
    std::string err, warn;
    const std::string base_dir = access.folder.string();
    bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                                unsigned(bytes.size()), base_dir)
                  : loader.LoadASCIIFromString(&model, &err, &warn, text.data(),
                                               unsigned(text.size()), base_dir);
    // tinygltf sometimes records an error and carries on; drt takes any error as fatal.
    if (!ok || !err.empty()) fail(err.empty() ? "tinygltf could not load it" : one_line(err));
    warn = without_image_warnings(warn);
    if (!warn.empty()) warnings.add(one_line(warn));
    return model;
}

void file_warnings(const Model& m, size_t unknown_types, Warnings& warnings) {
    warnings.count("skins", m.skins.size(), "ignored");
    warnings.count("accessors of unknown type", unknown_types, "ignored");
    for (const std::string& e : m.extensionsUsed)
        if (!kImplementedExtensions.count(e)) warnings.add("extension " + e + " ignored");
}

Scene build_scene(const Model& m, const std::set<int>& unknown, ImageStore& images,
                  const LoadOptions& options, Warnings& warnings) {
    Scene scene;
    validate_buffers(m);
    for (size_t i = 0; i < m.accessors.size(); ++i)
        if (!unknown.count(int(i))) validate_accessor(m, i);
    const std::vector<int32_t> parent = validate_nodes(m);
    std::vector<int> roots;
    const int scene_index = scene_roots(m, parent, roots);
    const std::vector<size_t> order = traverse(m, roots);
    validate_cameras(m);
    validate_lights(m, warnings);
    file_warnings(m, unknown.size(), warnings);

    convert_images(m, images, warnings, scene);
    scene.materials.push_back(Material{}); // drt's default: diffuse grey 0.8
    for (size_t i = 0; i < m.materials.size(); ++i)
        scene.materials.push_back(convert_material(m, i, scene, warnings));
    for (const tinygltf::Material& g : m.materials)
        scene.occlusion_textures |= g.occlusionTexture.index >= 0;
    const Rig rig = build_rig(m, parent, unknown, scene, warnings);
    const auto meshes =
        decode_meshes(m, unknown, order, scene.materials, options.max_triangles, warnings);
    const std::optional<glm::vec3> background = read_background(m, scene_index);
    scene.background = background.value_or(glm::vec3(0.0f));
    scene.background_given = background.has_value();

    const int cam_node = choose_camera(m, order, options.camera, scene);
    if (cam_node >= 0) read_lens(m, size_t(cam_node), scene.camera);
    // The scene is posed at the opening of the shutter; nodes that move while it is open get
    // a MotionTrack that carries that pose through the shutter interval.
    const std::vector<glm::mat4> world = pose_nodes(rig, scene.camera.shutter_open);
    std::vector<uint32_t> targets; // what motion can move: geometry, lights, the camera
    for (size_t i : order)
        if (m.nodes[i].mesh >= 0 || has_sphere(m, i) || node_light(m, i) >= 0 || int(i) == cam_node)
            targets.push_back(uint32_t(i));
    const std::vector<uint32_t> track = motion_tracks(m, rig, world, targets, scene);

    for (size_t i : order) {
        const tinygltf::Node& node = m.nodes[i];
        const std::string where = node_label(m, i);
        if (!all_finite(world[i])) fail(where + ": world transform is not finite");
        if (node.mesh >= 0)
            instance_mesh(meshes[size_t(node.mesh)], world[i], uint32_t(i), track[i], where, scene);
        add_sphere(m, i, world[i], track[i], scene);
        int light = node_light(m, i);
        if (light >= 0) {
            scene.punctual_lights.push_back(convert_light(m, size_t(light), world[i], where));
            scene.punctual_lights.back().motion = track[i];
        }
    }
    if (cam_node >= 0) scene.camera.motion = track[size_t(cam_node)];
    if (scene.spheres.size() > limits::kMaxSceneSpheres)
        fail("scene too large: " + str(scene.spheres.size()) + " spheres (drt's limit is " +
             str(limits::kMaxSceneSpheres) + ")");
    if (cam_node >= 0)
        camera_frame(world[size_t(cam_node)], node_label(m, size_t(cam_node)), scene.camera);
    else
        frame_bounds(scene);
    return scene;
}

} // namespace
} // namespace gltf

namespace {

Scene load(std::vector<unsigned char> bytes, gltf::FileAccess access, const LoadOptions& options) {
    gltf::Warnings warnings;
    std::set<int> unknown_type_accessors;
    gltf::DracoIndices draco_indices;
    gltf::MeshoptPlaceholders meshopt;
    gltf::ImageStore images;
    gltf::Model model = gltf::parse_model(std::move(bytes), access, unknown_type_accessors,
                                          draco_indices, meshopt, images, warnings);
    gltf::decode_meshopt(model, meshopt);
    gltf::decode_draco(model, draco_indices);
    Scene scene = gltf::build_scene(model, unknown_type_accessors, images, options, warnings);
    scene.warnings = std::move(warnings.list);
    return scene;
}

// Every failure as one drt::Error line that starts with the file's name.
template <typename F> Scene one_error(const std::string& name, F&& f) {
    try {
        return f();
    } catch (const std::bad_alloc&) {
        throw Error(name + ": out of memory while loading it");
    } catch (const std::exception& e) {
        throw Error(name + ": " + gltf::one_line(e.what()));
    }
}

} // namespace

Scene load_gltf(const std::string& path, const LoadOptions& options) {
    return one_error(
        path, [&] { return load(gltf::read_scene_file(path), gltf::file_access(path), options); });
}

Scene load_gltf_memory(std::span<const unsigned char> bytes, const std::string& name,
                       const LoadOptions& options) {
    return one_error(name, [&] {
        if (bytes.empty()) gltf::fail("empty file, not glTF");
        if (bytes.size() > limits::kMaxFileBytes)
            gltf::fail("file larger than drt's limit of " + gltf::str(limits::kMaxFileBytes >> 20) +
                       " MiB");
        return load(std::vector<unsigned char>(bytes.begin(), bytes.end()), {}, options);
    });
}

} // namespace drt
