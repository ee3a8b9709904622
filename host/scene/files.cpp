// files.cpp — the files a scene reaches and how: the scene file itself, and the files its
// buffer and image URIs name (glTF 2.0 spec, "URIs": data URIs or relative paths, percent-
// encoded). drt's policy (docs/reliability.md, "Files a scene may reach"): a URI is a data URI
// or a relative path that stays inside the folder of the scene file (no scheme, no absolute
// path, no ".." above the folder); the file it names must be a regular file of at most
// limits::kMaxFileBytes, images as well as buffers (textures.cpp decodes them). check_uri
// applies the first part to the JSON's URIs, with their place; tinygltf reads files only through the callbacks below, which apply all of it again
// to the path tinygltf resolved. A scene loaded from memory reaches no files.
#include "scene/gltf_internal.h"

#include <filesystem>
#include <fstream>

namespace drt::gltf {

namespace fs = std::filesystem;

namespace {

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

std::string mib(uint64_t bytes) {
    return str(bytes >> 20) + " MiB";
}

// The absolute, lexically normal form of `path` when it lies inside the folder `access`
// allows; nullopt otherwise.
std::optional<fs::path> inside(const FileAccess& access, const std::string& path) {
    if (!access.allowed || path.find('\0') != std::string::npos) return std::nullopt;
    std::error_code ec;
    fs::path p = fs::absolute(fs::path(path), ec);
    if (ec) return std::nullopt;
    p = p.lexically_normal();
    auto [f, q] = std::mismatch(access.folder.begin(), access.folder.end(), p.begin(), p.end());
    if (f != access.folder.end()) return std::nullopt;
    return p;
}

// Why the file at `p` may not be read, or "" when it may; `size` receives its size.
std::string refuse(const fs::path& p, uint64_t& size) {
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec); // follows symbolic links
    if (!fs::exists(st)) return "no such file";
    if (fs::is_directory(st)) return "is a directory, not a file";
    if (!fs::is_regular_file(st)) return "is not a regular file";
    size = fs::file_size(p, ec);
    if (ec) return "cannot read its size";
    if (size > limits::kMaxFileBytes)
        return "is " + str(size) + " bytes, larger than drt's limit of " +
               mib(limits::kMaxFileBytes);
    return "";
}

bool file_exists(const std::string& path, void* user) {
    std::optional<fs::path> p = inside(*static_cast<const FileAccess*>(user), path);
    std::error_code ec;
    return p && fs::exists(*p, ec);
}

std::string expand_path(const std::string& path, void*) {
    return path; // no ~ or $VARIABLE expansion: URIs are paths, nothing more
}

bool read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
               void* user) {
    FileAccess& access = *static_cast<FileAccess*>(user);
    std::optional<fs::path> p = inside(access, path);
    uint64_t size = 0;
    std::string why = p ? refuse(*p, size) : "outside the scene's folder";
    // Images may name one large file a thousand times, and tinygltf reads it for each: all the
    // reads of a scene together are bounded.
    if (why.empty() && access.bytes_read + size > limits::kMaxReadBytes)
        why = "would take the files read for this scene over drt's limit of " +
              mib(limits::kMaxReadBytes);
    if (why.empty()) access.bytes_read += size;
    if (why.empty()) {
        std::ifstream f(*p, std::ios::binary);
        out->resize(size_t(size));
        if (!f || !f.read(reinterpret_cast<char*>(out->data()), std::streamsize(size)))
            why = "cannot read the file";
    }
    if (why.empty()) return true;
    out->clear();
    if (err) *err += why;
    return false;
}

bool write_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "drt writes no files while loading";
    return false;
}

} // namespace

std::string check_uri(const std::string& uri, const std::string& place) {
    const std::string quoted = "\"" + (uri.size() > 80 ? uri.substr(0, 77) + "..." : uri) + "\"";
    const std::string policy = " (a scene may reach only files inside its own folder)";
    // A scheme ends the first segment with ':' (RFC 3986, 3.1): file:, http:, C: ...
    const size_t colon = uri.find(':'), slash = uri.find('/');
    if (colon != std::string::npos && (slash == std::string::npos || colon < slash))
        fail(place + ": " + quoted + " names a scheme; drt reads only relative paths" + policy);
    // Percent-decoded as tinygltf decodes it before opening the file.
    std::string path;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] != '%') {
            path += uri[i] == '+' ? ' ' : uri[i];
            continue;
        }
        if (i + 2 >= uri.size() || hex_digit(uri[i + 1]) < 0 || hex_digit(uri[i + 2]) < 0)
            fail(place + ": " + quoted + " has a malformed percent-escape");
        path += char(hex_digit(uri[i + 1]) * 16 + hex_digit(uri[i + 2]));
        i += 2;
    }
    for (char c : path)
        if (static_cast<unsigned char>(c) < 0x20)
            fail(place + ": " + quoted + " contains a control character");
    if (path.empty()) fail(place + ": the URI is empty");
    if (path[0] == '/') fail(place + ": " + quoted + " is an absolute path" + policy);
    long depth = 0;
    size_t start = 0;
    while (start <= path.size()) {
        size_t end = path.find('/', start);
        if (end == std::string::npos) end = path.size();
        const std::string segment = path.substr(start, end - start);
        if (segment == "..") {
            if (--depth < 0) fail(place + ": " + quoted + " leaves the scene's folder" + policy);
        } else if (!segment.empty() && segment != ".") {
            ++depth;
        }
        start = end + 1;
    }
    return path;
}

std::vector<unsigned char> read_scene_file(const std::string& path) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (!fs::exists(st)) fail("no such file");
    if (fs::is_directory(st)) fail("is a directory, not a glTF file");
    const std::string too_large = "file larger than drt's limit of " + mib(limits::kMaxFileBytes);
    uint64_t size = 0;
    if (fs::is_regular_file(st)) {
        size = fs::file_size(path, ec);
        if (!ec && size > limits::kMaxFileBytes) fail(too_large + " (" + str(size) + " bytes)");
    }
    std::ifstream f(path, std::ios::binary);
    if (!f) fail("cannot open the file");
    // Read in blocks up to the limit: a pipe or device has no size to check first.
    std::vector<unsigned char> bytes;
    bytes.reserve(size_t(size));
    std::vector<char> block(1 << 16);
    while (f) {
        f.read(block.data(), std::streamsize(block.size()));
        bytes.insert(bytes.end(), block.begin(), block.begin() + f.gcount());
        if (bytes.size() > limits::kMaxFileBytes) fail(too_large);
    }
    if (f.bad()) fail("cannot read the file");
    if (bytes.empty()) fail("empty file, not glTF");
    return bytes;
}

FileAccess file_access(const std::string& scene_path) {
    FileAccess a;
    std::error_code ec;
    fs::path abs = fs::absolute(fs::path(scene_path), ec);
    if (ec) return a; // no folder: no files
    a.folder = abs.parent_path().lexically_normal();
    a.allowed = true;
    return a;
}

tinygltf::FsCallbacks file_callbacks(FileAccess& access) {
    tinygltf::FsCallbacks cb{};
    cb.FileExists = file_exists;
    cb.ExpandFilePath = expand_path;
    cb.ReadWholeFile = read_file;
    cb.WriteWholeFile = write_file;
    cb.user_data = &access;
    return cb;
}

} // namespace drt::gltf
