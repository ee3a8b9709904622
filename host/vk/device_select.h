// device_select.h — which Vulkan device drt renders on. --device SUBSTRING (or DRT_DEVICE)
// picks by name. Otherwise the GPU a batch system bound to the process: Slurm's --gpus sets
// CUDA_VISIBLE_DEVICES (NVIDIA), ROCR_VISIBLE_DEVICES (AMD) and GPU_DEVICE_ORDINAL, which
// Vulkan reads none of, so drt does: the first entry, an index among the GPUs in PCI bus order
// (CUDA's numbering with CUDA_DEVICE_ORDER=PCI_BUS_ID) or a GPU-UUID (NVIDIA's Vulkan
// deviceUUID is CUDA's). Otherwise the best: a discrete GPU, integrated, virtual, then CPU.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace drt::vk {

// What the choice needs to know of a device.
struct DeviceFacts {
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    bool usable = false;                        // Vulkan 1.1 and a fitting queue
    std::optional<std::array<uint32_t, 4>> pci; // domain, bus, device, function
    std::array<uint8_t, VK_UUID_SIZE> uuid{};
};

// The batch system's GPU binding: the first of the variables above that is set.
struct GpuBinding {
    std::string variable; // e.g. "CUDA_VISIBLE_DEVICES"
    std::string value;
};
std::optional<GpuBinding> gpu_binding(const std::function<const char*(const char*)>& getenv);

struct DeviceChoice {
    int index = -1;      // into the facts; -1: none (error says why)
    std::string error;   // for --device or a binding that names no device
    std::string warning; // a binding that could not be followed, and what was taken instead
};

// `want`: the --device / DRT_DEVICE substring (case-insensitive), empty for none.
DeviceChoice choose_device(const std::vector<DeviceFacts>& devices, const std::string& want,
                           const std::optional<GpuBinding>& binding);

} // namespace drt::vk
