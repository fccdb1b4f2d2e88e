// Device memory: few large blocks, suballocated. A RangeAllocator (first fit over an
// offset-sorted free list, neighbours coalesced on free) manages each block; the pure CPU
// part is unit-tested. Memory types are chosen explicitly from required and preferred
// property flags per usage. Buffers and optimal-tiling images live in separate blocks, so
// bufferImageGranularity never applies within a block.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include <vulkan/vulkan.h>

#include "penumbra/error.h"

namespace penumbra::vk {

class RangeAllocator {
public:
    explicit RangeAllocator(VkDeviceSize size);
    // Offset of a free range of `size` bytes aligned to `alignment` (a power of two).
    std::optional<VkDeviceSize> allocate(VkDeviceSize size, VkDeviceSize alignment);
    void free(VkDeviceSize offset, VkDeviceSize size);
    VkDeviceSize capacity() const { return m_capacity; }
    VkDeviceSize freeBytes() const { return m_free; }
    size_t freeRangeCount() const { return m_ranges.size(); }

private:
    std::map<VkDeviceSize, VkDeviceSize> m_ranges; // offset -> size of each free range
    VkDeviceSize m_capacity;
    VkDeviceSize m_free;
};

enum class MemoryUsage {
    GpuOnly,  // device-local; written by transfers and shaders
    Upload,   // host-visible, coherent; written by the CPU once, read by the GPU
    Readback, // host-visible, coherent, cached if possible; written by the GPU, read by the CPU
};

enum class ResourceKind { Buffer, Image };

struct Allocation {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize size = 0;
    void* mapped = nullptr; // host pointer at `offset` for host-visible memory
    uint32_t block = UINT32_MAX;
};

// Picks the memory type: every required flag, then the most preferred flags; UINT32_MAX if none.
uint32_t chooseMemoryType(const VkPhysicalDeviceMemoryProperties& props, uint32_t typeBits,
                          VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred);

class MemoryAllocator {
public:
    static constexpr VkDeviceSize kBlockSize = VkDeviceSize(64) << 20;

    MemoryAllocator(VkPhysicalDevice physicalDevice, VkDevice device);
    ~MemoryAllocator();
    MemoryAllocator(const MemoryAllocator&) = delete;
    MemoryAllocator& operator=(const MemoryAllocator&) = delete;

    Result<Allocation> allocate(const VkMemoryRequirements& req, MemoryUsage usage, ResourceKind kind);
    void free(const Allocation& a);

    size_t blockCount() const;       // live VkDeviceMemory objects
    VkDeviceSize bytesInUse() const; // suballocated bytes

private:
    struct Block {
        VkDeviceMemory memory = VK_NULL_HANDLE;
        uint32_t memoryType = 0;
        ResourceKind kind = ResourceKind::Buffer;
        bool dedicated = false;
        char* mapped = nullptr;
        std::unique_ptr<RangeAllocator> ranges;
    };
    Result<uint32_t> newBlock(uint32_t memoryType, ResourceKind kind, VkDeviceSize size, bool dedicated);

    VkDevice m_device;
    VkPhysicalDeviceMemoryProperties m_props{};
    std::vector<Block> m_blocks; // freed blocks keep their slot with memory == VK_NULL_HANDLE
};

} // namespace penumbra::vk
