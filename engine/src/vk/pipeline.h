// Compute and graphics pipelines (dynamic rendering: no VkRenderPass), each with its own
// push-descriptor set layout and push-constant range. PushDescriptors collects the
// resources of one dispatch or draw and pushes them with vkCmdPushDescriptorSetKHR.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

#include "penumbra/error.h"

namespace penumbra::vk {

class Context;

// SPIR-V embedded by cmake/Shaders.cmake: PENUMBRA_SPIRV(kSpirv_raster_vert).
struct SpirvCode {
    const uint32_t* words = nullptr;
    size_t bytes = 0;
};
#define PENUMBRA_SPIRV(array)                                                                                          \
    ::penumbra::vk::SpirvCode {                                                                                        \
        array, sizeof(array)                                                                                           \
    }

struct BindingDesc {
    uint32_t binding;
    VkDescriptorType type;
    VkShaderStageFlags stages;
};

// One specialisation constant: the shader's constant_id (named in shaders/shared/spec_constants.h)
// and its 32-bit value.
struct SpecConstant {
    uint32_t id;
    uint32_t value;
};

struct GraphicsDesc {
    SpirvCode vertex;
    SpirvCode fragment;
    std::vector<VkFormat> colorFormats;
    VkFormat depthFormat = VK_FORMAT_UNDEFINED; // no depth attachment
    VkCullModeFlags cullMode = VK_CULL_MODE_NONE;
    VkCompareOp depthCompare = VK_COMPARE_OP_LESS;
    bool depthWrite = true;
    std::vector<BindingDesc> bindings;            // set 0, pushed per draw
    std::vector<VkDescriptorSetLayout> extraSets; // sets 1, 2, ...: bound with vkCmdBindDescriptorSets
    uint32_t pushConstantBytes = 0;
    VkShaderStageFlags pushConstantStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    std::vector<SpecConstant> fragmentConstants; // the fragment stage's specialisation constants
};

class Pipeline {
public:
    Pipeline() = default;
    // `constants` are the shader's specialisation constants by id.
    // `extraSets` are sets 1, 2, ... (bound with vkCmdBindDescriptorSets).
    static Result<Pipeline> compute(Context& ctx, SpirvCode code, std::span<const BindingDesc> bindings,
                                    uint32_t pushConstantBytes, std::span<const SpecConstant> constants = {},
                                    std::span<const VkDescriptorSetLayout> extraSets = {});
    static Result<Pipeline> graphics(Context& ctx, const GraphicsDesc& desc);
    ~Pipeline() { reset(); }
    Pipeline(Pipeline&& o) noexcept { *this = std::move(o); }
    Pipeline& operator=(Pipeline&& o) noexcept;
    Pipeline(const Pipeline&) = delete;
    Pipeline& operator=(const Pipeline&) = delete;

    VkPipeline handle() const { return m_pipeline; }
    VkPipelineLayout layout() const { return m_layout; }
    VkPipelineBindPoint bindPoint() const { return m_bindPoint; }
    VkShaderStageFlags pushStages() const { return m_pushStages; }
    void reset();

private:
    Result<void> createLayout(std::span<const BindingDesc> bindings, uint32_t pushBytes, VkShaderStageFlags stages,
                              std::span<const VkDescriptorSetLayout> extraSets = {});

    VkDevice m_device = VK_NULL_HANDLE;
    VkDescriptorSetLayout m_setLayout = VK_NULL_HANDLE;
    VkPipelineLayout m_layout = VK_NULL_HANDLE;
    VkPipeline m_pipeline = VK_NULL_HANDLE;
    VkPipelineBindPoint m_bindPoint = VK_PIPELINE_BIND_POINT_COMPUTE;
    VkShaderStageFlags m_pushStages = 0;
};

class PushDescriptors {
public:
    PushDescriptors& storageBuffer(uint32_t binding, VkBuffer buffer);
    PushDescriptors& uniformTexelBuffer(uint32_t binding, VkBufferView view);
    PushDescriptors& storageImage(uint32_t binding, VkImageView view);                    // layout GENERAL
    PushDescriptors& sampledImage(uint32_t binding, VkImageView view, VkSampler sampler); // SHADER_READ_ONLY
    void push(const Context& ctx, VkCommandBuffer cmd, const Pipeline& pipeline) const;

private:
    static constexpr size_t kMax = 32; // every push-descriptor device binds at least 32
    VkWriteDescriptorSet& next(uint32_t binding, VkDescriptorType type);
    std::array<VkWriteDescriptorSet, kMax> m_writes{};
    std::array<VkDescriptorBufferInfo, kMax> m_buffers{};
    std::array<VkDescriptorImageInfo, kMax> m_images{};
    std::array<VkBufferView, kMax> m_texelViews{};
    size_t m_count = 0;
};

} // namespace penumbra::vk
