// test_loop_limit.cpp — lavapipe's loop limit (shaders/bindings.glsl, "lavapipe's loop
// limit"): Mesa 22's gallivm stops every loop of an invocation after 65535 iterations in
// total, so a pass that asks one dispatch for thousands of samples runs into it. The kernels
// probe for the limit after each sample, drop the sample it may have cut, and the host
// dispatches the pixels left behind again. These tests run where the device has the limit
// (has_loop_limit) and are skipped, saying so, elsewhere.
#include "helpers.h"

#include <gtest/gtest.h>

namespace drt::test {
namespace {

// A floor lit by a square light above it, one bounce: a few dozen loop iterations a sample.
Scene lit_floor() {
    Scene s;
    s.materials = {diffuse(glm::vec3(0.5f)), emitter(glm::vec3(5.0f))};
    quad(s, glm::vec3(-5, 0, 5), glm::vec3(10, 0, 0), glm::vec3(0, 0, -10), 0);
    quad(s, glm::vec3(-0.5f, 2, -0.5f), glm::vec3(1, 0, 0), glm::vec3(0, 0, 1), 1);
    s.camera = camera_down(glm::vec3(0, 0.5f, 0), 2.0f * std::atan(1.6f));
    return s;
}

RenderSettings small(uint32_t spp, uint32_t sampler) {
    RenderSettings rs;
    rs.width = rs.height = 8;
    rs.spp = spp;
    rs.max_bounces = 1;
    rs.sampler = sampler;
    return rs;
}

// Every pixel's sample count, from the accumulation buffer's fourth channel.
std::vector<float> counts(Renderer& r) {
    std::vector<float> n;
    for (const FilmPixel& p : r.film()) n.push_back(float(p.count.x));
    return n;
}

TEST(LoopLimit, ALongPassIsDispatchedAgainUntilEverySampleIsIn) {
    if (!has_loop_limit(context())) GTEST_SKIP() << "this device has no loop limit";
    // 4096 samples of every pixel in one pass: about 30 loop iterations a sample, so one
    // invocation cannot finish them within 65535 and the pass takes several rounds. (Once, when
    // nothing handled the limit, this image came out at half brightness.) It must equal 64
    // passes of 64 samples bit for bit, with every pixel's count exactly 4096.
    Scene s = lit_floor();
    FlatScene flat = flatten(s);
    for (uint32_t sampler : {gpu::SAMPLER_JITTERED, gpu::SAMPLER_SOBOL}) {
        RenderSettings rs = small(4096, sampler);
        std::unique_ptr<Renderer> one = make_renderer(context(), s, flat, rs);
        const uint32_t all_rows[] = {0};
        one->render_bands(0, 4096, all_rows, gpu::WORKGROUP_SIZE_Y);
        EXPECT_GT(one->repeated_rounds(), 0u) << "the pass never reached the limit";
        EXPECT_EQ(one->cut_samples(), 0u);
        for (float n : counts(*one)) ASSERT_EQ(n, 4096.0f);
        std::unique_ptr<Renderer> many = make_renderer(context(), s, flat, rs);
        for (uint32_t k = 0; k < 64; ++k) many->render_bands(64 * k, 64, all_rows, 8);
        EXPECT_TRUE(one->image() == many->image()) << "one pass and 64 differ";
    }
    EXPECT_EQ(vk::Context::validation_messages(), 0);
}

TEST(LoopLimit, SamplesThatAloneReachTheLimitAreKeptAndCounted) {
    if (!has_loop_limit(context())) GTEST_SKIP() << "this device has no loop limit";
    // A probe asked for 2^32 - 1 iterations runs into the limit itself, so every sample looks
    // cut short, as one would whose own path needs more than 65535 iterations. The renderer
    // must still finish (a round in which no pixel finished a sample keeps each pixel's first
    // one), count each kept sample as cut and warn; the samples were in fact whole, so the
    // image equals a normal render's.
    Scene s = lit_floor();
    FlatScene flat = flatten(s);
    RenderSettings rs = small(4, gpu::SAMPLER_JITTERED);
    gpu::SceneGlobals g = make_globals(s, flat, rs);
    g.loop_probe = 0xffffffffu;
    Renderer cut(context(), flat, g, rs);
    cut.render(rs.spp);
    EXPECT_EQ(cut.samples_done(), 4u);
    EXPECT_EQ(cut.cut_samples(), 4u * 64u);
    EXPECT_GE(cut.repeated_rounds(), 4u);
    for (float n : counts(cut)) ASSERT_EQ(n, 4.0f);
    std::unique_ptr<Renderer> normal = make_renderer(context(), s, flat, rs);
    normal->render(rs.spp);
    EXPECT_EQ(normal->cut_samples(), 0u);
    EXPECT_TRUE(cut.image() == normal->image()) << "the kept samples are not the samples";
    EXPECT_EQ(vk::Context::validation_messages(), 0);
}

TEST(LoopLimit, WhereNoneIsAssumedALongPassLosesNothing) {
    if (has_loop_limit(context())) GTEST_SKIP() << "this device has the loop limit";
    // The other side of the rule (driver_has_loop_limit): on a device where the kernels compile
    // the probe out (a GPU, lavapipe from Mesa 25 on) the same 4096-sample pass must still put
    // every sample in, in one round, and equal 64 passes of 64 bit for bit. Were the rule
    // wrong for this driver, the counts would fall short.
    Scene s = lit_floor();
    FlatScene flat = flatten(s);
    RenderSettings rs = small(4096, gpu::SAMPLER_JITTERED);
    std::unique_ptr<Renderer> one = make_renderer(context(), s, flat, rs);
    const uint32_t all_rows[] = {0};
    one->render_bands(0, 4096, all_rows, gpu::WORKGROUP_SIZE_Y);
    EXPECT_EQ(one->repeated_rounds(), 0u);
    for (float n : counts(*one)) ASSERT_EQ(n, 4096.0f);
    std::unique_ptr<Renderer> many = make_renderer(context(), s, flat, rs);
    for (uint32_t k = 0; k < 64; ++k) many->render_bands(64 * k, 64, all_rows, 8);
    EXPECT_TRUE(one->image() == many->image()) << "one pass and 64 differ";
    EXPECT_EQ(vk::Context::validation_messages(), 0);
}

TEST(LoopLimitRule, FollowsTheDriver) {
    // Mesa 22.3.6 (Debian 12) has the limit; 25.0.7 (bookworm-backports) does not; a GPU never;
    // a CPU driver drt does not know, or a version it cannot read, is assumed to have it.
    const auto cpu = VK_PHYSICAL_DEVICE_TYPE_CPU;
    const auto lvp = VK_DRIVER_ID_MESA_LLVMPIPE;
    EXPECT_TRUE(driver_has_loop_limit(cpu, lvp, "Mesa 22.3.6"));
    EXPECT_TRUE(driver_has_loop_limit(cpu, lvp, "Mesa 24.2.8-1"));
    EXPECT_FALSE(driver_has_loop_limit(cpu, lvp, "Mesa 25.0.7-2~bpo12+1"));
    EXPECT_FALSE(driver_has_loop_limit(cpu, lvp, "Mesa 26.1.0"));
    EXPECT_TRUE(driver_has_loop_limit(cpu, lvp, "llvmpipe"));
    EXPECT_TRUE(driver_has_loop_limit(cpu, lvp, ""));
    EXPECT_TRUE(driver_has_loop_limit(cpu, VkDriverId(0), "Mesa 25.0.7"));
    EXPECT_FALSE(driver_has_loop_limit(VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU,
                                       VK_DRIVER_ID_NVIDIA_PROPRIETARY, "565.57.01"));
}

} // namespace
} // namespace drt::test
