// Texture arrays on the GPU: upload with mips, views, samplers, descriptor set.
#include "render/texture_set.h"

#include <utility>

#include "shared/textures.h"
#include "vk/check.h"
#include "vk/context.h"

namespace penumbra::render {

Result<TextureSetLayout> TextureSetLayout::create(vk::Context& ctx) {
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    const VkShaderStageFlags stages = VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;
    for (uint32_t c = 0; c < precompute::kTextureClassCount; ++c) {
        bindings.push_back({gpu::kBindTexturesSrgb + c, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, 1, stages, nullptr});
        bindings.push_back({gpu::kBindTexturesLinear + c, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, 1, stages, nullptr});
    }
    bindings.push_back({gpu::kBindSamplerLinear, VK_DESCRIPTOR_TYPE_SAMPLER, 1, stages, nullptr});
    VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = uint32_t(bindings.size());
    info.pBindings = bindings.data();
    TextureSetLayout l;
    l.m_device = ctx.device();
    PENUMBRA_VK_CHECK(vkCreateDescriptorSetLayout(l.m_device, &info, nullptr, &l.m_layout));
    return l;
}

TextureSetLayout& TextureSetLayout::operator=(TextureSetLayout&& o) noexcept {
    std::swap(m_device, o.m_device);
    std::swap(m_layout, o.m_layout);
    return *this;
}

TextureSetLayout::~TextureSetLayout() {
    if (m_layout) vkDestroyDescriptorSetLayout(m_device, m_layout, nullptr);
}

namespace {

// Copies every level of every layer from `staging` (starting at `offset`, layers one after
// another, levels within a layer one after another) into `image`, then makes it
// shader-readable.
void recordUpload(vk::Recorder& rec, const vk::Buffer& staging, VkDeviceSize offset, const vk::Image& image,
                  const precompute::TextureArrayData& a) {
    const VkImageAspectFlags color = VK_IMAGE_ASPECT_COLOR_BIT;
    std::vector<VkBufferImageCopy> regions;
    for (uint32_t layer = 0; layer < a.layers.size(); ++layer)
        for (uint32_t level = 0, side = a.side; level < a.levels; ++level, side = std::max(side / 2, 1u)) {
            VkBufferImageCopy r{};
            r.bufferOffset = offset;
            r.imageSubresource = {color, level, layer, 1};
            r.imageExtent = {side, side, 1};
            regions.push_back(r);
            offset += VkDeviceSize(side) * side * 4;
        }
    // An empty class's placeholder is never written: it goes to the sampled layout as it is.
    if (!regions.empty()) rec.copy(staging, image, regions, true);
    rec.require(vk::Use::of(image, vk::use::kSampled));
}

} // namespace

Result<TextureSet> TextureSet::upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                      const TextureSetLayout& layout, const precompute::PreparedTextures& textures) {
    TextureSet t;
    t.m_device = ctx.device();
    VkDeviceSize total = 0;
    for (const auto& a : textures.arrays)
        for (const auto& layer : a.layers)
            total += layer.size();
    auto staging = vk::Buffer::create(ctx.device(), alloc, std::max<VkDeviceSize>(total, 16),
                                      VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload);
    PENUMBRA_TRY(staging);
    for (uint32_t c = 0; c < precompute::kTextureClassCount; ++c) {
        const precompute::TextureArrayData& a = textures.arrays[c];
        // An empty class gets a 1x1 single-level placeholder so that its bindings are valid.
        const bool empty = a.layers.empty();
        vk::ImageDesc desc{empty ? 1 : a.side, empty ? 1 : a.side, VK_FORMAT_R8G8B8A8_UNORM,
                           VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT};
        desc.layers = empty ? 1 : uint32_t(a.layers.size());
        desc.levels = empty ? 1 : a.levels;
        desc.arrayView = true;
        desc.srgbAlias = true;
        PENUMBRA_ASSIGN(t.m_arrays[c], vk::Image::create(ctx.device(), alloc, desc));
    }
    PENUMBRA_TRY(vk::recordAndWait(ctx, submitter, [&](vk::Recorder& rec) { // the staging buffer dies with this scope
        VkDeviceSize offset = 0;
        for (uint32_t c = 0; c < precompute::kTextureClassCount; ++c) {
            const precompute::TextureArrayData& a = textures.arrays[c];
            recordUpload(rec, *staging, offset, t.m_arrays[c], a);
            for (const auto& layer : a.layers) {
                staging->upload(layer.data(), layer.size(), offset);
                offset += layer.size();
            }
        }
    }));
    PENUMBRA_TRY(t.createViewsAndSamplers(ctx));
    VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, 2 * precompute::kTextureClassCount},
                                    {VK_DESCRIPTOR_TYPE_SAMPLER, 2}};
    VkDescriptorPoolCreateInfo pool{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool.maxSets = 1;
    pool.poolSizeCount = 2;
    pool.pPoolSizes = sizes;
    PENUMBRA_VK_CHECK(vkCreateDescriptorPool(t.m_device, &pool, nullptr, &t.m_pool));
    VkDescriptorSetLayout setLayout = layout.handle();
    VkDescriptorSetAllocateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    setInfo.descriptorPool = t.m_pool;
    setInfo.descriptorSetCount = 1;
    setInfo.pSetLayouts = &setLayout;
    PENUMBRA_VK_CHECK(vkAllocateDescriptorSets(t.m_device, &setInfo, &t.m_set));
    t.writeDescriptors();
    return t;
}

void TextureSet::declare(vk::Bindings& b, vk::Access a) const {
    for (const vk::Image& image : m_arrays)
        b.also(vk::Use::of(image, a));
}

Result<void> TextureSet::createViewsAndSamplers(const vk::Context& ctx) {
    for (uint32_t c = 0; c < precompute::kTextureClassCount; ++c) {
        auto srgb = m_arrays[c].createView(VK_FORMAT_R8G8B8A8_SRGB);
        PENUMBRA_TRY(srgb);
        m_srgbViews[c] = *srgb;
        m_linearViews[c] = m_arrays[c].view(); // owned by the image
    }
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = info.minFilter = VK_FILTER_LINEAR;
    info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    // Wrap modes are applied in the shader per texture (lib/textures.glsl): one sampler serves all.
    info.addressModeU = info.addressModeV = info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    info.maxLod = VK_LOD_CLAMP_NONE;
    PENUMBRA_VK_CHECK(vkCreateSampler(ctx.device(), &info, nullptr, &m_linear));
    return {};
}

void TextureSet::writeDescriptors() const {
    std::array<VkDescriptorImageInfo, 2 * precompute::kTextureClassCount + 1> infos{};
    std::array<VkWriteDescriptorSet, 2 * precompute::kTextureClassCount + 1> writes{};
    auto write = [&](size_t i, uint32_t binding, VkDescriptorType type, VkDescriptorImageInfo info) {
        infos[i] = info;
        writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[i].dstSet = m_set;
        writes[i].dstBinding = binding;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = type;
        writes[i].pImageInfo = &infos[i];
    };
    const VkImageLayout readOnly = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    for (uint32_t c = 0; c < precompute::kTextureClassCount; ++c) {
        write(2 * c, gpu::kBindTexturesSrgb + c, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, {nullptr, m_srgbViews[c], readOnly});
        write(2 * c + 1, gpu::kBindTexturesLinear + c, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE,
              {nullptr, m_linearViews[c], readOnly});
    }
    write(2 * precompute::kTextureClassCount, gpu::kBindSamplerLinear, VK_DESCRIPTOR_TYPE_SAMPLER,
          {m_linear, nullptr, {}});
    vkUpdateDescriptorSets(m_device, uint32_t(writes.size()), writes.data(), 0, nullptr);
}

TextureSet& TextureSet::operator=(TextureSet&& o) noexcept {
    if (this != &o) {
        std::swap(m_device, o.m_device);
        std::swap(m_arrays, o.m_arrays);
        std::swap(m_srgbViews, o.m_srgbViews);
        std::swap(m_linearViews, o.m_linearViews);
        std::swap(m_linear, o.m_linear);
        std::swap(m_pool, o.m_pool);
        std::swap(m_set, o.m_set);
    }
    return *this;
}

TextureSet::~TextureSet() {
    if (!m_device) return;
    for (VkImageView v : m_srgbViews)
        if (v) vkDestroyImageView(m_device, v, nullptr);
    if (m_linear) vkDestroySampler(m_device, m_linear, nullptr);
    if (m_pool) vkDestroyDescriptorPool(m_device, m_pool, nullptr); // frees m_set
}

} // namespace penumbra::render
