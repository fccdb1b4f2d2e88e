// Pipeline creation and push descriptors (see pipeline.h).
#include "vk/pipeline.h"

#include <cassert>
#include <utility>

#include "vk/check.h"
#include "vk/context.h"

namespace penumbra::vk {

namespace {

struct ShaderModule {
    VkDevice device = VK_NULL_HANDLE;
    VkShaderModule module = VK_NULL_HANDLE;
    ~ShaderModule() {
        if (module) vkDestroyShaderModule(device, module, nullptr);
    }
};

Result<void> createModule(VkDevice device, SpirvCode code, ShaderModule& out) {
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = code.bytes;
    info.pCode = code.words;
    out.device = device;
    PENUMBRA_VK_CHECK(vkCreateShaderModule(device, &info, nullptr, &out.module));
    return {};
}

VkPipelineShaderStageCreateInfo stage(VkShaderStageFlagBits s, VkShaderModule m) {
    VkPipelineShaderStageCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage = s;
    info.module = m;
    info.pName = "main";
    return info;
}

// Specialisation constants by id as 32-bit values; `entries` and `values` must outlive the
// info's use.
VkSpecializationInfo specialization(std::span<const SpecConstant> constants,
                                    std::vector<VkSpecializationMapEntry>& entries, std::vector<uint32_t>& values) {
    entries.clear();
    values.clear();
    for (const SpecConstant& c : constants) {
        entries.push_back({c.id, uint32_t(values.size() * sizeof(uint32_t)), sizeof(uint32_t)});
        values.push_back(c.value);
    }
    VkSpecializationInfo info{};
    info.mapEntryCount = uint32_t(entries.size());
    info.pMapEntries = entries.data();
    info.dataSize = values.size() * sizeof(uint32_t);
    info.pData = values.data();
    return info;
}

} // namespace

Result<void> Pipeline::createLayout(std::span<const BindingDesc> bindings, uint32_t pushBytes,
                                    VkShaderStageFlags stages, std::span<const VkDescriptorSetLayout> extraSets) {
    std::vector<VkDescriptorSetLayoutBinding> lb;
    for (const auto& b : bindings)
        lb.push_back({b.binding, b.type, 1, b.stages, nullptr});
    VkDescriptorSetLayoutCreateInfo set{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    set.bindingCount = uint32_t(lb.size());
    set.pBindings = lb.data();
    PENUMBRA_VK_CHECK(vkCreateDescriptorSetLayout(m_device, &set, nullptr, &m_setLayout));
    VkPushConstantRange range{stages, 0, pushBytes};
    std::vector<VkDescriptorSetLayout> sets{m_setLayout};
    sets.insert(sets.end(), extraSets.begin(), extraSets.end());
    VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    info.setLayoutCount = uint32_t(sets.size());
    info.pSetLayouts = sets.data();
    info.pushConstantRangeCount = pushBytes ? 1 : 0;
    info.pPushConstantRanges = &range;
    PENUMBRA_VK_CHECK(vkCreatePipelineLayout(m_device, &info, nullptr, &m_layout));
    m_pushStages = stages;
    return {};
}

Result<Pipeline> Pipeline::compute(Context& ctx, SpirvCode code, std::span<const BindingDesc> bindings,
                                   uint32_t pushConstantBytes, std::span<const SpecConstant> constants,
                                   std::span<const VkDescriptorSetLayout> extraSets) {
    Pipeline p;
    p.m_device = ctx.device();
    p.m_bindPoint = VK_PIPELINE_BIND_POINT_COMPUTE;
    PENUMBRA_TRY(p.createLayout(bindings, pushConstantBytes, VK_SHADER_STAGE_COMPUTE_BIT, extraSets));
    ShaderModule module;
    PENUMBRA_TRY(createModule(p.m_device, code, module));
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = stage(VK_SHADER_STAGE_COMPUTE_BIT, module.module);
    std::vector<VkSpecializationMapEntry> entries;
    std::vector<uint32_t> values;
    const VkSpecializationInfo spec = specialization(constants, entries, values);
    if (!constants.empty()) info.stage.pSpecializationInfo = &spec;
    info.layout = p.m_layout;
    PENUMBRA_VK_CHECK(vkCreateComputePipelines(p.m_device, VK_NULL_HANDLE, 1, &info, nullptr, &p.m_pipeline));
    return p;
}

Result<Pipeline> Pipeline::graphics(Context& ctx, const GraphicsDesc& d) {
    Pipeline p;
    p.m_device = ctx.device();
    p.m_bindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    PENUMBRA_TRY(p.createLayout(d.bindings, d.pushConstantBytes, d.pushConstantStages, d.extraSets));
    ShaderModule vs, fs;
    PENUMBRA_TRY(createModule(p.m_device, d.vertex, vs));
    PENUMBRA_TRY(createModule(p.m_device, d.fragment, fs));
    VkPipelineShaderStageCreateInfo stages[] = {stage(VK_SHADER_STAGE_VERTEX_BIT, vs.module),
                                                stage(VK_SHADER_STAGE_FRAGMENT_BIT, fs.module)};
    std::vector<VkSpecializationMapEntry> entries;
    std::vector<uint32_t> values;
    const VkSpecializationInfo spec = specialization(d.fragmentConstants, entries, values);
    if (!d.fragmentConstants.empty()) stages[1].pSpecializationInfo = &spec;

    VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = d.cullMode;
    raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = d.depthFormat != VK_FORMAT_UNDEFINED;
    depth.depthWriteEnable = depth.depthTestEnable && d.depthWrite;
    depth.depthCompareOp = d.depthCompare;
    std::vector<VkPipelineColorBlendAttachmentState> blends(d.colorFormats.size());
    for (auto& b : blends)
        b.colorWriteMask = 0xF;
    VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = uint32_t(blends.size());
    blend.pAttachments = blends.data();
    VkDynamicState dynamics[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamics;
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = uint32_t(d.colorFormats.size());
    rendering.pColorAttachmentFormats = d.colorFormats.data();
    rendering.depthAttachmentFormat = d.depthFormat;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertexInput;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = p.m_layout;
    PENUMBRA_VK_CHECK(vkCreateGraphicsPipelines(p.m_device, VK_NULL_HANDLE, 1, &info, nullptr, &p.m_pipeline));
    return p;
}

Pipeline& Pipeline::operator=(Pipeline&& o) noexcept {
    if (this != &o) {
        reset();
        std::swap(m_device, o.m_device);
        std::swap(m_setLayout, o.m_setLayout);
        std::swap(m_layout, o.m_layout);
        std::swap(m_pipeline, o.m_pipeline);
        std::swap(m_bindPoint, o.m_bindPoint);
        std::swap(m_pushStages, o.m_pushStages);
    }
    return *this;
}

void Pipeline::reset() {
    if (m_pipeline) vkDestroyPipeline(m_device, m_pipeline, nullptr);
    if (m_layout) vkDestroyPipelineLayout(m_device, m_layout, nullptr);
    if (m_setLayout) vkDestroyDescriptorSetLayout(m_device, m_setLayout, nullptr);
    m_pipeline = VK_NULL_HANDLE;
    m_layout = VK_NULL_HANDLE;
    m_setLayout = VK_NULL_HANDLE;
}

VkWriteDescriptorSet& PushDescriptors::next(uint32_t binding, VkDescriptorType type) {
    assert(m_count < kMax);
    VkWriteDescriptorSet& w = m_writes[m_count];
    w = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = binding;
    w.descriptorCount = 1;
    w.descriptorType = type;
    return w;
}

PushDescriptors& PushDescriptors::storageBuffer(uint32_t binding, VkBuffer buffer) {
    m_buffers[m_count] = {buffer, 0, VK_WHOLE_SIZE};
    next(binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    ++m_count;
    return *this;
}

PushDescriptors& PushDescriptors::uniformTexelBuffer(uint32_t binding, VkBufferView view) {
    m_texelViews[m_count] = view;
    next(binding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER);
    ++m_count;
    return *this;
}

PushDescriptors& PushDescriptors::storageImage(uint32_t binding, VkImageView view) {
    m_images[m_count] = {VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL};
    next(binding, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE);
    ++m_count;
    return *this;
}

PushDescriptors& PushDescriptors::sampledImage(uint32_t binding, VkImageView view, VkSampler sampler) {
    m_images[m_count] = {sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    next(binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
    ++m_count;
    return *this;
}

void PushDescriptors::push(const Context& ctx, VkCommandBuffer cmd, const Pipeline& p) const {
    // The writes point into this object's arrays only now, so copies and moves stay valid.
    std::array<VkWriteDescriptorSet, kMax> writes = m_writes;
    for (size_t i = 0; i < m_count; ++i) {
        switch (writes[i].descriptorType) {
        case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: writes[i].pBufferInfo = &m_buffers[i]; break;
        case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER: writes[i].pTexelBufferView = &m_texelViews[i]; break;
        default: writes[i].pImageInfo = &m_images[i]; break;
        }
    }
    ctx.cmdPushDescriptorSet(cmd, p.bindPoint(), p.layout(), 0, uint32_t(m_count), writes.data());
}

} // namespace penumbra::vk
