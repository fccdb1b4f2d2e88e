// Buffer and Image creation and release.
#include "vk/resources.h"

#include "vk/check.h"

namespace penumbra::vk {

Result<Buffer> Buffer::create(VkDevice device, MemoryAllocator& alloc, VkDeviceSize size, VkBufferUsageFlags usage,
                              MemoryUsage memory) {
    Buffer b;
    b.m_device = device;
    b.m_alloc = &alloc;
    b.m_size = size;
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    PENUMBRA_VK_CHECK(vkCreateBuffer(device, &info, nullptr, &b.m_buffer));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, b.m_buffer, &req);
    auto a = alloc.allocate(req, memory, ResourceKind::Buffer);
    PENUMBRA_TRY(a);
    b.m_allocation = *a;
    PENUMBRA_VK_CHECK(vkBindBufferMemory(device, b.m_buffer, a->memory, a->offset));
    return b;
}

Result<BufferView> BufferView::create(VkDevice device, const Buffer& buffer, VkFormat format, VkDeviceSize offset,
                                      VkDeviceSize range) {
    BufferView v;
    v.m_device = device;
    VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    info.buffer = buffer.handle();
    info.format = format;
    info.offset = offset;
    info.range = range;
    PENUMBRA_VK_CHECK(vkCreateBufferView(device, &info, nullptr, &v.m_view));
    return v;
}

void BufferView::reset() {
    if (m_view != VK_NULL_HANDLE) vkDestroyBufferView(m_device, m_view, nullptr);
    m_view = VK_NULL_HANDLE;
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        reset();
        std::swap(m_device, o.m_device);
        std::swap(m_alloc, o.m_alloc);
        std::swap(m_buffer, o.m_buffer);
        std::swap(m_size, o.m_size);
        std::swap(m_allocation, o.m_allocation);
        std::swap(m_sync, o.m_sync);
    }
    return *this;
}

void Buffer::reset() {
    if (m_buffer) vkDestroyBuffer(m_device, m_buffer, nullptr);
    if (m_alloc && m_allocation.memory) m_alloc->free(m_allocation);
    m_buffer = VK_NULL_HANDLE;
    m_allocation = {};
    m_size = 0;
    m_sync = {};
}

Result<Image> Image::create(VkDevice device, MemoryAllocator& alloc, const ImageDesc& desc) {
    Image img;
    img.m_device = device;
    img.m_alloc = &alloc;
    img.m_desc = desc;
    const VkFormat aliases[] = {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R8G8B8A8_SRGB};
    VkImageFormatListCreateInfo formatList{VK_STRUCTURE_TYPE_IMAGE_FORMAT_LIST_CREATE_INFO};
    formatList.viewFormatCount = 2;
    formatList.pViewFormats = aliases;
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    if (desc.srgbAlias) {
        info.pNext = &formatList;
        info.flags = VK_IMAGE_CREATE_MUTABLE_FORMAT_BIT;
    }
    if (desc.cube) info.flags |= VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT;
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = desc.format;
    info.extent = {desc.width, desc.height, 1};
    info.mipLevels = desc.levels;
    info.arrayLayers = desc.layers;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = desc.usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    PENUMBRA_VK_CHECK(vkCreateImage(device, &info, nullptr, &img.m_image));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device, img.m_image, &req);
    auto a = alloc.allocate(req, MemoryUsage::GpuOnly, ResourceKind::Image);
    PENUMBRA_TRY(a);
    img.m_allocation = *a;
    PENUMBRA_VK_CHECK(vkBindImageMemory(device, img.m_image, a->memory, a->offset));

    auto view = img.createView(desc.format);
    PENUMBRA_TRY(view);
    img.m_view = *view;
    return img;
}

Result<VkImageView> Image::createView(VkFormat format) const {
    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = m_image;
    view.viewType = m_desc.cube                               ? VK_IMAGE_VIEW_TYPE_CUBE
                    : (m_desc.arrayView || m_desc.layers > 1) ? VK_IMAGE_VIEW_TYPE_2D_ARRAY
                                                              : VK_IMAGE_VIEW_TYPE_2D;
    view.format = format;
    view.subresourceRange = {m_desc.aspect, 0, m_desc.levels, 0, m_desc.layers};
    VkImageView handle = VK_NULL_HANDLE;
    PENUMBRA_VK_CHECK(vkCreateImageView(m_device, &view, nullptr, &handle));
    return handle;
}

Result<VkImageView> Image::createLevelView(uint32_t level) const {
    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = m_image;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    view.format = m_desc.format;
    view.subresourceRange = {m_desc.aspect, level, 1, 0, m_desc.layers};
    VkImageView handle = VK_NULL_HANDLE;
    PENUMBRA_VK_CHECK(vkCreateImageView(m_device, &view, nullptr, &handle));
    return handle;
}

Image& Image::operator=(Image&& o) noexcept {
    if (this != &o) {
        reset();
        std::swap(m_device, o.m_device);
        std::swap(m_alloc, o.m_alloc);
        std::swap(m_image, o.m_image);
        std::swap(m_view, o.m_view);
        std::swap(m_desc, o.m_desc);
        std::swap(m_allocation, o.m_allocation);
        std::swap(m_sync, o.m_sync);
    }
    return *this;
}

void Image::reset() {
    if (m_view) vkDestroyImageView(m_device, m_view, nullptr);
    if (m_image) vkDestroyImage(m_device, m_image, nullptr);
    if (m_alloc && m_allocation.memory) m_alloc->free(m_allocation);
    m_view = VK_NULL_HANDLE;
    m_image = VK_NULL_HANDLE;
    m_allocation = {};
    m_sync = {};
}

} // namespace penumbra::vk
