// test_specialize.cpp — freeze_specialization (host/vk/specialize.h) on drt's own kernels: the
// frozen module is valid SPIR-V for Vulkan 1.1 (SPIRV-Tools' validator, the check the validation
// layer makes at vkCreateShaderModule), keeps no specialisation constant, takes exactly the
// values given, and is smaller the less the scene uses. That it renders the same bits as
// Vulkan's own specialisation is the device test in tests/images/test_validation.cpp.
#include "render/features.h"
#include "vk/specialize.h"

#include "adaptive_spv.h"
#include "render_spv.h"

#include <spirv-tools/libspirv.hpp>

#include <gtest/gtest.h>

#include <random>
#include <span>
#include <string>

namespace drt {
namespace {

const std::span<const uint32_t> kRender(render_spv, sizeof(render_spv) / sizeof(uint32_t));
const std::span<const uint32_t> kAdaptive(adaptive_spv, sizeof(adaptive_spv) / sizeof(uint32_t));

// How many instructions of `opcode` (SPIR-V 1.x: OpDecorate 71 with SpecId 1; OpSpecConstant
// 50, True 48, False 49, Op 52) the module holds.
int count_ops(const std::vector<uint32_t>& m, uint32_t opcode, int decoration = -1) {
    int n = 0;
    for (size_t i = 5; i < m.size() && (m[i] >> 16) > 0; i += m[i] >> 16)
        if ((m[i] & 0xffffu) == opcode && (decoration < 0 || m[i + 2] == uint32_t(decoration)))
            ++n;
    return n;
}

testing::AssertionResult valid(const std::vector<uint32_t>& m) {
    spvtools::SpirvTools tools(SPV_ENV_VULKAN_1_1);
    std::string errors;
    tools.SetMessageConsumer([&](spv_message_level_t, const char*, const spv_position_t&,
                                 const char* message) { errors += std::string(message) + "\n"; });
    if (tools.Validate(m)) return testing::AssertionSuccess();
    return testing::AssertionFailure() << errors;
}

std::vector<uint32_t> render_values(uint32_t features, uint32_t sampler, bool loop_limited,
                                    uint32_t guide_targets = 0) {
    std::vector<uint32_t> v(gpu::SPEC_RENDER_COUNT);
    v[gpu::SPEC_FEATURES] = features;
    v[gpu::SPEC_SAMPLER] = sampler;
    v[gpu::SPEC_LIGHT_SAMPLES] = 1;
    v[gpu::SPEC_LOOP_LIMITED] = loop_limited;
    v[gpu::SPEC_MOTION_POSES] = 0;
    v[gpu::SPEC_STRATA_X] = 4; // 16 spp
    v[gpu::SPEC_STRATA_Y] = 4;
    v[gpu::SPEC_GUIDE_TARGETS] = guide_targets;
    return v;
}

TEST(Specialize, FrozenKernelsAreValidAndKeepNoConstant) {
    const std::vector<uint32_t> original(kRender.begin(), kRender.end());
    ASSERT_TRUE(valid(original));
    ASSERT_EQ(count_ops(original, 71, 1), 8); // the render kernel's eight constants
    // The Cornell box's bits (area lights, spheres, metal, a listed sphere), none, every one,
    // and random sets, with each sampler and loop mode.
    std::vector<uint32_t> sets = {
        gpu::FEATURE_AREA_LIGHTS | gpu::FEATURE_SPHERES | gpu::FEATURE_METAL |
            gpu::FEATURE_SPHERE_LIST,
        0u, ALL_FEATURES, ALL_FEATURES | gpu::FEATURE_SPLIT_TEXELS};
    std::mt19937 rng(5);
    for (int i = 0; i < 4; ++i) sets.push_back(uint32_t(rng()) & ALL_FEATURES);
    for (uint32_t features : sets) {
        for (uint32_t sampler : {gpu::SAMPLER_RANDOM, gpu::SAMPLER_SOBOL, gpu::SAMPLER_JITTERED}) {
            SCOPED_TRACE("features " + std::to_string(features) + " sampler " +
                         std::to_string(sampler));
            // Scenes with spheres guide toward two of them (the checker scene's glass and mirror).
            const uint32_t guide = features & gpu::FEATURE_SPHERES ? 2u : 0u;
            std::vector<uint32_t> m = vk::freeze_specialization(
                kRender, render_values(features, sampler, true, guide));
            ASSERT_FALSE(m.empty());
            EXPECT_TRUE(valid(m));
            EXPECT_EQ(count_ops(m, 71, 1), 0); // no SpecId left
            for (uint32_t op : {48u, 49u, 50u, 52u}) EXPECT_EQ(count_ops(m, op), 0) << op;
        }
    }
    for (uint32_t kernel = 0; kernel <= gpu::ADAPTIVE_ARGS; ++kernel) {
        std::vector<uint32_t> v =
            render_values(ALL_FEATURES, gpu::SAMPLER_ADAPTIVE, false, gpu::GUIDE_TARGETS_MAX);
        v.push_back(kernel); // SPEC_ADAPTIVE_KERNEL
        std::vector<uint32_t> m = vk::freeze_specialization(kAdaptive, v);
        ASSERT_FALSE(m.empty()) << kernel;
        EXPECT_TRUE(valid(m)) << kernel;
        EXPECT_EQ(count_ops(m, 71, 1), 0) << kernel;
    }
}

TEST(Specialize, TheValuesGivenAreTheOnesFrozen) {
    // The same values give the same module; changing any one of them (the bool included, set
    // by hand where SPIRV-Tools' default-value pass would parse a string) gives another.
    const uint32_t f = gpu::FEATURE_AREA_LIGHTS | gpu::FEATURE_GLASS;
    const std::vector<uint32_t> base =
        vk::freeze_specialization(kRender, render_values(f, gpu::SAMPLER_JITTERED, false));
    ASSERT_FALSE(base.empty());
    EXPECT_EQ(base, vk::freeze_specialization(kRender,
                                              render_values(f, gpu::SAMPLER_JITTERED, false)));
    EXPECT_NE(base, vk::freeze_specialization(kRender,
                                              render_values(f, gpu::SAMPLER_JITTERED, true)));
    EXPECT_NE(base, vk::freeze_specialization(kRender,
                                              render_values(f, gpu::SAMPLER_SOBOL, false)));
    EXPECT_NE(base, vk::freeze_specialization(
                        kRender, render_values(f | gpu::FEATURE_METAL, gpu::SAMPLER_JITTERED,
                                               false)));
    std::vector<uint32_t> strata = render_values(f, gpu::SAMPLER_JITTERED, false);
    strata[gpu::SPEC_STRATA_Y] = 8; // 32 spp
    EXPECT_NE(base, vk::freeze_specialization(kRender, strata));
    // A guide target adds the mixture's code (shaders/guiding.glsl); without one it is gone.
    const std::vector<uint32_t> guided =
        vk::freeze_specialization(kRender, render_values(f, gpu::SAMPLER_JITTERED, false, 1u));
    EXPECT_NE(base, guided);
    EXPECT_LT(base.size(), guided.size());
    // What a scene leaves out is gone from the module: a diffuse room's kernel is far smaller
    // than the one with every feature (measured 119 KB against 198 KB unfrozen for the
    // Cornell box's bits).
    const size_t none =
        vk::freeze_specialization(kRender, render_values(0u, gpu::SAMPLER_JITTERED, false)).size();
    const size_t all = vk::freeze_specialization(
                           kRender, render_values(ALL_FEATURES, gpu::SAMPLER_JITTERED, false))
                           .size();
    EXPECT_LT(none, all * 3 / 4) << none << " words against " << all;
    EXPECT_LT(all, kRender.size());
    // Malformed input: no module, the caller specialises through Vulkan instead.
    EXPECT_TRUE(vk::freeze_specialization(kRender.first(3), {}).empty());
    std::vector<uint32_t> broken(kRender.begin(), kRender.end());
    broken[5] = 0; // an instruction of zero words
    EXPECT_TRUE(vk::freeze_specialization(broken, render_values(0u, 2u, false)).empty());
}

} // namespace
} // namespace drt
