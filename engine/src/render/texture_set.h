// GPU side of texture binding: the size-class arrays of texture_prep.h in device memory,
// an _SRGB and a _UNORM view of each (one upload serves both colour spaces: the image is
// created with a mutable format), two samplers, and one descriptor set (set kTextureSet)
// that every pass sampling material textures binds. Empty classes get a 1x1 placeholder
// so every binding is valid.
#pragma once

#include <array>

#include "precompute/texture_prep.h"
#include "vk/commands.h"
#include "vk/recorder.h"
#include "vk/resources.h"

namespace penumbra::vk {
class Context;
}

namespace penumbra::render {

// The set layout is the same for every scene: create it once, build pipelines with it.
class TextureSetLayout {
public:
    static Result<TextureSetLayout> create(vk::Context& ctx);
    TextureSetLayout() = default;
    ~TextureSetLayout();
    TextureSetLayout(TextureSetLayout&& o) noexcept { *this = std::move(o); }
    TextureSetLayout& operator=(TextureSetLayout&& o) noexcept;
    VkDescriptorSetLayout handle() const { return m_layout; }

private:
    VkDevice m_device = VK_NULL_HANDLE;
    VkDescriptorSetLayout m_layout = VK_NULL_HANDLE;
};

class TextureSet {
public:
    static Result<TextureSet> upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                     const TextureSetLayout& layout, const precompute::PreparedTextures& textures);
    TextureSet() = default;
    ~TextureSet();
    TextureSet(TextureSet&& o) noexcept { *this = std::move(o); }
    TextureSet& operator=(TextureSet&& o) noexcept;
    VkDescriptorSet set() const { return m_set; }
    // Adds every image of the set, used as `a`, to a command's bindings (the set is bound
    // beside them).
    void declare(vk::Bindings& b, vk::Access a) const;

private:
    Result<void> createViewsAndSamplers(const vk::Context& ctx);
    void writeDescriptors() const;

    VkDevice m_device = VK_NULL_HANDLE;
    std::array<vk::Image, precompute::kTextureClassCount> m_arrays;
    std::array<VkImageView, precompute::kTextureClassCount> m_srgbViews{};
    std::array<VkImageView, precompute::kTextureClassCount> m_linearViews{};
    VkSampler m_linear = VK_NULL_HANDLE;
    VkDescriptorPool m_pool = VK_NULL_HANDLE;
    VkDescriptorSet m_set = VK_NULL_HANDLE;
};

} // namespace penumbra::render
