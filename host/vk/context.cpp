// context.cpp — instance, validation messenger, the devices' facts for the device choice
// (device_select.cpp) and the compute queue.
#include "vk/context.h"

#include "error.h"
#include "vk/device_select.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace drt::vk {

std::atomic<int> Context::messages_{0};

void check(VkResult result, const char* what) {
    if (result == VK_SUCCESS) return;
    std::string reason = result == VK_ERROR_OUT_OF_DEVICE_MEMORY ? "out of device memory"
                         : result == VK_ERROR_OUT_OF_HOST_MEMORY ? "out of host memory"
                         : result == VK_ERROR_DEVICE_LOST        ? "device lost"
                         : result == VK_ERROR_INITIALIZATION_FAILED
                             ? "initialization failed (is a Vulkan driver installed?)"
                             : "VkResult " + std::to_string(static_cast<int>(result));
    throw Error(std::string(what) + " failed: " + reason);
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void*) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        messages_++;
        std::fprintf(stderr, "drt: validation: %s\n", data->pMessage);
    }
    return VK_FALSE;
}

static bool env_flag(const char* name) {
    const char* v = std::getenv(name);
    return v && *v && std::strcmp(v, "0") != 0;
}

static bool layer_has_extension(const char* layer, const char* extension) {
    uint32_t n = 0;
    vkEnumerateInstanceExtensionProperties(layer, &n, nullptr);
    std::vector<VkExtensionProperties> ext(n);
    vkEnumerateInstanceExtensionProperties(layer, &n, ext.data());
    for (auto& e : ext)
        if (std::strcmp(e.extensionName, extension) == 0) return true;
    return false;
}

static bool has_layer(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

Context::Context(const ContextOptions& options) {
    validation = options.validation || env_flag("DRT_VALIDATION");
    const char* layer = "VK_LAYER_KHRONOS_validation";
    if (validation && !has_layer(layer))
        throw Error("validation requested but VK_LAYER_KHRONOS_validation is not installed "
                    "(apt-get install vulkan-validationlayers)");

    std::vector<const char*> extensions;
    for (auto& e : options.instance_extensions)
        extensions.push_back(e.c_str());
    if (validation) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "drt";
    app.apiVersion = VK_API_VERSION_1_1;
    VkDebugUtilsMessengerCreateInfoEXT messenger_info{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger_info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                     VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger_info.pfnUserCallback = on_message;

    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pApplicationInfo = &app;
    ici.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    ici.ppEnabledExtensionNames = extensions.data();
    const VkValidationFeatureEnableEXT sync = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &sync;
    if (validation) {
        ici.enabledLayerCount = 1;
        ici.ppEnabledLayerNames = &layer;
        ici.pNext = &messenger_info; // also reports problems of vkCreate/DestroyInstance
        if (options.synchronization_validation) {
            if (!layer_has_extension(layer, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME))
                throw Error("synchronization validation requested but the validation layer "
                            "has no VK_EXT_validation_features");
            extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
            ici.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
            ici.ppEnabledExtensionNames = extensions.data();
            features.pNext = &messenger_info;
            ici.pNext = &features;
        }
    }
    check(vkCreateInstance(&ici, nullptr, &instance), "vkCreateInstance");
    if (validation) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
        check(create(instance, &messenger_info, nullptr, &messenger_), "debug messenger");
    }
    if (options.make_surface) surface = options.make_surface(instance);

    uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    if (devices.empty())
        throw Error("no Vulkan device found (apt-get install mesa-vulkan-drivers)");

    // The facts of every device and its queue family (device_select.h chooses).
    std::vector<DeviceFacts> facts(devices.size());
    std::vector<uint32_t> families(devices.size(), 0);
    for (size_t i = 0; i < devices.size(); ++i) {
        VkPhysicalDevice d = devices[i];
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(d, &p);
        DeviceFacts& f = facts[i];
        f.name = p.deviceName;
        f.type = p.deviceType;
        uint32_t nq = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(d, &nq, nullptr);
        std::vector<VkQueueFamilyProperties> queues(nq);
        vkGetPhysicalDeviceQueueFamilyProperties(d, &nq, queues.data());
        for (uint32_t q = 0; q < nq && !f.usable; ++q) {
            if (!(queues[q].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
            VkBool32 present = VK_TRUE;
            if (surface) vkGetPhysicalDeviceSurfaceSupportKHR(d, q, surface, &present);
            if (!present) continue;
            f.usable = p.apiVersion >= VK_API_VERSION_1_1;
            families[i] = q;
        }
        if (p.apiVersion < VK_API_VERSION_1_1) continue;
        // The UUID (core 1.1) and, where the driver offers VK_EXT_pci_bus_info, the PCI address.
        uint32_t ne = 0;
        vkEnumerateDeviceExtensionProperties(d, nullptr, &ne, nullptr);
        std::vector<VkExtensionProperties> ext(ne);
        vkEnumerateDeviceExtensionProperties(d, nullptr, &ne, ext.data());
        const bool has_pci = std::any_of(ext.begin(), ext.end(), [](const auto& e) {
            return std::strcmp(e.extensionName, VK_EXT_PCI_BUS_INFO_EXTENSION_NAME) == 0;
        });
        VkPhysicalDevicePCIBusInfoPropertiesEXT pci{
            VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PCI_BUS_INFO_PROPERTIES_EXT};
        VkPhysicalDeviceIDProperties id{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ID_PROPERTIES};
        if (has_pci) id.pNext = &pci;
        VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
        p2.pNext = &id;
        vkGetPhysicalDeviceProperties2(d, &p2);
        std::copy(std::begin(id.deviceUUID), std::end(id.deviceUUID), f.uuid.begin());
        if (has_pci) f.pci = {pci.pciDomain, pci.pciBus, pci.pciDevice, pci.pciFunction};
    }
    std::string want = options.device;
    if (want.empty() && std::getenv("DRT_DEVICE")) want = std::getenv("DRT_DEVICE");
    const DeviceChoice choice =
        choose_device(facts, want, gpu_binding([](const char* v) { return std::getenv(v); }));
    if (!choice.warning.empty()) std::fprintf(stderr, "drt: warning: %s\n", choice.warning.c_str());
    if (choice.index < 0) {
        if (!choice.error.empty()) throw Error(choice.error);
        std::string names;
        for (const auto& f : facts)
            names += (names.empty() ? "" : ", ") + f.name;
        throw Error(std::string("no Vulkan 1.1 device with a compute queue") +
                    (surface ? " that can present to the window" : "") + " (devices: " + names +
                    ")");
    }
    physical = devices[size_t(choice.index)];
    queue_family = families[size_t(choice.index)];
    vkGetPhysicalDeviceProperties(physical, &properties);
    {
        uint32_t nq = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &nq, nullptr);
        std::vector<VkQueueFamilyProperties> queues(nq);
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &nq, queues.data());
        timestamp_period_ =
            queues[queue_family].timestampValidBits ? properties.limits.timestampPeriod : 0.0;
    }
    vkGetPhysicalDeviceMemoryProperties(physical, &memory);
    {
        uint32_t n = 0;
        vkEnumerateDeviceExtensionProperties(physical, nullptr, &n, nullptr);
        std::vector<VkExtensionProperties> ext(n);
        vkEnumerateDeviceExtensionProperties(physical, nullptr, &n, ext.data());
        const bool has_driver = properties.apiVersion >= VK_API_VERSION_1_2 ||
                                std::any_of(ext.begin(), ext.end(), [](const auto& e) {
                                    return std::strcmp(e.extensionName,
                                                       VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME) == 0;
                                });
        if (has_driver) {
            VkPhysicalDeviceDriverProperties dp{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
            VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
            p2.pNext = &dp;
            vkGetPhysicalDeviceProperties2(physical, &p2);
            driver_id = dp.driverID;
            driver_info = dp.driverInfo;
        }
    }

    float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = queue_family;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    std::vector<const char*> dev_ext;
    for (auto& e : options.device_extensions)
        dev_ext.push_back(e.c_str());
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = static_cast<uint32_t>(dev_ext.size());
    dci.ppEnabledExtensionNames = dev_ext.data();
    check(vkCreateDevice(physical, &dci, nullptr, &device), "vkCreateDevice");
    vkGetDeviceQueue(device, queue_family, 0, &queue);

    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = queue_family;
    check(vkCreateCommandPool(device, &pci, nullptr, &command_pool), "vkCreateCommandPool");
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    check(vkCreateFence(device, &fci, nullptr, &fence_), "vkCreateFence");
}

Context::~Context() {
    if (device) {
        vkDeviceWaitIdle(device);
        vkDestroyFence(device, fence_, nullptr);
        vkDestroyCommandPool(device, command_pool, nullptr);
        vkDestroyDevice(device, nullptr);
    }
    if (surface) vkDestroySurfaceKHR(instance, surface, nullptr);
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(instance, messenger_, nullptr);
    }
    if (instance) vkDestroyInstance(instance, nullptr);
}

VkCommandBuffer Context::begin_commands() {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = command_pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    check(vkAllocateCommandBuffers(device, &ai, &cmd), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
    return cmd;
}

void Context::submit_and_wait(VkCommandBuffer cmd) {
    check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    check(vkQueueSubmit(queue, 1, &si, fence_), "vkQueueSubmit");
    check(vkWaitForFences(device, 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    check(vkResetFences(device, 1, &fence_), "vkResetFences");
    vkFreeCommandBuffers(device, command_pool, 1, &cmd);
}

} // namespace drt::vk
