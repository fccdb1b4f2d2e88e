// The viewer's instance, device and swapchain (swapchain.h).
#include "swapchain.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>

namespace penumbra::viewer {

const char* vkResultName(VkResult r) {
    switch (r) {
    case VK_SUCCESS: return "VK_SUCCESS";
    case VK_SUBOPTIMAL_KHR: return "VK_SUBOPTIMAL_KHR";
    case VK_ERROR_OUT_OF_DATE_KHR: return "VK_ERROR_OUT_OF_DATE_KHR";
    case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
    case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
    case VK_ERROR_SURFACE_LOST_KHR: return "VK_ERROR_SURFACE_LOST_KHR";
    case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
    case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
    case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
    case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
    case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER";
    default: return "a VkResult";
    }
}

namespace {

std::atomic<size_t> g_messages{0}; // outlives every device: teardown's messages count too

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                         VkDebugUtilsMessageTypeFlagsEXT,
                                         const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    const bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    std::fprintf(stderr, "penumbra-viewer: validation %s: %s\n", error ? "error" : "warning",
                 data->pMessage ? data->pMessage : "(no message)");
    static_cast<std::atomic<size_t>*>(user)->fetch_add(1);
    return VK_FALSE;
}

bool hasExtension(const std::vector<VkExtensionProperties>& exts, const char* name) {
    return std::any_of(exts.begin(), exts.end(),
                       [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

} // namespace

Result<std::unique_ptr<WindowDevice>> WindowDevice::create(GLFWwindow* window, const WindowDeviceOptions& options) {
    std::unique_ptr<WindowDevice> d(new WindowDevice());
    PENUMBRA_TRY(d->createInstance(options.validation));
    VIEWER_VK(glfwCreateWindowSurface(d->m_instance, window, nullptr, &d->m_surface), "glfwCreateWindowSurface");
    PENUMBRA_TRY(d->createDevice(options.device));
    return d;
}

Result<void> WindowDevice::createInstance(bool validation) {
    uint32_t count = 0;
    const char** glfwExtensions = glfwGetRequiredInstanceExtensions(&count);
    if (!glfwExtensions) return unsupported("GLFW found no Vulkan window-system support (is a display running?)");
    std::vector<const char*> extensions(glfwExtensions, glfwExtensions + count);
    std::vector<const char*> layers;
    if (validation) {
        uint32_t n = 0;
        vkEnumerateInstanceLayerProperties(&n, nullptr);
        std::vector<VkLayerProperties> all(n);
        vkEnumerateInstanceLayerProperties(&n, all.data());
        const bool present = std::any_of(all.begin(), all.end(), [](const VkLayerProperties& l) {
            return std::strcmp(l.layerName, "VK_LAYER_KHRONOS_validation") == 0;
        });
        if (!present) return unsupported("validation was requested but VK_LAYER_KHRONOS_validation is not installed");
        layers.push_back("VK_LAYER_KHRONOS_validation");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "penumbra-viewer";
    app.apiVersion = VK_API_VERSION_1_3;
    VkDebugUtilsMessengerCreateInfoEXT messenger{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger.messageType =
        VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger.pfnUserCallback = onMessage;
    messenger.pUserData = &g_messages;
    // Synchronization validation too, as Penumbra's own tests run.
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT, &messenger};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;

    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, validation ? &features : nullptr};
    info.pApplicationInfo = &app;
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VIEWER_VK(vkCreateInstance(&info, nullptr, &m_instance), "vkCreateInstance");
    if (validation) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance, "vkCreateDebugUtilsMessengerEXT"));
        if (create) VIEWER_VK(create(m_instance, &messenger, nullptr, &m_messenger), "vkCreateDebugUtilsMessengerEXT");
    }
    return {};
}

Result<void> WindowDevice::createDevice(const std::string& wanted) {
    uint32_t n = 0;
    VIEWER_VK(vkEnumeratePhysicalDevices(m_instance, &n, nullptr), "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> all(n);
    VIEWER_VK(vkEnumeratePhysicalDevices(m_instance, &n, all.data()), "vkEnumeratePhysicalDevices");
    const HostRequirements need = hostRequirements();
    std::string rejected;
    for (uint32_t i = 0; i < n && !m_physical; ++i) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(all[i], &props);
        const std::string name = props.deviceName;
        if (!wanted.empty()) {
            std::string lower = name, want = wanted;
            std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
            std::transform(want.begin(), want.end(), want.begin(), ::tolower);
            if (want != std::to_string(i) && lower.find(want) == std::string::npos) continue;
        }
        auto reject = [&](const char* why) { rejected += (rejected.empty() ? "" : "; ") + name + ": " + why; };
        if (props.apiVersion < need.apiVersion) {
            reject("Vulkan < 1.3");
            continue;
        }
        uint32_t ne = 0;
        vkEnumerateDeviceExtensionProperties(all[i], nullptr, &ne, nullptr);
        std::vector<VkExtensionProperties> exts(ne);
        vkEnumerateDeviceExtensionProperties(all[i], nullptr, &ne, exts.data());
        if (!hasExtension(exts, VK_KHR_SWAPCHAIN_EXTENSION_NAME)) {
            reject("no swapchain");
            continue;
        }
        uint32_t nf = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(all[i], &nf, nullptr);
        std::vector<VkQueueFamilyProperties> families(nf);
        vkGetPhysicalDeviceQueueFamilyProperties(all[i], &nf, families.data());
        for (uint32_t f = 0; f < nf; ++f) {
            VkBool32 present = VK_FALSE;
            vkGetPhysicalDeviceSurfaceSupportKHR(all[i], f, m_surface, &present);
            const VkQueueFlags both = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
            if (present && (families[f].queueFlags & both) == both) {
                m_physical = all[i];
                m_family = f;
                m_name = name;
                break;
            }
        }
        if (!m_physical) reject("no queue family with graphics, compute and present");
    }
    if (!m_physical)
        return unsupported(wanted.empty() ? "no device can render and present to this window" +
                                                (rejected.empty() ? std::string() : " (" + rejected + ")")
                                          : "no device matching '" + wanted + "' can render and present" +
                                                (rejected.empty() ? std::string() : " (" + rejected + ")"));

    // Penumbra's requirements (Renderer::create checks them again and names what is missing).
    m_extensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
    for (const char* e : need.extensions)
        m_extensions.push_back(e);
    std::vector<const char*> names;
    for (const std::string& e : m_extensions)
        names.push_back(e.c_str());
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
    need.features.enable(f12, f13);
    m_features.enabledIn(f12, f13);
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = m_family;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue;
    info.enabledExtensionCount = uint32_t(names.size());
    info.ppEnabledExtensionNames = names.data();
    VIEWER_VK(vkCreateDevice(m_physical, &info, nullptr, &m_device), "vkCreateDevice on " + m_name);
    vkGetDeviceQueue(m_device, m_family, 0, &m_queue);
    return {};
}

size_t validationMessageCount() {
    return g_messages.load();
}

HostDevice WindowDevice::host() const {
    HostDevice h;
    h.instance = m_instance;
    h.physicalDevice = m_physical;
    h.device = m_device;
    h.queueFamily = m_family;
    h.queue = m_queue;
    h.apiVersion = VK_API_VERSION_1_3;
    h.extensions = m_extensions;
    h.features = m_features;
    return h;
}

WindowDevice::~WindowDevice() {
    if (m_device) {
        vkDeviceWaitIdle(m_device);
        vkDestroyDevice(m_device, nullptr);
    }
    if (m_surface) vkDestroySurfaceKHR(m_instance, m_surface, nullptr);
    if (m_messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(m_instance, m_messenger, nullptr);
    }
    if (m_instance) vkDestroyInstance(m_instance, nullptr);
}

namespace {

Result<VkRenderPass> overlayPass(VkDevice device, VkFormat format, bool clear) {
    VkAttachmentDescription color{};
    color.format = format;
    color.samples = VK_SAMPLE_COUNT_1_BIT;
    color.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.initialLayout = clear ? VK_IMAGE_LAYOUT_UNDEFINED : VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &ref;
    // The semaphore wait (at colour output) orders Penumbra's writes, or the acquire, first.
    VkSubpassDependency dep{};
    dep.srcSubpass = VK_SUBPASS_EXTERNAL;
    dep.dstSubpass = 0;
    dep.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = 1;
    info.pAttachments = &color;
    info.subpassCount = 1;
    info.pSubpasses = &subpass;
    info.dependencyCount = 1;
    info.pDependencies = &dep;
    VkRenderPass pass = VK_NULL_HANDLE;
    VIEWER_VK(vkCreateRenderPass(device, &info, nullptr, &pass), "vkCreateRenderPass");
    return pass;
}

} // namespace

Result<void> Swapchain::create(const WindowDevice& d, const Options& o) {
    const VkSwapchainKHR old = m_swapchain;
    m_swapchain = VK_NULL_HANDLE;
    destroy(); // everything but the old swapchain, which the new one replaces
    m_device = d.device();
    VkSurfaceCapabilitiesKHR caps;
    VIEWER_VK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(d.physicalDevice(), d.surface(), &caps),
              "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
    uint32_t n = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(d.physicalDevice(), d.surface(), &n, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(n);
    vkGetPhysicalDeviceSurfaceFormatsKHR(d.physicalDevice(), d.surface(), &n, formats.data());
    const VkFormat wanted[] = {o.srgb ? VK_FORMAT_B8G8R8A8_SRGB : VK_FORMAT_B8G8R8A8_UNORM,
                               o.srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM};
    VkSurfaceFormatKHR chosen{VK_FORMAT_UNDEFINED, VK_COLOR_SPACE_SRGB_NONLINEAR_KHR};
    for (VkFormat w : wanted)
        for (const VkSurfaceFormatKHR& f : formats)
            if (chosen.format == VK_FORMAT_UNDEFINED && f.format == w &&
                f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR)
                chosen = f;
    if (chosen.format == VK_FORMAT_UNDEFINED)
        return unsupported(std::string("the window offers no 8-bit ") + (o.srgb ? "_SRGB" : "_UNORM") +
                           " swapchain format in the sRGB colour space");

    uint32_t np = 0;
    vkGetPhysicalDeviceSurfacePresentModesKHR(d.physicalDevice(), d.surface(), &np, nullptr);
    std::vector<VkPresentModeKHR> modes(np);
    vkGetPhysicalDeviceSurfacePresentModesKHR(d.physicalDevice(), d.surface(), &np, modes.data());
    m_presentMode = VK_PRESENT_MODE_FIFO_KHR; // always offered: vsync
    if (!o.vsync)
        for (VkPresentModeKHR m : {VK_PRESENT_MODE_IMMEDIATE_KHR, VK_PRESENT_MODE_MAILBOX_KHR})
            if (m_presentMode == VK_PRESENT_MODE_FIFO_KHR && std::find(modes.begin(), modes.end(), m) != modes.end())
                m_presentMode = m;

    m_extent = caps.currentExtent.width != UINT32_MAX
                   ? caps.currentExtent
                   : VkExtent2D{std::clamp(o.width, caps.minImageExtent.width, caps.maxImageExtent.width),
                                std::clamp(o.height, caps.minImageExtent.height, caps.maxImageExtent.height)};
    m_copyable = caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = d.surface();
    info.minImageCount =
        caps.maxImageCount ? std::min(caps.minImageCount + 1, caps.maxImageCount) : caps.minImageCount + 1;
    info.imageFormat = chosen.format;
    info.imageColorSpace = chosen.colorSpace;
    info.imageExtent = m_extent;
    info.imageArrayLayers = 1;
    info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | (m_copyable ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    info.presentMode = m_presentMode;
    info.clipped = VK_TRUE;
    info.oldSwapchain = old;
    const VkResult r = vkCreateSwapchainKHR(m_device, &info, nullptr, &m_swapchain);
    if (old) vkDestroySwapchainKHR(m_device, old, nullptr);
    VIEWER_VK(r, "vkCreateSwapchainKHR");
    m_format = chosen.format;

    uint32_t ni = 0;
    vkGetSwapchainImagesKHR(m_device, m_swapchain, &ni, nullptr);
    m_images.resize(ni);
    vkGetSwapchainImagesKHR(m_device, m_swapchain, &ni, m_images.data());
    auto load = overlayPass(m_device, m_format, false);
    PENUMBRA_TRY(load);
    m_loadPass = *load;
    auto clear = overlayPass(m_device, m_format, true);
    PENUMBRA_TRY(clear);
    m_clearPass = *clear;
    for (VkImage image : m_images) {
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = image;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = m_format;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view = VK_NULL_HANDLE;
        VIEWER_VK(vkCreateImageView(m_device, &vi, nullptr, &view), "vkCreateImageView");
        m_views.push_back(view);
        VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fi.renderPass = m_loadPass; // compatible with the clear pass too
        fi.attachmentCount = 1;
        fi.pAttachments = &view;
        fi.width = m_extent.width;
        fi.height = m_extent.height;
        fi.layers = 1;
        VkFramebuffer fb = VK_NULL_HANDLE;
        VIEWER_VK(vkCreateFramebuffer(m_device, &fi, nullptr, &fb), "vkCreateFramebuffer");
        m_framebuffers.push_back(fb);
        VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VkSemaphore sem = VK_NULL_HANDLE;
        VIEWER_VK(vkCreateSemaphore(m_device, &si, nullptr, &sem), "vkCreateSemaphore");
        m_presentReady.push_back(sem);
    }
    return {};
}

void Swapchain::destroy() {
    if (!m_device) return;
    for (VkFramebuffer f : m_framebuffers)
        vkDestroyFramebuffer(m_device, f, nullptr);
    for (VkImageView v : m_views)
        vkDestroyImageView(m_device, v, nullptr);
    for (VkSemaphore s : m_presentReady)
        vkDestroySemaphore(m_device, s, nullptr);
    m_framebuffers.clear();
    m_views.clear();
    m_presentReady.clear();
    m_images.clear();
    if (m_loadPass) vkDestroyRenderPass(m_device, m_loadPass, nullptr);
    if (m_clearPass) vkDestroyRenderPass(m_device, m_clearPass, nullptr);
    m_loadPass = m_clearPass = VK_NULL_HANDLE;
    if (m_swapchain) vkDestroySwapchainKHR(m_device, m_swapchain, nullptr);
    m_swapchain = VK_NULL_HANDLE;
}

Swapchain::~Swapchain() {
    destroy();
}

} // namespace penumbra::viewer
