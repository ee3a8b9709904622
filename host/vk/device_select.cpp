// device_select.cpp — the device choice of device_select.h as a pure function of the devices'
// facts, the name asked for and the GPU binding, so it is tested without any GPU.
#include "vk/device_select.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace drt::vk {

namespace {

// Higher is better: discrete GPU, integrated, virtual, then CPU (lavapipe).
int rank(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
        return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
        return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
        return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
        return 1;
    default:
        return 0;
    }
}

bool is_gpu(VkPhysicalDeviceType type) {
    return type == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU ||
           type == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ||
           type == VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

// "GPU-xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx", as nvidia-smi and CUDA write a UUID.
std::string uuid_text(const std::array<uint8_t, VK_UUID_SIZE>& u) {
    std::string s = "gpu-";
    char b[3];
    for (int i = 0; i < 16; ++i) {
        if (i == 4 || i == 6 || i == 8 || i == 10) s += '-';
        std::snprintf(b, sizeof b, "%02x", u[i]);
        s += b;
    }
    return s;
}

std::string names(const std::vector<DeviceFacts>& devices) {
    std::string n;
    for (const DeviceFacts& d : devices)
        n += (n.empty() ? "" : ", ") + d.name;
    return n;
}

} // namespace

std::optional<GpuBinding> gpu_binding(const std::function<const char*(const char*)>& getenv) {
    for (const char* v : {"CUDA_VISIBLE_DEVICES", "ROCR_VISIBLE_DEVICES", "GPU_DEVICE_ORDINAL"}) {
        const char* value = getenv(v);
        if (value && *value) return GpuBinding{v, value};
    }
    return std::nullopt;
}

DeviceChoice choose_device(const std::vector<DeviceFacts>& devices, const std::string& want,
                           const std::optional<GpuBinding>& binding) {
    DeviceChoice c;
    auto best = [&](const std::function<bool(const DeviceFacts&)>& fits) {
        int at = -1;
        for (size_t i = 0; i < devices.size(); ++i)
            if (devices[i].usable && fits(devices[i]) &&
                (at < 0 || rank(devices[i].type) > rank(devices[size_t(at)].type)))
                at = int(i);
        return at;
    };
    if (!want.empty()) {
        c.index = best([&](const DeviceFacts& d) {
            return lower(d.name).find(lower(want)) != std::string::npos;
        });
        if (c.index < 0)
            c.error = "no Vulkan device matches '" + want + "' (devices: " + names(devices) + ")";
        return c;
    }
    // The GPUs in PCI bus order (enumeration order where a driver does not say).
    std::vector<size_t> gpus;
    for (size_t i = 0; i < devices.size(); ++i)
        if (is_gpu(devices[i].type)) gpus.push_back(i);
    std::stable_sort(gpus.begin(), gpus.end(), [&](size_t a, size_t b) {
        return devices[a].pci && devices[b].pci && *devices[a].pci < *devices[b].pci;
    });
    if (binding) {
        const std::string first = binding->value.substr(0, binding->value.find(','));
        const std::string said = binding->variable + "=" + binding->value;
        const bool number = !first.empty() && first.size() < 6 &&
                            std::all_of(first.begin(), first.end(),
                                        [](unsigned char ch) { return std::isdigit(ch); });
        const bool uuid = lower(first).rfind("gpu-", 0) == 0;
        int at = -1;
        if (number && std::stoul(first) < gpus.size()) at = int(gpus[std::stoul(first)]);
        for (size_t g : gpus)
            if (uuid && uuid_text(devices[g].uuid) == lower(first)) at = int(g);
        if (at >= 0 && devices[size_t(at)].usable) {
            c.index = at;
            return c;
        }
        if ((number || uuid) && !gpus.empty()) {
            std::string list;
            for (size_t g : gpus)
                list += (list.empty() ? "" : ", ") + devices[g].name;
            c.error = said + " (the GPU binding) names no usable Vulkan GPU (GPUs in PCI bus " +
                      "order: " + list + "); pick one with --device SUBSTRING";
            return c;
        }
        // A CPU node, an allocation without devices ("NoDevFiles"), a MIG slice, "-1": there
        // is no GPU to follow it to.
        c.warning = said + (gpus.empty() ? " names a GPU, but Vulkan shows none"
                                         : " names no GPU drt can find");
    }
    c.index = best([](const DeviceFacts&) { return true; });
    if (c.index >= 0 && !c.warning.empty())
        c.warning += "; rendering on " + devices[size_t(c.index)].name;
    return c;
}

} // namespace drt::vk
