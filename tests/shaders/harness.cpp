// harness.cpp — the shader unit test runner (see harness.h).
#include "harness.h"

#include <cstring>

namespace drt::test {

vk::Context& context() {
    static vk::Context ctx(vk::ContextOptions{"", true, {}, {}});
    return ctx;
}

std::vector<uint8_t> run_kernel(const KernelRun& run) {
    vk::Context& ctx = context();
    FlatScene empty;
    if (!run.scene) empty = flatten(Scene{});
    const FlatScene& scene = run.scene ? *run.scene : empty;
    gpu::SceneGlobals g = run.globals;
    if (g.width == 0) g.width = g.height = 1;
    g.num_triangles = static_cast<uint32_t>(scene.triangles.size());
    g.num_spheres = static_cast<uint32_t>(scene.spheres.size());
    g.num_lights = static_cast<uint32_t>(scene.lights.size());
    g.num_punctual = static_cast<uint32_t>(scene.punctual.size());
    g.loop_probe = gpu::LOOP_PROBE_ITERATIONS;

    std::vector<vk::Buffer> buffers = upload_scene(ctx, scene, g);
    vk::Buffer cases(ctx, run.cases_bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "test cases");
    cases.upload(run.cases, run.cases_bytes);
    vk::Buffer results(ctx, run.results_bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "results");

    std::vector<VkDescriptorType> bindings = render_bindings();
    bindings.push_back(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    bindings.push_back(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    std::vector<uint32_t> spec = run.specialization;
    if (spec.empty()) spec = {scene_features(scene, g), gpu::SAMPLER_RANDOM};
    vk::ComputePipeline pipeline(ctx, run.spirv, bindings, sizeof(uint32_t), spec);
    for (uint32_t i = 0; i < gpu::BINDING_COUNT; ++i) pipeline.bind_buffer(i, buffers[i]);
    pipeline.bind_buffer(gpu::BINDING_COUNT, cases);
    pipeline.bind_buffer(gpu::BINDING_COUNT + 1, results);

    VkCommandBuffer cmd = ctx.begin_commands();
    pipeline.dispatch(cmd, &run.invocations, (run.invocations + 63) / 64, 1);
    vk::compute_barrier(cmd);
    ctx.submit_and_wait(cmd);
    std::vector<uint8_t> out(run.results_bytes);
    results.download(out.data(), out.size());
    EXPECT_EQ(vk::Context::validation_messages(), 0) << "Vulkan validation messages";
    return out;
}

} // namespace drt::test
