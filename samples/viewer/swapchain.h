// The viewer's side of Vulkan: its own instance, window surface, device (created with what
// Penumbra needs, then lent to it) and swapchain, whose format follows the output encoding:
// an _SRGB format for srgb-framebuffer, _UNORM (with the shader's encoding) otherwise.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "penumbra/error.h"
#include "penumbra/vulkan_host.h"

struct GLFWwindow;

namespace penumbra::viewer {

struct WindowDeviceOptions {
    bool validation = false; // VK_LAYER_KHRONOS_validation, messages counted
    std::string device;      // index or name substring; empty: the first that can present
};

// Instance, surface, physical and logical device, one graphics+compute+present queue.
class WindowDevice {
public:
    static Result<std::unique_ptr<WindowDevice>> create(GLFWwindow* window, const WindowDeviceOptions& options);
    ~WindowDevice();
    WindowDevice(const WindowDevice&) = delete;
    WindowDevice& operator=(const WindowDevice&) = delete;

    HostDevice host() const; // to lend to penumbra::Renderer::create
    VkInstance instance() const { return m_instance; }
    VkPhysicalDevice physicalDevice() const { return m_physical; }
    VkDevice device() const { return m_device; }
    VkQueue queue() const { return m_queue; }
    uint32_t queueFamily() const { return m_family; }
    VkSurfaceKHR surface() const { return m_surface; }
    const std::string& name() const { return m_name; }

private:
    WindowDevice() = default;
    Result<void> createInstance(bool validation);
    Result<void> createDevice(const std::string& wanted);

    VkInstance m_instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT m_messenger = VK_NULL_HANDLE;
    VkSurfaceKHR m_surface = VK_NULL_HANDLE;
    VkPhysicalDevice m_physical = VK_NULL_HANDLE;
    VkDevice m_device = VK_NULL_HANDLE;
    VkQueue m_queue = VK_NULL_HANDLE;
    uint32_t m_family = 0;
    std::string m_name;
    std::vector<std::string> m_extensions;
    HostFeatureSet m_features;
};

// The swapchain, its image views, and the overlay's render passes and framebuffers on them.
class Swapchain {
public:
    struct Options {
        uint32_t width = 0, height = 0; // the window's framebuffer size
        bool srgb = true;               // an _SRGB format (srgb-framebuffer) or _UNORM
        bool vsync = true;              // FIFO; otherwise IMMEDIATE or MAILBOX when offered
    };
    Swapchain() = default;
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // (Re)creates everything for the options; the device must be idle.
    Result<void> create(const WindowDevice& device, const Options& options);
    void destroy();

    VkSwapchainKHR handle() const { return m_swapchain; }
    VkFormat format() const { return m_format; }
    VkExtent2D extent() const { return m_extent; }
    uint32_t imageCount() const { return uint32_t(m_images.size()); }
    VkImage image(uint32_t i) const { return m_images[i]; }
    VkImageView view(uint32_t i) const { return m_views[i]; }
    VkFramebuffer framebuffer(uint32_t i) const { return m_framebuffers[i]; }
    VkSemaphore presentReady(uint32_t i) const { return m_presentReady[i]; }
    // Overlay passes: `load` draws over what Penumbra wrote (COLOR_ATTACHMENT_OPTIMAL), `clear`
    // starts from black (a frame Penumbra could not render). Both end in PRESENT_SRC.
    VkRenderPass loadPass() const { return m_loadPass; }
    VkRenderPass clearPass() const { return m_clearPass; }
    VkPresentModeKHR presentMode() const { return m_presentMode; }
    bool canCopyFrom() const { return m_copyable; } // TRANSFER_SRC usage: screenshots

private:
    VkDevice m_device = VK_NULL_HANDLE;
    VkSwapchainKHR m_swapchain = VK_NULL_HANDLE;
    VkFormat m_format = VK_FORMAT_UNDEFINED;
    VkExtent2D m_extent{};
    VkPresentModeKHR m_presentMode = VK_PRESENT_MODE_FIFO_KHR;
    bool m_copyable = false;
    std::vector<VkImage> m_images;
    std::vector<VkImageView> m_views;
    std::vector<VkFramebuffer> m_framebuffers;
    std::vector<VkSemaphore> m_presentReady; // per image: the overlay's submission signals it
    VkRenderPass m_loadPass = VK_NULL_HANDLE, m_clearPass = VK_NULL_HANDLE;
};

const char* vkResultName(VkResult r);

// Validation warnings and errors of every WindowDevice so far, their destruction included.
size_t validationMessageCount();

} // namespace penumbra::viewer

// Returns a RenderFailure naming `what` and the VkResult from the enclosing function.
#define VIEWER_VK(expr, what)                                                                                          \
    do {                                                                                                               \
        if (VkResult r_ = (expr); r_ < 0)                                                                              \
            return ::penumbra::renderFailure(std::string(what) + " failed: " + ::penumbra::viewer::vkResultName(r_) +  \
                                             " (" + std::to_string(r_) + ")");                                         \
    } while (0)
