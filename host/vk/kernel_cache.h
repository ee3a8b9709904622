// kernel_cache.h — frozen kernels (specialize.h) kept on disk between processes. Freezing the
// render kernel's constants runs SPIRV-Tools over the whole module, about 0.06 s of every
// process on lavapipe: a twentieth of a race-sized furnace render, and of every test that makes a
// pipeline. The result depends on nothing but the module, the values and SPIRV-Tools, so a
// process that froze it once leaves it for the next, as Mesa's shader cache keeps what llvmpipe
// compiled from it and Dr.Jit its kernels.
//
// An entry is a file named for a hash of what it was made from; it records that in full and a
// checksum of its words, and is used only when all of it matches, so a truncated, stale or
// foreign file costs a freeze and is written anew. The cache is best effort: a directory that
// cannot be made, read or written never fails a render.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace drt::vk {

// Where frozen kernels are kept: the directory $DRT_KERNEL_CACHE names (the value 0: nowhere,
// the cache is off), else $XDG_CACHE_HOME/drt, else $HOME/.cache/drt. Empty when off or when no
// home is known.
std::filesystem::path kernel_cache_dir();

// How many entries a directory keeps: on writing one more, the least recently used beyond this
// are removed (about 100 KiB each for the render kernel).
constexpr size_t KERNEL_CACHE_ENTRIES = 256;

struct FrozenKernel {
    std::vector<uint32_t> words; // freeze_specialization's result; empty where it failed
    bool cached = false;         // read from the cache rather than frozen by this call
};

// freeze_specialization(spirv, values), taken from `dir` where an earlier call left the same
// module frozen with the same values, else frozen and left there. An empty `dir` is no cache.
FrozenKernel frozen_kernel(std::span<const uint32_t> spirv, const std::vector<uint32_t>& values,
                           const std::filesystem::path& dir,
                           size_t max_entries = KERNEL_CACHE_ENTRIES);

} // namespace drt::vk
