// The wavefront path tracer (wavefront.h).
#include "render/passes/wavefront.h"

#include <algorithm>
#include <cassert>

#include "render/device.h"
#include "render/variants.h"
#include "shared/spec_constants.h"
#include "shared/textures.h"
#include "vk/context.h"
#include "vk/faults.h"
#include "wavefront_escape.comp.spv.h"
#include "wavefront_extend.comp.spv.h"
#include "wavefront_finish.comp.spv.h"
#include "wavefront_shade.comp.spv.h"
#include "wavefront_shadow.comp.spv.h"
#include "wavefront_start.comp.spv.h"

namespace penumbra::render {

namespace {

constexpr VkDeviceSize kVec4 = 16;

// The queue buffer's entries: extend, shadow, escape, then one queue per shade key.
uint32_t queueCount(uint32_t keys) {
    return gpu::kWfEntryShade + keys;
}

// Every kernel binds the same set: the path tracer's scene and accumulation, and the state.
std::vector<vk::BindingDesc> bindingsFor() {
    std::vector<vk::BindingDesc> b = PathTracePass::bindings();
    for (uint32_t binding = gpu::kBindWfPathA; binding <= gpu::kBindWfStats; ++binding)
        b.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT});
    for (uint32_t binding = gpu::kBindWfPathATexels; binding <= gpu::kBindWfQueueTexels; ++binding)
        b.push_back({binding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT});
    // Pushed descriptors: every device has maxPushDescriptors >= 32 (lavapipe exactly 32), which
    // is why the state is three buffers of several words a path, not one buffer per quantity.
    assert(b.size() <= 32);
    return b;
}

// What the wavefront needs of the device beyond Vulkan 1.3: subgroup ballots in compute
// shaders (the queue pushes).
Result<void> checkSupport(vk::Context& ctx) {
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &subgroup};
    vkGetPhysicalDeviceProperties2(ctx.physicalDevice(), &props);
    constexpr VkSubgroupFeatureFlags kNeeded = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_BALLOT_BIT;
    if ((subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) == 0 ||
        (subgroup.supportedOperations & kNeeded) != kNeeded)
        return unsupported("the wavefront path tracer needs subgroup basic and ballot operations in compute "
                           "shaders, which " +
                           ctx.deviceInfo().name + " does not offer");
    return {};
}

} // namespace

std::string shadeKeyName(uint32_t bits) {
    static const std::pair<uint32_t, const char*> kNames[] = {
        {gpu::kShadeEmissive, "emissive"}, {gpu::kShadeNormalMap, "normal-map"}, {gpu::kShadeAlphaMask, "alpha-mask"},
        {gpu::kShadePattern, "pattern"},   {gpu::kShadeMirror, "mirror"},        {gpu::kShadeLambert, "lambert"}};
    std::string out;
    for (const auto& [bit, name] : kNames)
        if (bits & bit) {
            if (!out.empty()) out += '+';
            out += name;
        }
    return out.empty() ? "plain" : out;
}

Result<WavefrontTargets> WavefrontTargets::create(RenderDevice& device, uint32_t capacity, uint32_t shadowSlots,
                                                  uint32_t keys) {
    constexpr VkBufferUsageFlags kState =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    constexpr VkBufferUsageFlags kHeads =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    WavefrontTargets t;
    t.capacity = capacity;
    t.shadowSlots = shadowSlots;
    t.keys = keys;
    const VkDeviceSize paths = capacity;
    const VkDeviceSize slots = std::max<VkDeviceSize>(shadowSlots, 1); // a binding needs a buffer
    const struct {
        vk::Buffer* buffer;
        VkDeviceSize bytes;
        VkBufferUsageFlags usage;
    } buffers[] = {{&t.pathA, kVec4 * gpu::kWfStateWords * paths, kState},
                   {&t.pathB, kVec4 * gpu::kWfStateWords * paths, kState},
                   {&t.shadow, kVec4 * gpu::kWfShadowWords * paths * slots, kState},
                   {&t.headsA, 2 * sizeof(gpu::QueueHeadGpu), kHeads},
                   {&t.headsB, (1 + keys) * sizeof(gpu::QueueHeadGpu), kHeads},
                   {&t.queues, 4 * paths * queueCount(keys), kState}};
    for (const auto& b : buffers)
        PENUMBRA_ASSIGN(*b.buffer, vk::Buffer::create(device.ctx.device(), device.alloc, b.bytes, b.usage,
                                                      vk::MemoryUsage::GpuOnly));
    VkDevice d = device.ctx.device();
    PENUMBRA_ASSIGN(t.pathATexels, vk::BufferView::create(d, t.pathA, VK_FORMAT_R32G32B32A32_UINT));
    PENUMBRA_ASSIGN(t.pathBTexels, vk::BufferView::create(d, t.pathB, VK_FORMAT_R32G32B32A32_UINT));
    PENUMBRA_ASSIGN(t.shadowTexels, vk::BufferView::create(d, t.shadow, VK_FORMAT_R32G32B32A32_UINT));
    PENUMBRA_ASSIGN(t.queueTexels, vk::BufferView::create(d, t.queues, VK_FORMAT_R32_UINT));
    PENUMBRA_ASSIGN(t.stats, vk::Buffer::create(device.ctx.device(), device.alloc,
                                                (gpu::kWfKernelShade + keys) * sizeof(gpu::KernelStatsGpu),
                                                kState | VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback));
    return t;
}

uint32_t WavefrontPass::shadowSlots(const Variant& variant, uint32_t lightCount) {
    const PathVariant& v = variant.path;
    const bool lightSamples = v.sampling != gpu::kSamplingBrdf;
    return (v.punctualLights ? lightCount : 0) + (lightSamples && v.envSampling != gpu::kEnvSamplingNone ? 1 : 0) +
           (lightSamples && v.emitterSampling ? 1 : 0);
}

WavefrontPass::Launch WavefrontPass::launchFor(const vk::Context& ctx, const Variant& variant, uint64_t pixels,
                                               uint32_t spp, uint32_t shadowSlots) {
    const VkPhysicalDeviceLimits& limits = ctx.properties().limits;
    const uint32_t keys = uint32_t(variant.keys.size());
    // The largest buffers: state A and B, the shadow slots, the queues; in bytes for a storage
    // buffer's range, in texels for its view.
    const uint64_t slotWords = gpu::kWfShadowWords * std::max(shadowSlots, 1u);
    const uint64_t texels = std::max<uint64_t>({gpu::kWfStateWords, slotWords, queueCount(keys)});
    const uint64_t bytes =
        std::max<uint64_t>(kVec4 * std::max<uint64_t>(gpu::kWfStateWords, slotWords), 4 * queueCount(keys));
    const uint64_t maxTexels = vk::faults().capTexelBufferElements(limits.maxTexelBufferElements);
    const uint64_t paths = std::min(limits.maxStorageBufferRange / bytes, maxTexels / texels);
    const uint64_t fits = std::max<uint64_t>(paths / gpu::kWfGroup * gpu::kWfGroup, gpu::kWfGroup);
    // A dispatch over the launch has one workgroup per kWfGroup paths, in x.
    const uint64_t groups = uint64_t(ctx.properties().limits.maxComputeWorkGroupCount[0]) * gpu::kWfGroup;
    const uint64_t most = std::min(fits, groups);
    uint64_t batch = variant.path.fromGBuffer ? 1 : std::clamp<uint64_t>(kBatchPaths / pixels, 1, std::max(spp, 1u));
    batch = std::max<uint64_t>(std::min(batch, most / pixels), 1);
    return {uint32_t(std::min(pixels * batch, most)), uint32_t(batch)};
}

Result<WavefrontPass> WavefrontPass::create(const PassContext& pc, const Variant& variant) {
    PENUMBRA_TRY(checkSupport(pc.ctx));
    const std::vector<vk::BindingDesc> bindings = bindingsFor();
    const VkDescriptorSetLayout sets[] = {pc.textures};
    const uint32_t keys = uint32_t(variant.keys.size());
    auto constantsFor = [&](const MaterialFeatures& features, uint32_t bits) {
        PathVariant v = variant.path;
        v.features = features;
        std::vector<vk::SpecConstant> c = PathTracePass::constants(v);
        c.push_back({gpu::kSpecWfShadeKeys, keys});
        c.push_back({gpu::kSpecWfShadeBits, bits});
        return c;
    };
    const std::vector<vk::SpecConstant> common = constantsFor(variant.path.features, 0);
    WavefrontPass p;
    p.m_fromGBuffer = variant.path.fromGBuffer;
    PENUMBRA_ASSIGN(p.m_start, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_wavefront_start_comp), bindings,
                                                     sizeof(gpu::WavefrontStartParams), common, sets));
    const struct {
        vk::Pipeline* pipeline;
        vk::SpirvCode code;
    } kernels[] = {{&p.m_extend, PENUMBRA_SPIRV(kSpirv_wavefront_extend_comp)},
                   {&p.m_escape, PENUMBRA_SPIRV(kSpirv_wavefront_escape_comp)},
                   {&p.m_shadow, PENUMBRA_SPIRV(kSpirv_wavefront_shadow_comp)},
                   {&p.m_finish, PENUMBRA_SPIRV(kSpirv_wavefront_finish_comp)}};
    for (const auto& k : kernels)
        PENUMBRA_ASSIGN(*k.pipeline,
                        vk::Pipeline::compute(pc.ctx, k.code, bindings, sizeof(gpu::WavefrontParams), common, sets));
    for (const ShadeKey& key : variant.keys) {
        uint32_t bits = key.bits;
        // The switch strategy can shade a mirror as Lambert: it takes light samples then.
        if (variant.path.normalStrategy == gpu::kNormalStrategySwitch) bits &= ~gpu::kShadeMirror;
        MaterialFeatures features = key.features;
        // What the frame's effects force or leave out, as for the whole scene.
        const MaterialFeatures scene = variant.path.features;
        features.anyAlphaMask = features.anyAlphaMask && scene.anyAlphaMask;
        features.anyPattern = features.anyPattern && scene.anyPattern;
        features.normalClasses =
            scene.normalClasses == (1u << gpu::kTextureClasses) - 1u ? scene.normalClasses : features.normalClasses;
        vk::Pipeline shade;
        PENUMBRA_ASSIGN(shade, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_wavefront_shade_comp), bindings,
                                                     sizeof(gpu::WavefrontParams), constantsFor(features, bits), sets));
        p.m_shade.push_back(std::move(shade));
        p.m_shadeBits.push_back(bits);
    }
    return p;
}

void WavefrontPass::record(vk::Recorder& rec, const GpuScene& scene, const GpuBvh& bvh, const LightingTable& table,
                           const GBuffer& gbuffer, const PathAccumulation& accum, const WavefrontTargets& state,
                           const gpu::PathTraceParams& params, uint32_t samples, bool resetStats) const {
    using namespace vk::use;
    vk::Bindings b;
    PathTracePass::bind(b, scene, bvh, table, gbuffer, accum);
    const vk::Buffer* stateBuffers[] = {&state.pathA,  &state.pathB,  &state.shadow, &state.headsA,
                                        &state.headsB, &state.queues, &state.stats};
    for (uint32_t i = 0; i < std::size(stateBuffers); ++i)
        b.storageBuffer(gpu::kBindWfPathA + i, *stateBuffers[i], kComputeReadWrite);
    b.texelBuffer(gpu::kBindWfPathATexels, state.pathA, state.pathATexels, kComputeTexels)
        .texelBuffer(gpu::kBindWfPathBTexels, state.pathB, state.pathBTexels, kComputeTexels)
        .texelBuffer(gpu::kBindWfShadowTexels, state.shadow, state.shadowTexels, kComputeTexels)
        .texelBuffer(gpu::kBindWfQueueTexels, state.queues, state.queueTexels, kComputeTexels);
    const VkDescriptorSet sets[] = {scene.textures.set()};

    rec.beginPass(kName);
    if (resetStats) rec.fill(state.stats, 0);
    gpu::WavefrontParams wp{};
    wp.size = params.size;
    wp.sampleIndex = params.sampleIndex;
    wp.seed = params.seed;
    wp.maxDepth = params.maxDepth;
    wp.rouletteDepth = params.rouletteDepth;
    wp.jitterNdc = params.jitterNdc;
    wp.envTableSize = params.envTableSize;
    wp.radianceClamp = params.radianceClamp;
    wp.emitterCount = params.emitterCount;
    wp.capacity = state.capacity;
    wp.shadowSlots = state.shadowSlots;
    gpu::WavefrontStartParams sp{};
    sp.camera = params.camera;
    sp.size = params.size;
    sp.sampleIndex = params.sampleIndex;
    sp.seed = params.seed;
    sp.jitterNdc = params.jitterNdc;
    sp.maxDepth = params.maxDepth;
    sp.capacity = state.capacity;
    constexpr VkDeviceSize kHead = sizeof(gpu::QueueHeadGpu);
    const bool shadows = state.shadowSlots > 0;
    const uint64_t pixels = uint64_t(params.size.x) * params.size.y;
    assert(samples == 1 || pixels * samples <= state.capacity);
    wp.batch = sp.batch = samples;
    for (uint64_t base = 0; base < pixels; base += state.capacity) {
        wp.pathBase = sp.pathBase = uint32_t(base);
        wp.stripePixels = sp.stripePixels = uint32_t(std::min<uint64_t>(state.capacity, pixels - base));
        wp.pathCount = sp.pathCount = wp.stripePixels * samples; // samples > 1: one stripe of all pixels
        rec.fill(state.headsA, 0);
        rec.fill(state.headsB, 0);
        rec.dispatch(m_start, sp, b, {(sp.pathCount + gpu::kWfGroup - 1) / gpu::kWfGroup, 1, 1}, sets);
        for (uint32_t depth = 0; depth <= params.maxDepth; ++depth) {
            wp.depth = depth;
            if (depth > 0 || !m_fromGBuffer) {
                wp.kernel = gpu::kWfKernelExtend;
                rec.dispatchIndirect(m_extend, wp, b, state.headsA, gpu::kWfQueueExtend * kHead, sets);
                rec.fill(state.headsA, 0);
            }
            wp.kernel = gpu::kWfKernelEscape;
            rec.dispatchIndirect(m_escape, wp, b, state.headsB, gpu::kWfQueueEscape * kHead, sets);
            if (depth < params.maxDepth) {
                for (uint32_t k = 0; k < m_shade.size(); ++k) {
                    wp.kernel = gpu::kWfKernelShade + k;
                    rec.dispatchIndirect(m_shade[k], wp, b, state.headsB, (gpu::kWfQueueShade + k) * kHead, sets);
                }
                if (shadows) {
                    wp.kernel = gpu::kWfKernelShadow;
                    rec.dispatchIndirect(m_shadow, wp, b, state.headsA, gpu::kWfQueueShadow * kHead, sets);
                }
            }
            rec.fill(state.headsB, 0);
        }
        wp.kernel = gpu::kWfKernelFinish;
        rec.dispatch(m_finish, wp, b, {(wp.stripePixels + gpu::kWfGroup - 1) / gpu::kWfGroup, 1, 1}, sets);
    }
    rec.require(vk::Use::of(state.stats, kHostRead));
    rec.endPass();
}

std::vector<WavefrontKernelStats> WavefrontPass::stats(const WavefrontTargets& state) const {
    const auto* s = static_cast<const gpu::KernelStatsGpu*>(state.stats.mapped());
    std::vector<WavefrontKernelStats> out;
    if (!s) return out;
    auto wide = [](uint32_t low, uint32_t high) { return (uint64_t(high) << 32) | low; };
    auto add = [&](const char* name, uint32_t kernel, uint32_t bits) {
        const gpu::KernelStatsGpu& k = s[kernel];
        out.push_back({name, kernel >= gpu::kWfKernelShade, bits, k.dispatches, wide(k.itemsLow, k.itemsHigh),
                       wide(k.lanesLow, k.lanesHigh)});
    };
    add("start", gpu::kWfKernelStart, 0);
    add("extend", gpu::kWfKernelExtend, 0);
    add("escape", gpu::kWfKernelEscape, 0);
    for (uint32_t k = 0; k < m_shade.size(); ++k)
        add("shade", gpu::kWfKernelShade + k, m_shadeBits[k]);
    add("shadow", gpu::kWfKernelShadow, 0);
    add("finish", gpu::kWfKernelFinish, 0);
    return out;
}

} // namespace penumbra::render
