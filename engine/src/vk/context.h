// The Vulkan context: instance (with the debug-utils messenger), the chosen physical
// device, the logical device and its one graphics+compute queue. Not movable: the
// messenger holds a pointer to this object's validation log.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "penumbra/error.h"
#include "penumbra/vulkan_host.h"
#include "vk/device_select.h"

namespace penumbra::vk {

// Messages from the validation layer (and warnings/errors from loader and driver).
// Every message is printed to stderr as it arrives, and kept for tests to inspect.
class ValidationLog {
public:
    void add(std::string message, bool counts);
    size_t count() const; // validation/performance warnings and errors
    std::vector<std::string> messages() const;
    void clear();

private:
    mutable std::mutex m_mutex;
    std::vector<std::string> m_messages;
    size_t m_count = 0;
};

struct ContextOptions {
    bool validation = false;    // VK_LAYER_KHRONOS_validation with synchronization validation
    std::string deviceOverride; // index or name substring; empty: automatic choice
};

// Counted messages over the whole process, including those during device and instance
// destruction (which no Context outlives to report).
size_t processValidationMessageCount();

// True when PENUMBRA_VALIDATION is set to something other than "0" or "".
bool validationRequestedByEnvironment();

class Context {
public:
    static Result<std::unique_ptr<Context>> create(const ContextOptions& options);
    // The host's instance and device, checked against hostRequirements(); never destroyed here.
    static Result<std::unique_ptr<Context>> adopt(const HostDevice& host);
    // Every device with what Penumbra would reject it for (creates a short-lived instance).
    static Result<std::vector<DeviceCandidate>> listDevices();

    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return m_instance; }
    VkPhysicalDevice physicalDevice() const { return m_physicalDevice; }
    VkDevice device() const { return m_device; }
    VkQueue queue() const { return m_queue; }
    uint32_t queueFamily() const { return m_queueFamily; }
    const VkPhysicalDeviceProperties& properties() const { return m_properties; }
    const DeviceCandidate& deviceInfo() const { return m_deviceInfo; }
    uint32_t deviceIndex() const { return m_deviceIndex; } // as --list-devices numbers it
    bool timestampsSupported() const { return m_timestamps; }
    uint32_t timestampValidBits() const { return m_timestampBits; } // of the queue family: 36..64
    bool validationEnabled() const { return m_validation; }
    bool lent() const { return !m_owned; } // the host's device (Context::adopt)
    // VK_ERROR_DEVICE_LOST was seen: nothing more can run on this device (Vulkan 1.3 section
    // 5.2.3: a lost device stays lost), so Penumbra's calls refuse from then on.
    void markLost() { m_lost = true; }
    bool lost() const { return m_lost; }
    ValidationLog& validationLog() { return m_log; }

    PFN_vkCmdPushDescriptorSetKHR cmdPushDescriptorSet = nullptr;

private:
    Context() = default;
    Result<void> createInstance(bool validation);
    Result<void> createDevice(const std::string& deviceOverride);
    Result<void> finishDevice(); // queue, properties and entry points of m_device

    ValidationLog m_log;
    VkInstance m_instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT m_messenger = VK_NULL_HANDLE;
    VkPhysicalDevice m_physicalDevice = VK_NULL_HANDLE;
    VkDevice m_device = VK_NULL_HANDLE;
    VkQueue m_queue = VK_NULL_HANDLE;
    uint32_t m_queueFamily = 0;
    VkPhysicalDeviceProperties m_properties{};
    DeviceCandidate m_deviceInfo;
    uint32_t m_deviceIndex = 0;
    bool m_timestamps = false;
    uint32_t m_timestampBits = 64;
    bool m_validation = false;
    bool m_owned = true;
    std::atomic<bool> m_lost{false};
};

} // namespace penumbra::vk
