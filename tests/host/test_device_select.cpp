// The device choice (vk/device_select.h) on made-up device lists, no GPU needed: --device by
// name wins; Slurm's GPU binding (CUDA_VISIBLE_DEVICES, ROCR_VISIBLE_DEVICES,
// GPU_DEVICE_ORDINAL) picks the GPU by its index in PCI bus order or by UUID; a binding with
// no GPU to follow falls back to the best device with a warning; one naming a GPU that is not
// there is an error.
#include "vk/device_select.h"

#include <gtest/gtest.h>
#include <map>

namespace drt::vk::test {
namespace {

DeviceFacts gpu(const char* name, uint32_t bus, uint8_t uuid0) {
    DeviceFacts d;
    d.name = name;
    d.type = VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU;
    d.usable = true;
    d.pci = std::array<uint32_t, 4>{0, bus, 0, 0};
    d.uuid[0] = uuid0;
    return d;
}

DeviceFacts cpu() {
    DeviceFacts d;
    d.name = "llvmpipe";
    d.type = VK_PHYSICAL_DEVICE_TYPE_CPU;
    d.usable = true;
    return d;
}

std::optional<GpuBinding> binding(const char* value) {
    return GpuBinding{"CUDA_VISIBLE_DEVICES", value};
}

// Enumerated out of bus order on purpose: index k is the k-th GPU by PCI bus.
const std::vector<DeviceFacts> node = {cpu(), gpu("NVIDIA H100 (bus 0x81)", 0x81, 0xaa),
                                       gpu("NVIDIA H100 (bus 0x41)", 0x41, 0xbb)};

TEST(DeviceSelect, ByNameFirst) {
    EXPECT_EQ(choose_device(node, "llvm", binding("1")).index, 0);
    EXPECT_EQ(choose_device(node, "0x81", std::nullopt).index, 1);
    DeviceChoice c = choose_device(node, "radeon", std::nullopt);
    EXPECT_EQ(c.index, -1);
    EXPECT_NE(c.error.find("no Vulkan device matches 'radeon'"), std::string::npos) << c.error;
}

TEST(DeviceSelect, WithoutBindingTheBestDevice) {
    DeviceChoice c = choose_device(node, "", std::nullopt);
    EXPECT_EQ(node[size_t(c.index)].type, VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU);
    EXPECT_EQ(choose_device({cpu()}, "", std::nullopt).index, 0);
}

TEST(DeviceSelect, SlurmsBindingByPciOrderOrUuid) {
    EXPECT_EQ(choose_device(node, "", binding("0")).index, 2); // bus 0x41 comes first
    EXPECT_EQ(choose_device(node, "", binding("1,0")).index, 1);
    EXPECT_EQ(choose_device(node, "", binding("GPU-aa000000-0000-0000-0000-000000000000")).index,
              1);
    DeviceChoice c = choose_device(node, "", binding("2"));
    EXPECT_EQ(c.index, -1);
    EXPECT_NE(c.error.find("CUDA_VISIBLE_DEVICES=2 (the GPU binding) names no usable Vulkan GPU"),
              std::string::npos)
        << c.error;
    EXPECT_NE(c.error.find("--device"), std::string::npos) << c.error;
}

TEST(DeviceSelect, ABindingWithNoGpuToFollowWarnsAndFallsBack) {
    DeviceChoice c = choose_device({cpu()}, "", binding("0"));
    EXPECT_EQ(c.index, 0);
    EXPECT_NE(c.warning.find("names a GPU, but Vulkan shows none; rendering on llvmpipe"),
              std::string::npos)
        << c.warning;
    c = choose_device(node, "", binding("NoDevFiles"));
    EXPECT_GE(c.index, 1);
    EXPECT_FALSE(c.warning.empty());
}

TEST(DeviceSelect, TheFirstBindingVariableSetCounts) {
    std::map<std::string, std::string> env = {{"ROCR_VISIBLE_DEVICES", "3"},
                                              {"GPU_DEVICE_ORDINAL", "1"}};
    auto get = [&](const char* v) -> const char* {
        auto it = env.find(v);
        return it == env.end() ? nullptr : it->second.c_str();
    };
    auto b = gpu_binding(get);
    ASSERT_TRUE(b);
    EXPECT_EQ(b->variable, "ROCR_VISIBLE_DEVICES");
    env.emplace("CUDA_VISIBLE_DEVICES", std::string());
    EXPECT_EQ(gpu_binding(get)->variable, "ROCR_VISIBLE_DEVICES"); // empty: not set
    env.at("CUDA_VISIBLE_DEVICES").push_back('0');
    EXPECT_EQ(gpu_binding(get)->variable, "CUDA_VISIBLE_DEVICES");
    env.clear();
    EXPECT_FALSE(gpu_binding(get));
}

} // namespace
} // namespace drt::vk::test
