// The host half of penumbra-integration: what an application that owns its Vulkan device
// does around Penumbra. Its instance (with the validation layer and a counting messenger
// when asked), the device it creates with Penumbra's requirements, and the image Penumbra
// renders into, with the timeline semaphore and readback that order and fetch it.
// Everything here is the host's: Penumbra only borrows it (penumbra/vulkan_host.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <vulkan/vulkan.h>

#include "penumbra/error.h"
#include "penumbra/image.h"
#include "penumbra/vulkan_host.h"

namespace integration {

// Validation warnings and errors the host's messenger received, over the whole process
// (instance creation and destruction included, so read it after the host is gone).
size_t hostValidationMessages();

class HostVulkan {
public:
    // validation: VK_LAYER_KHRONOS_validation with synchronization validation, and a
    // VK_EXT_debug_utils messenger. device: an index or a case-insensitive name substring,
    // or empty for the first device with Vulkan 1.3 and a graphics+compute queue family.
    static penumbra::Result<std::unique_ptr<HostVulkan>> create(bool validation, const std::string& device);
    ~HostVulkan(); // waits for the device, then destroys every object in reverse order
    HostVulkan(const HostVulkan&) = delete;
    HostVulkan& operator=(const HostVulkan&) = delete;

    // The device as lent to Penumbra: what vkCreateDevice enabled, as it enabled it.
    const penumbra::HostDevice& lent() const { return m_lent; }
    const std::string& deviceName() const { return m_deviceName; }

    // The colour target (R8G8B8A8_SRGB, colour attachment and transfer source), its view,
    // the timeline semaphore and a host-visible buffer of its size.
    penumbra::Result<void> createTarget(uint32_t width, uint32_t height);
    // The target for one render: Penumbra signals the timeline's next value when done.
    penumbra::HostImage renderTarget();
    // The host's own submission: it waits for Penumbra's signal, moves the image to
    // TRANSFER_SRC_OPTIMAL, copies it to the buffer, and returns the pixels.
    penumbra::Result<penumbra::Image8> readBack();

private:
    HostVulkan() = default;
    penumbra::Result<void> createInstance(bool validation);
    penumbra::Result<void> pickPhysicalDevice(const std::string& wanted);
    penumbra::Result<void> createDevice();
    penumbra::Result<void> createImage();
    penumbra::Result<void> createReadback();
    penumbra::Result<uint32_t> memoryType(uint32_t allowed, VkMemoryPropertyFlags wanted) const;
    penumbra::Result<void> recordReadBack();

    VkInstance m_instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT m_messenger = VK_NULL_HANDLE;
    VkPhysicalDevice m_physical = VK_NULL_HANDLE;
    uint32_t m_family = 0;
    std::string m_deviceName;
    VkDevice m_device = VK_NULL_HANDLE;
    VkQueue m_queue = VK_NULL_HANDLE;
    penumbra::HostDevice m_lent;

    uint32_t m_width = 0, m_height = 0;
    VkImage m_image = VK_NULL_HANDLE;
    VkDeviceMemory m_imageMemory = VK_NULL_HANDLE;
    VkImageView m_view = VK_NULL_HANDLE;
    VkSemaphore m_timeline = VK_NULL_HANDLE;
    uint64_t m_timelineValue = 0; // the last value signalled, by Penumbra or by the readback
    VkBuffer m_buffer = VK_NULL_HANDLE;
    VkDeviceMemory m_bufferMemory = VK_NULL_HANDLE;
    bool m_bufferCoherent = false;
    VkCommandPool m_pool = VK_NULL_HANDLE;
    VkCommandBuffer m_cmd = VK_NULL_HANDLE;
};

} // namespace integration
