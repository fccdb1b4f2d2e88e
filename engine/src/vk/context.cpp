// Instance, messenger, device choice and logical device creation.
#include "vk/context.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "vk/check.h"
#include "vk/faults.h"

namespace penumbra::vk {

namespace {

std::atomic<size_t> g_processMessages{0};

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr const char* kRequiredDeviceExtensions[] = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
// glslang emits LocalSizeId for constant workgroup sizes: maintenance4.
constexpr HostFeatureSet kRequiredFeatures{true, true, true, true, true};

struct RequiredFormat {
    VkFormat format;
    VkFormatFeatureFlags features;
    const char* what;
};
constexpr RequiredFormat kRequiredFormats[] = {
    {VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT,
     "rgba32f storage+attachment"},
    {VK_FORMAT_R8G8B8A8_SRGB, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT, "rgba8 sRGB attachment"},
    {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT, "rgba8 UNORM attachment"},
    {VK_FORMAT_D32_SFLOAT, VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT, "d32f depth attachment"},
};

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                         VkDebugUtilsMessageTypeFlagsEXT types,
                                         const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    const bool isError = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    const bool counts =
        types & (VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT);
    std::string line = std::string(counts ? "validation " : "vulkan ") + (isError ? "error: " : "warning: ") +
                       (data->pMessage ? data->pMessage : "(no message)");
    std::fprintf(stderr, "penumbra: %s\n", line.c_str());
    if (counts) ++g_processMessages;
    static_cast<ValidationLog*>(user)->add(std::move(line), counts);
    return VK_FALSE; // never abort the call: the layer decides whether it is skipped
}

VkDebugUtilsMessengerCreateInfoEXT messengerInfo(ValidationLog* log) {
    VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = onMessage;
    info.pUserData = log;
    return info;
}

bool hasInstanceLayer(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (const auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

bool hasInstanceExtension(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data());
    for (const auto& e : exts)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

// The features of kRequiredFeatures that `have` lacks, by their Vulkan names.
std::vector<const char*> missingFeatures(const HostFeatureSet& have) {
    std::vector<const char*> missing;
    const std::pair<bool, const char*> checks[] = {{have.dynamicRendering, "dynamicRendering"},
                                                   {have.synchronization2, "synchronization2"},
                                                   {have.maintenance4, "maintenance4"},
                                                   {have.timelineSemaphore, "timelineSemaphore"},
                                                   {have.scalarBlockLayout, "scalarBlockLayout"}};
    for (const auto& [present, name] : checks)
        if (!present) missing.push_back(name);
    return missing;
}

DeviceKind kindOf(VkPhysicalDeviceType t) {
    switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return DeviceKind::Discrete;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return DeviceKind::Integrated;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return DeviceKind::Virtual;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return DeviceKind::Cpu;
    default: return DeviceKind::Other;
    }
}

// The queue family Penumbra uses: graphics and compute together; UINT32_MAX if none.
uint32_t findQueueFamily(VkPhysicalDevice pd) {
    uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, families.data());
    for (uint32_t i = 0; i < n; ++i)
        if ((families[i].queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) ==
            (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT))
            return i;
    return UINT32_MAX;
}

// What the driver says about a device, and why Penumbra would reject it.
DeviceCandidate inspect(VkPhysicalDevice pd) {
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
    vkGetPhysicalDeviceProperties2(pd, &props);
    DeviceCandidate c;
    c.name = props.properties.deviceName;
    c.kind = kindOf(props.properties.deviceType);
    c.driver = std::string(driver.driverName) + " " + driver.driverInfo;
    c.apiVersion = props.properties.apiVersion;
    auto reject = [&](std::string why) { c.rejections.push_back(std::move(why)); };

    if (c.apiVersion < VK_API_VERSION_1_3) {
        reject("Vulkan " + std::to_string(VK_API_VERSION_MAJOR(c.apiVersion)) + "." +
               std::to_string(VK_API_VERSION_MINOR(c.apiVersion)) + " < 1.3");
        return c; // the feature structures below are 1.3's
    }
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
    VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    vkGetPhysicalDeviceFeatures2(pd, &f);
    HostFeatureSet supported;
    supported.enabledIn(f12, f13);
    for (const char* name : missingFeatures(supported))
        reject(std::string("no ") + name);

    uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data());
    for (const char* want : kRequiredDeviceExtensions) {
        bool found = false;
        for (const auto& e : exts)
            found = found || std::strcmp(e.extensionName, want) == 0;
        if (!found) reject(std::string("no ") + want);
    }
    if (findQueueFamily(pd) == UINT32_MAX) reject("no queue family with graphics and compute");
    for (const auto& rf : kRequiredFormats) {
        VkFormatProperties fp{};
        vkGetPhysicalDeviceFormatProperties(pd, rf.format, &fp);
        if ((fp.optimalTilingFeatures & rf.features) != rf.features) reject(std::string("no ") + rf.what);
    }
    return c;
}

Result<std::vector<VkPhysicalDevice>> physicalDevices(VkInstance instance) {
    uint32_t n = 0;
    PENUMBRA_VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, nullptr));
    std::vector<VkPhysicalDevice> pds(n);
    PENUMBRA_VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, pds.data()));
    pds.resize(n);
    return pds;
}

} // namespace

void ValidationLog::add(std::string message, bool counts) {
    std::lock_guard lock(m_mutex);
    m_messages.push_back(std::move(message));
    if (counts) ++m_count;
}
size_t ValidationLog::count() const {
    std::lock_guard lock(m_mutex);
    return m_count;
}
std::vector<std::string> ValidationLog::messages() const {
    std::lock_guard lock(m_mutex);
    return m_messages;
}
void ValidationLog::clear() {
    std::lock_guard lock(m_mutex);
    m_messages.clear();
    m_count = 0;
}

size_t processValidationMessageCount() {
    return g_processMessages.load();
}

bool validationRequestedByEnvironment() {
    const char* v = std::getenv("PENUMBRA_VALIDATION");
    return v && *v && std::strcmp(v, "0") != 0;
}

Result<void> Context::createInstance(bool validation) {
    if (validation && !hasInstanceLayer(kValidationLayer))
        return unsupported(std::string("validation was requested but ") + kValidationLayer +
                           " is not installed (Debian package vulkan-validationlayers)");
    const bool debugUtils = hasInstanceExtension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    std::vector<const char*> extensions;
    if (debugUtils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    std::vector<const char*> layers;
    if (validation) layers.push_back(kValidationLayer);

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "penumbra";
    app.pEngineName = "penumbra";
    app.apiVersion = VK_API_VERSION_1_3;

    // Synchronization validation on top of the default checks.
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    // Chained so that instance creation and destruction are reported too.
    VkDebugUtilsMessengerCreateInfoEXT messenger = messengerInfo(&m_log);
    messenger.pNext = validation ? &features : nullptr;

    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pNext = debugUtils ? static_cast<const void*>(&messenger) : (validation ? &features : nullptr);
    info.pApplicationInfo = &app;
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VkResult r = vkCreateInstance(&info, nullptr, &m_instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        return unsupported("no Vulkan 1.3 driver found (install mesa-vulkan-drivers for lavapipe)");
    PENUMBRA_VK_CHECK(r);
    if (debugUtils) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance, "vkCreateDebugUtilsMessengerEXT"));
        VkDebugUtilsMessengerCreateInfoEXT mi = messengerInfo(&m_log);
        if (create) PENUMBRA_VK_CHECK(create(m_instance, &mi, nullptr, &m_messenger));
    }
    m_validation = validation;
    return {};
}

Result<void> Context::createDevice(const std::string& deviceOverride) {
    auto pds = physicalDevices(m_instance);
    PENUMBRA_TRY(pds);
    std::vector<DeviceCandidate> candidates;
    for (VkPhysicalDevice pd : *pds)
        candidates.push_back(inspect(pd));
    auto chosen = chooseDevice(candidates, deviceOverride);
    PENUMBRA_TRY(chosen);
    m_physicalDevice = (*pds)[*chosen];
    m_deviceInfo = candidates[*chosen];
    m_deviceIndex = *chosen;
    m_queueFamily = findQueueFamily(m_physicalDevice);

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queueInfo.queueFamilyIndex = m_queueFamily;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;

    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
    kRequiredFeatures.enable(f12, f13);
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};

    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queueInfo;
    info.enabledExtensionCount = uint32_t(std::size(kRequiredDeviceExtensions));
    info.ppEnabledExtensionNames = kRequiredDeviceExtensions;
    PENUMBRA_VK_CHECK(vkCreateDevice(m_physicalDevice, &info, nullptr, &m_device));
    vkGetDeviceQueue(m_device, m_queueFamily, 0, &m_queue);
    return finishDevice();
}

Result<void> Context::finishDevice() {
    vkGetPhysicalDeviceProperties(m_physicalDevice, &m_properties);
    uint32_t nf = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(m_physicalDevice, &nf, nullptr);
    std::vector<VkQueueFamilyProperties> families(nf);
    vkGetPhysicalDeviceQueueFamilyProperties(m_physicalDevice, &nf, families.data());
    m_timestamps = m_properties.limits.timestampComputeAndGraphics && families[m_queueFamily].timestampValidBits > 0;
    m_timestampBits = families[m_queueFamily].timestampValidBits;
    cmdPushDescriptorSet =
        reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(vkGetDeviceProcAddr(m_device, "vkCmdPushDescriptorSetKHR"));
    if (!cmdPushDescriptorSet) return unsupported("vkCmdPushDescriptorSetKHR is not available on " + m_deviceInfo.name);
    return {};
}

Result<std::unique_ptr<Context>> Context::create(const ContextOptions& options) {
    faults().armFromEnvironment();
    std::unique_ptr<Context> ctx(new Context());
    PENUMBRA_TRY(ctx->createInstance(options.validation));
    PENUMBRA_TRY(ctx->createDevice(options.deviceOverride));
    return ctx;
}

Result<std::unique_ptr<Context>> Context::adopt(const HostDevice& host) {
    if (!host.instance || !host.physicalDevice || !host.device || !host.queue)
        return badInput("host device: instance, physical device, device and queue must all be given");
    faults().armFromEnvironment();
    std::unique_ptr<Context> ctx(new Context());
    ctx->m_owned = false;
    ctx->m_instance = host.instance;
    ctx->m_physicalDevice = host.physicalDevice;
    ctx->m_device = host.device;
    ctx->m_queue = host.queue;
    ctx->m_queueFamily = host.queueFamily;
    ctx->m_deviceInfo = inspect(host.physicalDevice);
    const DeviceCandidate& c = ctx->m_deviceInfo;

    // What the physical device cannot do, then what the host did not turn on.
    std::vector<std::string> missing = c.rejections;
    if (host.apiVersion < VK_API_VERSION_1_3) missing.push_back("an instance created for Vulkan 1.3 (apiVersion)");
    uint32_t nf = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(host.physicalDevice, &nf, nullptr);
    std::vector<VkQueueFamilyProperties> families(nf);
    vkGetPhysicalDeviceQueueFamilyProperties(host.physicalDevice, &nf, families.data());
    const VkQueueFlags both = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if (host.queueFamily >= nf || (families[host.queueFamily].queueFlags & both) != both)
        missing.push_back("queue family " + std::to_string(host.queueFamily) + " with graphics and compute");
    for (const char* want : kRequiredDeviceExtensions) {
        bool enabled = false;
        for (const std::string& e : host.extensions)
            enabled = enabled || e == want;
        if (!enabled) missing.push_back(std::string(want) + " enabled");
    }
    for (const char* name : missingFeatures(host.features))
        missing.push_back(std::string(name) + " enabled");
    if (!missing.empty()) {
        std::string list;
        for (const std::string& m : missing)
            list += (list.empty() ? "" : ", ") + m;
        return unsupported("host device " + c.name + " lacks what Penumbra needs: " + list);
    }
    PENUMBRA_TRY(ctx->finishDevice());
    if (auto pds = physicalDevices(host.instance)) // its number as --list-devices gives it, for reports
        for (uint32_t i = 0; i < pds->size(); ++i)
            if ((*pds)[i] == host.physicalDevice) ctx->m_deviceIndex = i;
    return ctx;
}

Result<std::vector<DeviceCandidate>> Context::listDevices() {
    Context ctx;
    PENUMBRA_TRY(ctx.createInstance(false));
    auto pds = physicalDevices(ctx.m_instance);
    PENUMBRA_TRY(pds);
    std::vector<DeviceCandidate> out;
    for (VkPhysicalDevice pd : *pds)
        out.push_back(inspect(pd));
    return out;
}

Context::~Context() {
    if (!m_owned) return; // the host's: Penumbra's own work was waited for by its submitter
    if (m_device) {
        vkDeviceWaitIdle(m_device);
        vkDestroyDevice(m_device, nullptr);
    }
    if (m_messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(m_instance, m_messenger, nullptr);
    }
    if (m_instance) vkDestroyInstance(m_instance, nullptr);
}

} // namespace penumbra::vk

namespace penumbra {

void HostFeatureSet::enable(VkPhysicalDeviceVulkan12Features& f12, VkPhysicalDeviceVulkan13Features& f13) const {
    if (dynamicRendering) f13.dynamicRendering = VK_TRUE;
    if (synchronization2) f13.synchronization2 = VK_TRUE;
    if (maintenance4) f13.maintenance4 = VK_TRUE;
    if (timelineSemaphore) f12.timelineSemaphore = VK_TRUE;
    if (scalarBlockLayout) f12.scalarBlockLayout = VK_TRUE;
}

void HostFeatureSet::enabledIn(const VkPhysicalDeviceVulkan12Features& f12,
                               const VkPhysicalDeviceVulkan13Features& f13) {
    dynamicRendering = f13.dynamicRendering;
    synchronization2 = f13.synchronization2;
    maintenance4 = f13.maintenance4;
    timelineSemaphore = f12.timelineSemaphore;
    scalarBlockLayout = f12.scalarBlockLayout;
}

HostRequirements hostRequirements() {
    HostRequirements r;
    r.extensions.assign(std::begin(vk::kRequiredDeviceExtensions), std::end(vk::kRequiredDeviceExtensions));
    r.features = vk::kRequiredFeatures;
    return r;
}

} // namespace penumbra
