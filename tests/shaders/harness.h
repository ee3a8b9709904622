// harness.h — runs a test compute kernel on the Vulkan device. A test kernel includes the
// renderer's own GLSL (bindings.glsl and whatever it tests), reads cases from binding
// BINDING_COUNT and writes results to BINDING_COUNT + 1, one invocation per result; the scene
// bindings hold a FlatScene uploaded exactly as the renderer uploads it. Validation layers are
// on; every test checks that no validation message appeared.
#pragma once

#include "render/bindings.h"
#include "render/features.h"
#include "render/renderer.h"
#include "vk/context.h"
#include "vk/pipeline.h"

#include <cstring>
#include <gtest/gtest.h>
#include <span>
#include <vector>

namespace drt::test {

// The process-wide context with validation on.
vk::Context& context();

struct KernelRun {
    std::span<const uint32_t> spirv;
    const void* cases = nullptr;
    size_t cases_bytes = 0;
    size_t results_bytes = 0;
    uint32_t invocations = 0;        // the kernel's push constant `count`, too
    const FlatScene* scene = nullptr; // null: an empty scene
    gpu::SceneGlobals globals{};
    std::vector<uint32_t> specialization; // FEATURES, SAMPLER; default from the scene
};

// Runs the kernel (workgroups of 64) and returns the results buffer.
std::vector<uint8_t> run_kernel(const KernelRun& run);

template <typename Result, typename Case>
std::vector<Result> run_cases(std::span<const uint32_t> spirv, const std::vector<Case>& cases,
                              size_t results, const FlatScene* scene = nullptr,
                              gpu::SceneGlobals globals = {},
                              std::vector<uint32_t> specialization = {}) {
    KernelRun r;
    r.spirv = spirv;
    r.cases = cases.data();
    r.cases_bytes = cases.size() * sizeof(Case);
    r.results_bytes = results * sizeof(Result);
    r.invocations = static_cast<uint32_t>(results);
    r.scene = scene;
    r.globals = globals;
    r.specialization = std::move(specialization);
    std::vector<uint8_t> bytes = run_kernel(r);
    std::vector<Result> out(results);
    std::memcpy(out.data(), bytes.data(), results * sizeof(Result));
    return out;
}

#define DRT_SPIRV(name) std::span<const uint32_t>(name, sizeof(name) / sizeof(uint32_t))

} // namespace drt::test
