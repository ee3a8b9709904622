// specialize.cpp — specialisation constants frozen into a SPIR-V module (specialize.h).
#include "vk/specialize.h"

#include <spirv-tools/optimizer.hpp>

#include <cstdlib>
#include <cstring>
#include <unordered_map>

namespace drt::vk {
namespace {

// SPIR-V 1.x, section 3: a 5-word header, then instructions whose first word is
// (word count << 16) | opcode.
constexpr size_t kHeaderWords = 5;
constexpr uint32_t kOpDecorate = 71;
constexpr uint32_t kOpSpecConstantTrue = 48;
constexpr uint32_t kOpSpecConstantFalse = 49;
constexpr uint32_t kOpSpecConstant = 50;
constexpr uint32_t kDecorationSpecId = 1;

} // namespace

std::vector<uint32_t> freeze_specialization(std::span<const uint32_t> spirv,
                                            const std::vector<uint32_t>& values) {
    std::vector<uint32_t> m(spirv.begin(), spirv.end());
    if (m.size() <= kHeaderWords) return {};
    // Which result id carries which SpecId, then each such constant's default becomes its
    // value: written into the module by hand, so that a bool takes exactly values[i] != 0.
    std::unordered_map<uint32_t, uint32_t> spec_id;
    for (size_t i = kHeaderWords; i < m.size(); i += m[i] >> 16) {
        const uint32_t count = m[i] >> 16, op = m[i] & 0xffffu;
        if (count == 0 || i + count > m.size()) return {};
        if (op == kOpDecorate && count == 4 && m[i + 2] == kDecorationSpecId)
            spec_id[m[i + 1]] = m[i + 3];
    }
    for (size_t i = kHeaderWords; i < m.size(); i += m[i] >> 16) {
        const uint32_t count = m[i] >> 16, op = m[i] & 0xffffu;
        const bool is_bool = op == kOpSpecConstantTrue || op == kOpSpecConstantFalse;
        if (!(is_bool && count == 3) && !(op == kOpSpecConstant && count == 4)) continue;
        const auto it = spec_id.find(m[i + 2]);
        if (it == spec_id.end() || it->second >= values.size()) continue;
        const uint32_t v = values[it->second];
        if (is_bool) m[i] = (count << 16) | (v != 0 ? kOpSpecConstantTrue : kOpSpecConstantFalse);
        else m[i + 3] = v; // a 32-bit scalar: drt's constants are all uint or bool
    }
    spvtools::Optimizer opt(SPV_ENV_VULKAN_1_1);
    opt.SetMessageConsumer([](spv_message_level_t, const char*, const spv_position_t&,
                              const char*) {});
    // No inlining or loop passes: those reshape the code lavapipe runs (spirv-opt -O made the
    // kernel 13-19 % slower); these only take away what the constants make unreachable.
    opt.RegisterPass(spvtools::CreateFreezeSpecConstantValuePass())
        .RegisterPass(spvtools::CreateFoldSpecConstantOpAndCompositePass())
        .RegisterPass(spvtools::CreateCCPPass())
        .RegisterPass(spvtools::CreateDeadBranchElimPass())
        .RegisterPass(spvtools::CreateAggressiveDCEPass())
        .RegisterPass(spvtools::CreateEliminateDeadFunctionsPass())
        .RegisterPass(spvtools::CreateBlockMergePass());
    spvtools::OptimizerOptions options;
    options.set_run_validator(false); // the validation layer checks the module in the tests
    std::vector<uint32_t> out;
    if (!opt.Run(m.data(), m.size(), &out, options)) return {};
    return out;
}

bool freezing_specialization() {
    const char* v = std::getenv("DRT_FREEZE_SPECIALIZATION");
    return v == nullptr || std::strcmp(v, "0") != 0;
}

} // namespace drt::vk
