// Move-only RAII handles for buffers and images, with their suballocated memory.
// Destruction is immediate: the owner must make sure the GPU is done with them (the
// renderer waits on its timeline semaphore before resources go out of scope).
#pragma once

#include <cstring>
#include <utility>

#include <vulkan/vulkan.h>

#include "penumbra/error.h"
#include "vk/memory.h"
#include "vk/sync.h"

namespace penumbra::vk {

class Buffer {
public:
    Buffer() = default;
    static Result<Buffer> create(VkDevice device, MemoryAllocator& alloc, VkDeviceSize size, VkBufferUsageFlags usage,
                                 MemoryUsage memory);
    ~Buffer() { reset(); }
    Buffer(Buffer&& o) noexcept { *this = std::move(o); }
    Buffer& operator=(Buffer&& o) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    VkBuffer handle() const { return m_buffer; }
    VkDeviceSize size() const { return m_size; }
    void* mapped() const { return m_allocation.mapped; } // null unless host-visible
    // What the frame recorder knows of its uses (vk/recorder.h): not part of its value.
    SyncState& sync() const { return m_sync; }
    void upload(const void* data, size_t bytes, size_t offset = 0) const {
        std::memcpy(static_cast<char*>(m_allocation.mapped) + offset, data, bytes);
    }
    void reset();

private:
    VkDevice m_device = VK_NULL_HANDLE;
    MemoryAllocator* m_alloc = nullptr;
    VkBuffer m_buffer = VK_NULL_HANDLE;
    VkDeviceSize m_size = 0;
    Allocation m_allocation;
    mutable SyncState m_sync;
};

// A typed view of a buffer (or a range of it) for texel-buffer descriptors.
class BufferView {
public:
    BufferView() = default;
    static Result<BufferView> create(VkDevice device, const Buffer& buffer, VkFormat format, VkDeviceSize offset = 0,
                                     VkDeviceSize range = VK_WHOLE_SIZE);
    ~BufferView() { reset(); }
    BufferView(BufferView&& o) noexcept { *this = std::move(o); }
    BufferView& operator=(BufferView&& o) noexcept {
        if (this != &o) {
            reset();
            std::swap(m_device, o.m_device);
            std::swap(m_view, o.m_view);
        }
        return *this;
    }
    BufferView(const BufferView&) = delete;
    BufferView& operator=(const BufferView&) = delete;

    VkBufferView handle() const { return m_view; }
    void reset();

private:
    VkDevice m_device = VK_NULL_HANDLE;
    VkBufferView m_view = VK_NULL_HANDLE;
};

struct ImageDesc {
    uint32_t width = 1;
    uint32_t height = 1;
    VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
    VkImageUsageFlags usage = 0;
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
    uint32_t layers = 1;
    uint32_t levels = 1;
    bool arrayView = false; // the image's view is a 2D array view (also for one layer)
    // R8G8B8A8_UNORM created with a mutable format so that an _SRGB view of the same texels
    // can be made with createView(); the default view stays UNORM.
    bool srgbAlias = false;
    bool cube = false; // 6 layers, cube-compatible; the image's view is a cube view
};

class Image {
public:
    Image() = default;
    static Result<Image> create(VkDevice device, MemoryAllocator& alloc, const ImageDesc& desc);
    ~Image() { reset(); }
    Image(Image&& o) noexcept { *this = std::move(o); }
    Image& operator=(Image&& o) noexcept;
    Image(const Image&) = delete;
    Image& operator=(const Image&) = delete;

    VkImage handle() const { return m_image; }
    VkImageView view() const { return m_view; }
    const ImageDesc& desc() const { return m_desc; }
    VkExtent2D extent() const { return {m_desc.width, m_desc.height}; }
    VkImageSubresourceRange wholeRange() const { return {m_desc.aspect, 0, m_desc.levels, 0, m_desc.layers}; }
    // What the frame recorder knows of its uses and layout (vk/recorder.h): not part of its value.
    SyncState& sync() const { return m_sync; }
    // A further view of all levels and layers in `format`; the caller destroys it.
    Result<VkImageView> createView(VkFormat format) const;
    // A 2D-array view of one mip level, every layer (for storage writes); the caller destroys it.
    Result<VkImageView> createLevelView(uint32_t level) const;
    void reset();

private:
    VkDevice m_device = VK_NULL_HANDLE;
    MemoryAllocator* m_alloc = nullptr;
    VkImage m_image = VK_NULL_HANDLE;
    VkImageView m_view = VK_NULL_HANDLE;
    ImageDesc m_desc;
    Allocation m_allocation;
    mutable SyncState m_sync;
};

} // namespace penumbra::vk
