// kernel_cache.cpp — frozen kernels kept on disk between processes (kernel_cache.h).
#include "vk/kernel_cache.h"

#include "vk/specialize.h"

#include <spirv-tools/libspirv.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <system_error>
#include <unistd.h>

namespace drt::vk {
namespace fs = std::filesystem;
namespace {

// An entry, in 32-bit words of this machine's byte order (the cache is a machine's own):
//   kMagic, kFormat, key (2 words), module word count, n, the n values,
//   m, checksum of the m words (2 words), the m words of the frozen module.
constexpr uint32_t kMagic = 0x4b545244; // "DRTK"
constexpr uint32_t kFormat = 1;         // bump when the layout or the freeze's passes change
constexpr const char* kSuffix = ".drtk";

// FNV-1a, 64 bits, over the bytes of `data` (Fowler, Noll and Vo; the offset basis and prime of
// the published 64-bit variant), continuing from h.
constexpr uint64_t kFnvBasis = 0xcbf29ce484222325ull;
uint64_t fnv1a(const void* data, size_t bytes, uint64_t h = kFnvBasis) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

uint64_t words_hash(std::span<const uint32_t> w, uint64_t h = kFnvBasis) {
    return fnv1a(w.data(), w.size_bytes(), h);
}

// What an entry is made from: the layout's version, SPIRV-Tools' (its passes may change with
// it), the module and the values.
uint64_t key_of(std::span<const uint32_t> spirv, const std::vector<uint32_t>& values) {
    uint64_t h = fnv1a(&kFormat, sizeof kFormat);
    const char* tools = spvSoftwareVersionString();
    h = fnv1a(tools, std::strlen(tools), h);
    h = words_hash(spirv, h);
    return words_hash(values, h);
}

std::string hex(uint64_t v) {
    static const char digits[] = "0123456789abcdef";
    std::string s(16, '0');
    for (int i = 15; i >= 0; --i, v >>= 4) s[size_t(i)] = digits[v & 15u];
    return s;
}

void put64(std::vector<uint32_t>& out, uint64_t v) {
    out.push_back(uint32_t(v));
    out.push_back(uint32_t(v >> 32));
}

uint64_t get64(const std::vector<uint32_t>& w, size_t i) {
    return uint64_t(w[i]) | uint64_t(w[i + 1]) << 32;
}

std::vector<uint32_t> read_words(const fs::path& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return {};
    const std::streamoff bytes = in.tellg();
    if (bytes <= 0 || bytes % 4 != 0) return {};
    std::vector<uint32_t> w(size_t(bytes) / 4);
    in.seekg(0);
    if (!in.read(reinterpret_cast<char*>(w.data()), bytes)) return {};
    return w;
}

// The frozen module an entry holds, or empty unless every recorded field matches the request
// and the words their checksum.
std::vector<uint32_t> parse_entry(const std::vector<uint32_t>& w, uint64_t key,
                                  std::span<const uint32_t> spirv,
                                  const std::vector<uint32_t>& values) {
    const size_t n = values.size();
    const size_t head = 6 + n + 3; // through the checksum
    if (w.size() < head || w[0] != kMagic || w[1] != kFormat || get64(w, 2) != key ||
        w[4] != spirv.size() || w[5] != n)
        return {};
    if (!std::equal(values.begin(), values.end(), w.begin() + 6)) return {};
    const size_t m = w[6 + n];
    if (m == 0 || w.size() != head + m) return {};
    std::vector<uint32_t> module(w.begin() + long(head), w.end());
    if (words_hash(module) != get64(w, 7 + n)) return {};
    return module;
}

// Leaves at most `keep` entries in `dir`, removing the least recently used (kept ones are
// touched on use, below).
void evict(const fs::path& dir, size_t keep) {
    std::error_code ec;
    std::vector<std::pair<fs::file_time_type, fs::path>> entries;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        if (e.path().extension() != kSuffix) continue;
        const auto t = fs::last_write_time(e.path(), ec);
        if (!ec) entries.emplace_back(t, e.path());
    }
    if (entries.size() <= keep) return;
    std::sort(entries.begin(), entries.end());
    for (size_t i = 0; i + keep < entries.size(); ++i) fs::remove(entries[i].second, ec);
}

// Writes the entry under a name of this process's, then renames it into place, so that a
// process reading the cache meanwhile (another piece of a farm's render) sees all of it or
// none.
void write_entry(const fs::path& dir, const fs::path& path, const std::vector<uint32_t>& w,
                 size_t max_entries) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) return;
    std::random_device rd;
    const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                         std::to_string(rd());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) return;
        out.write(reinterpret_cast<const char*>(w.data()), std::streamsize(w.size() * 4));
        if (!out) {
            out.close();
            fs::remove(tmp, ec);
            return;
        }
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp, ec);
        return;
    }
    evict(dir, max_entries);
}

} // namespace

fs::path kernel_cache_dir() {
    if (const char* v = std::getenv("DRT_KERNEL_CACHE"); v != nullptr && *v != '\0')
        return std::strcmp(v, "0") == 0 ? fs::path() : fs::path(v);
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x != nullptr && *x == '/')
        return fs::path(x) / "drt";
    if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0')
        return fs::path(h) / ".cache" / "drt";
    return {};
}

FrozenKernel frozen_kernel(std::span<const uint32_t> spirv, const std::vector<uint32_t>& values,
                           const fs::path& dir, size_t max_entries) {
    if (dir.empty()) return {freeze_specialization(spirv, values), false};
    const uint64_t key = key_of(spirv, values);
    const fs::path path = dir / (hex(key) + kSuffix);
    std::vector<uint32_t> module = parse_entry(read_words(path), key, spirv, values);
    if (!module.empty()) {
        std::error_code ec; // most recently used now, for evict()
        fs::last_write_time(path, fs::file_time_type::clock::now(), ec);
        return {std::move(module), true};
    }
    module = freeze_specialization(spirv, values);
    if (module.empty()) return {};
    std::vector<uint32_t> entry = {kMagic, kFormat};
    put64(entry, key);
    entry.push_back(uint32_t(spirv.size()));
    entry.push_back(uint32_t(values.size()));
    entry.insert(entry.end(), values.begin(), values.end());
    entry.push_back(uint32_t(module.size()));
    put64(entry, words_hash(module));
    entry.insert(entry.end(), module.begin(), module.end());
    write_entry(dir, path, entry, max_entries);
    return {std::move(module), false};
}

} // namespace drt::vk
