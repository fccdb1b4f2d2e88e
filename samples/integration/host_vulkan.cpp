// The host's Vulkan objects for penumbra-integration (host_vulkan.h): plain Vulkan, as an
// application that has its own renderer would write it, plus what hostRequirements() asks.
#include "host_vulkan.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <vector>

namespace integration {

namespace {

using penumbra::Result;

constexpr uint32_t kApiVersion = VK_API_VERSION_1_3;
constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr VkFormat kTargetFormat = VK_FORMAT_R8G8B8A8_SRGB; // OutputEncoding::SrgbFramebuffer

std::atomic<size_t> g_messages{0};

const char* resultName(VkResult r) {
    switch (r) {
    case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
    case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
    case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
    case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
    case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
    case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
    case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER (no Vulkan 1.3 driver)";
    case VK_TIMEOUT: return "VK_TIMEOUT";
    default: return "VkResult error";
    }
}

// A failed call as "<call>: <result>" (the sample prints it after its own prefix).
Result<void> check(VkResult r, const char* call) {
    if (r == VK_SUCCESS) return {};
    return penumbra::renderFailure(std::string(call) + ": " + resultName(r) + " (" + std::to_string(int(r)) + ")");
}

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                         VkDebugUtilsMessageTypeFlagsEXT,
                                         const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    const bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    std::fprintf(stderr, "penumbra-integration: validation %s: %s\n", error ? "error" : "warning",
                 data->pMessage ? data->pMessage : "(no message)");
    ++g_messages;
    return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messengerInfo() {
    VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = onMessage;
    return info;
}

bool hasLayer(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    return std::any_of(layers.begin(), layers.end(),
                       [&](const auto& l) { return std::strcmp(l.layerName, name) == 0; });
}

std::string lower(std::string s) {
    for (char& c : s)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// The graphics+compute queue family of `pd`, or UINT32_MAX.
uint32_t graphicsComputeFamily(VkPhysicalDevice pd) {
    uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, families.data());
    const VkQueueFlags both = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    for (uint32_t i = 0; i < n; ++i)
        if ((families[i].queueFlags & both) == both) return i;
    return UINT32_MAX;
}

// Why the host cannot use `props`'s device (empty: it can).
std::string unusable(const VkPhysicalDeviceProperties& props, uint32_t family) {
    if (props.apiVersion < kApiVersion)
        return "Vulkan " + std::to_string(VK_API_VERSION_MAJOR(props.apiVersion)) + "." +
               std::to_string(VK_API_VERSION_MINOR(props.apiVersion)) + " < 1.3";
    if (family == UINT32_MAX) return "no queue family with graphics and compute";
    return {};
}

} // namespace

size_t hostValidationMessages() {
    return g_messages.load();
}

Result<std::unique_ptr<HostVulkan>> HostVulkan::create(bool validation, const std::string& device) {
    std::unique_ptr<HostVulkan> host(new HostVulkan());
    PENUMBRA_TRY(host->createInstance(validation));
    PENUMBRA_TRY(host->pickPhysicalDevice(device));
    PENUMBRA_TRY(host->createDevice());
    return host;
}

Result<void> HostVulkan::createInstance(bool validation) {
    std::vector<const char*> layers, extensions;
    if (validation) {
        if (!hasLayer(kValidationLayer))
            return penumbra::unsupported(std::string("validation: PENUMBRA_VALIDATION=1 but ") + kValidationLayer +
                                         " is not installed (Debian package vulkan-validationlayers)");
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "penumbra-integration";
    app.apiVersion = kApiVersion;

    // Synchronization validation too: it checks Penumbra's barriers against the host's semaphores.
    const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    // Chained, so that vkCreateInstance and vkDestroyInstance are reported too.
    VkDebugUtilsMessengerCreateInfoEXT chained = messengerInfo();
    chained.pNext = &features;

    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pNext = validation ? &chained : nullptr;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    PENUMBRA_TRY(check(vkCreateInstance(&info, nullptr, &m_instance), "vkCreateInstance"));
    if (!validation) return {};
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(m_instance, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) return penumbra::unsupported("vkCreateDebugUtilsMessengerEXT: not available");
    const VkDebugUtilsMessengerCreateInfoEXT mi = messengerInfo();
    return check(create(m_instance, &mi, nullptr, &m_messenger), "vkCreateDebugUtilsMessengerEXT");
}

// PENUMBRA_DEVICE's choice (an index or a name substring), else the first usable device.
Result<void> HostVulkan::pickPhysicalDevice(const std::string& wanted) {
    uint32_t n = 0;
    PENUMBRA_TRY(check(vkEnumeratePhysicalDevices(m_instance, &n, nullptr), "vkEnumeratePhysicalDevices"));
    std::vector<VkPhysicalDevice> devices(n);
    PENUMBRA_TRY(check(vkEnumeratePhysicalDevices(m_instance, &n, devices.data()), "vkEnumeratePhysicalDevices"));
    devices.resize(n);
    const bool byIndex = !wanted.empty() && std::all_of(wanted.begin(), wanted.end(), ::isdigit);
    std::string reasons;
    for (uint32_t i = 0; i < n; ++i) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(devices[i], &props);
        const std::string name = props.deviceName;
        if (byIndex ? wanted != std::to_string(i) : lower(name).find(lower(wanted)) == std::string::npos) continue;
        const uint32_t family = graphicsComputeFamily(devices[i]);
        if (const std::string why = unusable(props, family); !why.empty()) {
            reasons += (reasons.empty() ? "" : "; ") + name + ": " + why;
            if (!wanted.empty()) break; // the named device, and it cannot be used
            continue;
        }
        m_physical = devices[i], m_family = family, m_deviceName = name;
        return {};
    }
    const std::string what = wanted.empty() ? "physical device" : "PENUMBRA_DEVICE=" + wanted;
    if (!reasons.empty()) return penumbra::unsupported(what + ": " + reasons);
    if (!wanted.empty()) return penumbra::badInput(what + ": no such device among the " + std::to_string(n) + " found");
    return penumbra::unsupported(what + ": no Vulkan device found");
}

// One graphics+compute queue, and what Penumbra needs besides (the host has no wishes of its own).
Result<void> HostVulkan::createDevice() {
    const penumbra::HostRequirements need = penumbra::hostRequirements();
    float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = m_family;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;

    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
    f12.timelineSemaphore = VK_TRUE; // the host's own readback waits on a timeline
    f13.synchronization2 = VK_TRUE;  // and submits with vkQueueSubmit2
    need.features.enable(f12, f13);
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};

    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue;
    info.enabledExtensionCount = uint32_t(need.extensions.size());
    info.ppEnabledExtensionNames = need.extensions.data();
    PENUMBRA_TRY(check(vkCreateDevice(m_physical, &info, nullptr, &m_device), "vkCreateDevice"));
    vkGetDeviceQueue(m_device, m_family, 0, &m_queue);

    m_lent.instance = m_instance;
    m_lent.physicalDevice = m_physical;
    m_lent.device = m_device;
    m_lent.queueFamily = m_family;
    m_lent.queue = m_queue;
    m_lent.apiVersion = kApiVersion;
    m_lent.extensions.assign(need.extensions.begin(), need.extensions.end());
    m_lent.features.enabledIn(f12, f13);
    return {};
}

Result<uint32_t> HostVulkan::memoryType(uint32_t allowed, VkMemoryPropertyFlags wanted) const {
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(m_physical, &mp);
    for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if ((allowed & (1u << i)) && (mp.memoryTypes[i].propertyFlags & wanted) == wanted) return i;
    return penumbra::unsupported("memory: no memory type with properties " + std::to_string(wanted));
}

Result<void> HostVulkan::createTarget(uint32_t width, uint32_t height) {
    m_width = width, m_height = height;
    PENUMBRA_TRY(createImage());
    return createReadback();
}

// The image Penumbra renders into: device-local, optimal tiling, and a view of all of it.
Result<void> HostVulkan::createImage() {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(m_physical, kTargetFormat, &fp);
    const VkFormatFeatureFlags needed = VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT;
    if ((fp.optimalTilingFeatures & needed) != needed)
        return penumbra::unsupported("target image: R8G8B8A8_SRGB cannot be a colour attachment and copy source");

    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_2D;
    ii.format = kTargetFormat;
    ii.extent = {m_width, m_height, 1};
    ii.mipLevels = 1;
    ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.tiling = VK_IMAGE_TILING_OPTIMAL;
    ii.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    PENUMBRA_TRY(check(vkCreateImage(m_device, &ii, nullptr, &m_image), "vkCreateImage"));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(m_device, m_image, &req);
    auto type = memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    PENUMBRA_TRY(type);
    const VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, nullptr, req.size, *type};
    PENUMBRA_TRY(check(vkAllocateMemory(m_device, &ai, nullptr, &m_imageMemory), "vkAllocateMemory (image)"));
    PENUMBRA_TRY(check(vkBindImageMemory(m_device, m_image, m_imageMemory, 0), "vkBindImageMemory"));

    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = m_image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = kTargetFormat;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    return check(vkCreateImageView(m_device, &vi, nullptr, &m_view), "vkCreateImageView");
}

// The timeline semaphore, a host-visible buffer of the image's size and a command buffer.
Result<void> HostVulkan::createReadback() {
    VkSemaphoreTypeCreateInfo ti{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
    ti.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &ti};
    PENUMBRA_TRY(check(vkCreateSemaphore(m_device, &si, nullptr, &m_timeline), "vkCreateSemaphore"));

    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = VkDeviceSize(m_width) * m_height * 4;
    bi.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    PENUMBRA_TRY(check(vkCreateBuffer(m_device, &bi, nullptr, &m_buffer), "vkCreateBuffer"));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(m_device, m_buffer, &req);
    auto coherent =
        memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    m_bufferCoherent = coherent.ok();
    auto visible = coherent.ok() ? coherent : memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
    PENUMBRA_TRY(visible);
    const VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, nullptr, req.size, *visible};
    PENUMBRA_TRY(check(vkAllocateMemory(m_device, &ai, nullptr, &m_bufferMemory), "vkAllocateMemory (buffer)"));
    PENUMBRA_TRY(check(vkBindBufferMemory(m_device, m_buffer, m_bufferMemory, 0), "vkBindBufferMemory"));

    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.queueFamilyIndex = m_family;
    PENUMBRA_TRY(check(vkCreateCommandPool(m_device, &pi, nullptr, &m_pool), "vkCreateCommandPool"));
    VkCommandBufferAllocateInfo ci{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ci.commandPool = m_pool;
    ci.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ci.commandBufferCount = 1;
    return check(vkAllocateCommandBuffers(m_device, &ci, &m_cmd), "vkAllocateCommandBuffers");
}

penumbra::HostImage HostVulkan::renderTarget() {
    penumbra::HostImage t;
    t.image = m_image;
    t.view = m_view;
    t.format = kTargetFormat;
    t.width = m_width, t.height = m_height;
    // Every pixel is written, so whatever the image held may go; Penumbra leaves it in
    // COLOR_ATTACHMENT_OPTIMAL (the default newLayout) and readBack() takes it from there. A
    // host that renders again would also wait for its last readback (t.wait) before this.
    t.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    t.signal = {{m_timeline, ++m_timelineValue, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT}};
    return t;
}

Result<void> HostVulkan::recordReadBack() {
    PENUMBRA_TRY(check(vkResetCommandPool(m_device, m_pool, 0), "vkResetCommandPool"));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    PENUMBRA_TRY(check(vkBeginCommandBuffer(m_cmd, &begin), "vkBeginCommandBuffer"));
    // The semaphore wait (at colour attachment output) made Penumbra's writes available; this
    // barrier chains on that stage, so it needs no source access of its own.
    VkImageMemoryBarrier2 toCopy{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    toCopy.srcStageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    toCopy.dstStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    toCopy.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT;
    toCopy.oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    toCopy.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    toCopy.srcQueueFamilyIndex = toCopy.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    toCopy.image = m_image;
    toCopy.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &toCopy;
    vkCmdPipelineBarrier2(m_cmd, &dep);

    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {m_width, m_height, 1};
    vkCmdCopyImageToBuffer(m_cmd, m_image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, m_buffer, 1, &region);

    VkMemoryBarrier2 toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    toHost.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    toHost.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    toHost.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
    toHost.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
    dep = {VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &toHost;
    vkCmdPipelineBarrier2(m_cmd, &dep);
    return check(vkEndCommandBuffer(m_cmd), "vkEndCommandBuffer");
}

Result<penumbra::Image8> HostVulkan::readBack() {
    PENUMBRA_TRY(recordReadBack());
    const uint64_t rendered = m_timelineValue, copied = ++m_timelineValue;
    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = m_timeline;
    wait.value = rendered;
    wait.stageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSemaphoreSubmitInfo signal = wait;
    signal.value = copied;
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo cmd{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd.commandBuffer = m_cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = 1;
    submit.pWaitSemaphoreInfos = &wait;
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd;
    submit.signalSemaphoreInfoCount = 1;
    submit.pSignalSemaphoreInfos = &signal;
    PENUMBRA_TRY(check(vkQueueSubmit2(m_queue, 1, &submit, VK_NULL_HANDLE), "vkQueueSubmit2 (readback)"));
    VkSemaphoreWaitInfo wi{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
    wi.semaphoreCount = 1;
    wi.pSemaphores = &m_timeline;
    wi.pValues = &copied;
    PENUMBRA_TRY(check(vkWaitSemaphores(m_device, &wi, UINT64_MAX), "vkWaitSemaphores (readback)"));

    void* mapped = nullptr;
    PENUMBRA_TRY(check(vkMapMemory(m_device, m_bufferMemory, 0, VK_WHOLE_SIZE, 0, &mapped), "vkMapMemory"));
    if (!m_bufferCoherent) {
        const VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, m_bufferMemory, 0,
                                        VK_WHOLE_SIZE};
        if (auto r = check(vkInvalidateMappedMemoryRanges(m_device, 1, &range), "vkInvalidateMappedMemoryRanges"); !r) {
            vkUnmapMemory(m_device, m_bufferMemory);
            return r.error();
        }
    }
    penumbra::Image8 image(m_width, m_height);
    std::memcpy(image.pixels.data(), mapped, image.pixels.size()); // tightly packed RGBA rows, top first
    vkUnmapMemory(m_device, m_bufferMemory);
    return image;
}

HostVulkan::~HostVulkan() {
    if (m_device) {
        vkDeviceWaitIdle(m_device);
        vkDestroyCommandPool(m_device, m_pool, nullptr); // null handles are ignored
        vkDestroyBuffer(m_device, m_buffer, nullptr);
        vkFreeMemory(m_device, m_bufferMemory, nullptr);
        vkDestroySemaphore(m_device, m_timeline, nullptr);
        vkDestroyImageView(m_device, m_view, nullptr);
        vkDestroyImage(m_device, m_image, nullptr);
        vkFreeMemory(m_device, m_imageMemory, nullptr);
        vkDestroyDevice(m_device, nullptr);
    }
    if (m_messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(m_instance, m_messenger, nullptr);
    }
    if (m_instance) vkDestroyInstance(m_instance, nullptr);
}

} // namespace integration
