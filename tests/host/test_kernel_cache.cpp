// test_kernel_cache.cpp — frozen kernels kept on disk (host/vk/kernel_cache.h): a second call
// with the same module and values reads the first one's entry and gets exactly the module
// freeze_specialization makes; other values make another entry; a damaged or foreign entry is
// never used but frozen and written anew; a directory that cannot be written costs only the
// cache; the least recently used entries go beyond the limit; DRT_KERNEL_CACHE picks the
// directory or turns the cache off.
#include "render/features.h"
#include "temp_dir.h"
#include "vk/kernel_cache.h"
#include "vk/specialize.h"

#include "render_spv.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace drt {
namespace {
namespace fs = std::filesystem;

const std::span<const uint32_t> kRender(render_spv, sizeof(render_spv) / sizeof(uint32_t));

std::vector<uint32_t> values(uint32_t features, uint32_t strata = 4) {
    std::vector<uint32_t> v(gpu::SPEC_RENDER_COUNT);
    v[gpu::SPEC_FEATURES] = features;
    v[gpu::SPEC_SAMPLER] = gpu::SAMPLER_JITTERED;
    v[gpu::SPEC_LIGHT_SAMPLES] = 1;
    v[gpu::SPEC_LOOP_LIMITED] = 1;
    v[gpu::SPEC_STRATA_X] = strata;
    v[gpu::SPEC_STRATA_Y] = strata;
    return v;
}

const uint32_t kCornell = gpu::FEATURE_AREA_LIGHTS | gpu::FEATURE_SPHERES | gpu::FEATURE_METAL |
                          gpu::FEATURE_SPHERE_LIST;

std::vector<fs::path> entries(const fs::path& dir) {
    std::vector<fs::path> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) out.push_back(e.path());
    return out;
}

// A fresh, empty directory of this test's.
fs::path fresh_dir(const std::string& name) {
    fs::path d = test::temp_dir("kernel_cache") / name;
    fs::remove_all(d);
    return d;
}

TEST(KernelCache, TheSecondCallReadsWhatTheFirstFroze) {
    const fs::path dir = fresh_dir("hit");
    const std::vector<uint32_t> expected = vk::freeze_specialization(kRender, values(kCornell));
    ASSERT_FALSE(expected.empty());

    vk::FrozenKernel first = vk::frozen_kernel(kRender, values(kCornell), dir);
    EXPECT_FALSE(first.cached);
    EXPECT_EQ(first.words, expected);
    ASSERT_EQ(entries(dir).size(), 1u); // one entry, no temporary left behind

    vk::FrozenKernel second = vk::frozen_kernel(kRender, values(kCornell), dir);
    EXPECT_TRUE(second.cached);
    EXPECT_EQ(second.words, expected);

    // Other values (another epoch, other features) are another kernel: frozen, not read.
    vk::FrozenKernel other = vk::frozen_kernel(kRender, values(kCornell, 8), dir);
    EXPECT_FALSE(other.cached);
    EXPECT_EQ(other.words, vk::freeze_specialization(kRender, values(kCornell, 8)));
    EXPECT_NE(other.words, expected);
    EXPECT_EQ(entries(dir).size(), 2u);
    EXPECT_TRUE(vk::frozen_kernel(kRender, values(kCornell, 8), dir).cached);
    EXPECT_TRUE(vk::frozen_kernel(kRender, values(kCornell), dir).cached);
}

TEST(KernelCache, ADamagedEntryIsFrozenAnew) {
    const fs::path dir = fresh_dir("damaged");
    const std::vector<uint32_t> expected = vk::freeze_specialization(kRender, values(0u));
    ASSERT_FALSE(vk::frozen_kernel(kRender, values(0u), dir).cached);
    ASSERT_EQ(entries(dir).size(), 1u);
    const fs::path entry = entries(dir)[0];
    const uintmax_t size = fs::file_size(entry);

    // Each damage in turn: a flipped bit in the module, one in the recorded values, the file
    // cut short, the file empty. None may be used; each time the entry is written again whole.
    const std::vector<std::pair<std::string, std::streamoff>> flips = {
        {"a bit of the module", std::streamoff(size) - 400}, {"a recorded value", 6 * 4}};
    for (const auto& [what, offset] : flips) {
        SCOPED_TRACE(what);
        {
            std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
            f.seekg(offset);
            char c = 0;
            f.read(&c, 1);
            c = char(c ^ 0x10);
            f.seekp(offset);
            f.write(&c, 1);
        }
        vk::FrozenKernel k = vk::frozen_kernel(kRender, values(0u), dir);
        EXPECT_FALSE(k.cached);
        EXPECT_EQ(k.words, expected);
        EXPECT_TRUE(vk::frozen_kernel(kRender, values(0u), dir).cached); // mended
    }
    for (uintmax_t cut : {size - 4, uintmax_t(0)}) {
        SCOPED_TRACE("cut to " + std::to_string(cut) + " bytes");
        fs::resize_file(entry, cut);
        vk::FrozenKernel k = vk::frozen_kernel(kRender, values(0u), dir);
        EXPECT_FALSE(k.cached);
        EXPECT_EQ(k.words, expected);
        EXPECT_EQ(fs::file_size(entry), size);
    }

    // An entry made for other values, renamed to this request's name, is not taken for it.
    const fs::path foreign = fresh_dir("foreign");
    vk::frozen_kernel(kRender, values(kCornell), foreign);
    ASSERT_EQ(entries(foreign).size(), 1u);
    fs::copy_file(entries(foreign)[0], entry, fs::copy_options::overwrite_existing);
    vk::FrozenKernel k = vk::frozen_kernel(kRender, values(0u), dir);
    EXPECT_FALSE(k.cached);
    EXPECT_EQ(k.words, expected);
}

TEST(KernelCache, ADirectoryThatCannotBeWrittenCostsOnlyTheCache) {
    // A path below a regular file can be neither made nor written, even by root.
    const fs::path file = test::temp_dir("kernel_cache") / "a_file";
    std::ofstream(file) << "not a directory";
    const fs::path dir = file / "cache";
    const std::vector<uint32_t> expected = vk::freeze_specialization(kRender, values(kCornell));
    for (int i = 0; i < 2; ++i) {
        vk::FrozenKernel k = vk::frozen_kernel(kRender, values(kCornell), dir);
        EXPECT_FALSE(k.cached);
        EXPECT_EQ(k.words, expected);
    }
    // No directory is no cache.
    vk::FrozenKernel none = vk::frozen_kernel(kRender, values(kCornell), fs::path());
    EXPECT_FALSE(none.cached);
    EXPECT_EQ(none.words, expected);
}

TEST(KernelCache, TheLeastRecentlyUsedEntriesGoFirst) {
    const fs::path dir = fresh_dir("evict");
    const size_t keep = 2;
    // Epochs 1, 2, 3 in turn, with epoch 1 used again before 3 is made: 2 is then the least
    // recently used, and goes.
    vk::frozen_kernel(kRender, values(0u, 1), dir, keep);
    vk::frozen_kernel(kRender, values(0u, 2), dir, keep);
    EXPECT_TRUE(vk::frozen_kernel(kRender, values(0u, 1), dir, keep).cached);
    vk::frozen_kernel(kRender, values(0u, 3), dir, keep);
    EXPECT_EQ(entries(dir).size(), keep);
    EXPECT_TRUE(vk::frozen_kernel(kRender, values(0u, 1), dir, keep).cached);
    EXPECT_TRUE(vk::frozen_kernel(kRender, values(0u, 3), dir, keep).cached);
    EXPECT_FALSE(vk::frozen_kernel(kRender, values(0u, 2), dir, keep).cached);
}

// Sets an environment variable for a scope, restoring the one before.
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        if (value) ::setenv(name, value, 1);
        else ::unsetenv(name);
    }
    ~ScopedEnv() {
        if (old_) ::setenv(name_, old_->c_str(), 1);
        else ::unsetenv(name_);
    }

  private:
    const char* name_;
    std::optional<std::string> old_;
};

TEST(KernelCache, TheEnvironmentPicksTheDirectory) {
    ScopedEnv home("HOME", "/home/someone");
    {
        ScopedEnv cache("DRT_KERNEL_CACHE", "/var/cache/drt-kernels");
        EXPECT_EQ(vk::kernel_cache_dir(), fs::path("/var/cache/drt-kernels"));
    }
    {
        ScopedEnv cache("DRT_KERNEL_CACHE", "0");
        EXPECT_TRUE(vk::kernel_cache_dir().empty());
    }
    ScopedEnv cache("DRT_KERNEL_CACHE", nullptr);
    {
        ScopedEnv xdg("XDG_CACHE_HOME", "/tmp/xdg");
        EXPECT_EQ(vk::kernel_cache_dir(), fs::path("/tmp/xdg/drt"));
    }
    {
        // The XDG base directory specification: a relative path is invalid and ignored.
        ScopedEnv xdg("XDG_CACHE_HOME", "relative");
        EXPECT_EQ(vk::kernel_cache_dir(), fs::path("/home/someone/.cache/drt"));
    }
    ScopedEnv xdg("XDG_CACHE_HOME", nullptr);
    EXPECT_EQ(vk::kernel_cache_dir(), fs::path("/home/someone/.cache/drt"));
    ScopedEnv no_home("HOME", nullptr);
    EXPECT_TRUE(vk::kernel_cache_dir().empty());
}

} // namespace
} // namespace drt
