// Block suballocation and memory-type choice (see memory.h).
#include "vk/memory.h"

#include <bit>

#include "vk/check.h"
#include "vk/faults.h"

namespace penumbra::vk {

RangeAllocator::RangeAllocator(VkDeviceSize size) : m_capacity(size), m_free(size) {
    if (size) m_ranges.emplace(0, size);
}

std::optional<VkDeviceSize> RangeAllocator::allocate(VkDeviceSize size, VkDeviceSize alignment) {
    if (size == 0 || alignment == 0 || (alignment & (alignment - 1))) return std::nullopt;
    for (auto it = m_ranges.begin(); it != m_ranges.end(); ++it) {
        const VkDeviceSize start = it->first, end = it->first + it->second;
        const VkDeviceSize aligned = (start + alignment - 1) & ~(alignment - 1);
        if (aligned < start || aligned + size > end || aligned + size < aligned) continue;
        m_ranges.erase(it);
        if (aligned > start) m_ranges.emplace(start, aligned - start);
        if (aligned + size < end) m_ranges.emplace(aligned + size, end - aligned - size);
        m_free -= size;
        return aligned;
    }
    return std::nullopt;
}

void RangeAllocator::free(VkDeviceSize offset, VkDeviceSize size) {
    auto [it, inserted] = m_ranges.emplace(offset, size);
    if (!inserted) return; // double free: ignore rather than corrupt the list
    m_free += size;
    if (auto next = std::next(it); next != m_ranges.end() && it->first + it->second == next->first) {
        it->second += next->second;
        m_ranges.erase(next);
    }
    if (it != m_ranges.begin()) {
        auto prev = std::prev(it);
        if (prev->first + prev->second == it->first) {
            prev->second += it->second;
            m_ranges.erase(it);
        }
    }
}

uint32_t chooseMemoryType(const VkPhysicalDeviceMemoryProperties& props, uint32_t typeBits,
                          VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) {
    uint32_t best = UINT32_MAX;
    int bestScore = -1;
    for (uint32_t i = 0; i < props.memoryTypeCount; ++i) {
        const VkMemoryPropertyFlags f = props.memoryTypes[i].propertyFlags;
        if (!(typeBits & (1u << i)) || (f & required) != required) continue;
        const int score = std::popcount(f & preferred);
        if (score > bestScore) bestScore = score, best = i;
    }
    return best;
}

MemoryAllocator::MemoryAllocator(VkPhysicalDevice physicalDevice, VkDevice device) : m_device(device) {
    vkGetPhysicalDeviceMemoryProperties(physicalDevice, &m_props);
}

MemoryAllocator::~MemoryAllocator() {
    for (auto& b : m_blocks)
        if (b.memory) vkFreeMemory(m_device, b.memory, nullptr);
}

Result<uint32_t> MemoryAllocator::newBlock(uint32_t memoryType, ResourceKind kind, VkDeviceSize size, bool dedicated) {
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = size;
    info.memoryTypeIndex = memoryType;
    Block b;
    PENUMBRA_VK_CHECK(vkAllocateMemory(m_device, &info, nullptr, &b.memory));
    b.memoryType = memoryType;
    b.kind = kind;
    b.dedicated = dedicated;
    b.ranges = std::make_unique<RangeAllocator>(size);
    if (m_props.memoryTypes[memoryType].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
        void* p = nullptr;
        if (VkResult r = vkMapMemory(m_device, b.memory, 0, VK_WHOLE_SIZE, 0, &p); r != VK_SUCCESS) {
            vkFreeMemory(m_device, b.memory, nullptr);
            return vkError(r, "vkMapMemory", __FILE__, __LINE__);
        }
        b.mapped = static_cast<char*>(p);
    }
    for (uint32_t i = 0; i < m_blocks.size(); ++i)
        if (!m_blocks[i].memory) {
            m_blocks[i] = std::move(b);
            return i;
        }
    m_blocks.push_back(std::move(b));
    return uint32_t(m_blocks.size() - 1);
}

Result<Allocation> MemoryAllocator::allocate(const VkMemoryRequirements& req, MemoryUsage usage, ResourceKind kind) {
    VkMemoryPropertyFlags required = 0, preferred = 0;
    switch (usage) {
    case MemoryUsage::GpuOnly: preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT; break;
    case MemoryUsage::Upload:
        required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        break;
    case MemoryUsage::Readback:
        required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
        break;
    }
    const uint32_t type = chooseMemoryType(m_props, req.memoryTypeBits, required, preferred);
    if (type == UINT32_MAX) return unsupported("no memory type fits the resource's requirements");
    if (FaultInjection::strikes(faults().allocation)) // as the driver would say it (tests only)
        return renderFailure("out of device memory (VK_ERROR_OUT_OF_DEVICE_MEMORY, injected) allocating " +
                             std::to_string(req.size) + " bytes");

    const bool dedicated = req.size > kBlockSize / 2;
    uint32_t blockIndex = UINT32_MAX;
    std::optional<VkDeviceSize> offset;
    if (!dedicated) {
        for (uint32_t i = 0; i < m_blocks.size() && !offset; ++i) {
            Block& b = m_blocks[i];
            if (!b.memory || b.dedicated || b.memoryType != type || b.kind != kind) continue;
            if ((offset = b.ranges->allocate(req.size, req.alignment))) blockIndex = i;
        }
    }
    if (!offset) {
        auto nb = newBlock(type, kind, dedicated ? req.size : kBlockSize, dedicated);
        PENUMBRA_TRY(nb);
        blockIndex = *nb;
        offset = m_blocks[blockIndex].ranges->allocate(req.size, req.alignment);
        if (!offset) return renderFailure("memory block too small for its first allocation");
    }
    const Block& b = m_blocks[blockIndex];
    return Allocation{b.memory, *offset, req.size, b.mapped ? b.mapped + *offset : nullptr, blockIndex};
}

void MemoryAllocator::free(const Allocation& a) {
    if (a.block >= m_blocks.size() || !m_blocks[a.block].memory) return;
    Block& b = m_blocks[a.block];
    b.ranges->free(a.offset, a.size);
    // Dedicated blocks go at once; shared blocks when empty, so an idle renderer holds little.
    if (b.ranges->freeBytes() == b.ranges->capacity()) {
        vkFreeMemory(m_device, b.memory, nullptr);
        b = Block{};
    }
}

size_t MemoryAllocator::blockCount() const {
    size_t n = 0;
    for (const auto& b : m_blocks)
        n += b.memory != VK_NULL_HANDLE;
    return n;
}

VkDeviceSize MemoryAllocator::bytesInUse() const {
    VkDeviceSize n = 0;
    for (const auto& b : m_blocks)
        if (b.memory) n += b.ranges->capacity() - b.ranges->freeBytes();
    return n;
}

} // namespace penumbra::vk
