// The frame recorder (recorder.h): barriers from declared uses, and the commands that carry them.
#include "vk/recorder.h"

#include <cassert>

#include "vk/commands.h"
#include "vk/context.h"
#include "vk/timestamps.h"

namespace penumbra::vk {

namespace {

constexpr VkPipelineStageFlags2 kAllStages = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;

// Whether the last write is already visible to reads `reads` in `stages`.
bool visibleTo(const SyncState& st, VkPipelineStageFlags2 stages, VkAccessFlags2 reads) {
    for (uint32_t i = 0; i < st.visibleCount; ++i) {
        const SyncState::Visible& v = st.visible[i];
        const bool everyStage = (v.stages & kAllStages) != 0 || (stages & ~v.stages) == 0;
        const bool everyAccess = (reads & ~v.access) == 0 || (v.access & VK_ACCESS_2_MEMORY_READ_BIT) != 0;
        if (everyStage && everyAccess) return true;
    }
    return false;
}

void addVisible(SyncState& st, VkPipelineStageFlags2 stages, VkAccessFlags2 reads) {
    if (st.visibleCount == st.visible.size()) { // forget the oldest: at worst a barrier more
        for (uint32_t i = 1; i < st.visibleCount; ++i)
            st.visible[i - 1] = st.visible[i];
        --st.visibleCount;
    }
    st.visible[st.visibleCount++] = {stages, reads};
}

void afterWrite(SyncState& st, VkPipelineStageFlags2 stages, VkAccessFlags2 writes) {
    st.writeStages = stages;
    st.writeAccess = writes;
    st.readStages = VK_PIPELINE_STAGE_2_NONE;
    st.visibleCount = 0;
}

void afterRead(SyncState& st, VkPipelineStageFlags2 stages) {
    if (stages != VK_PIPELINE_STAGE_2_HOST_BIT) st.readStages |= stages; // the host reads after its wait
}

// Adds one resource's dependencies to `out`: the buffers' and same-layout images' merged
// into the one memory barrier, an image barrier per transition.
void addMemory(Barriers& out, VkPipelineStageFlags2 srcStages, VkAccessFlags2 srcAccess, Access dst) {
    if (srcStages == VK_PIPELINE_STAGE_2_NONE) return; // nothing earlier to wait for
    if (!out.memory) out.memory = VkMemoryBarrier2{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    out.memory->srcStageMask |= srcStages;
    out.memory->srcAccessMask |= srcAccess;
    out.memory->dstStageMask |= dst.stages;
    out.memory->dstAccessMask |= dst.access;
}

void addTransition(Barriers& out, const Use& u, const SyncState& st, Access dst) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = st.writeStages | st.readStages;
    b.srcAccessMask = st.writeAccess;
    b.dstStageMask = dst.stages;
    b.dstAccessMask = dst.access;
    b.oldLayout = u.discard ? VK_IMAGE_LAYOUT_UNDEFINED : st.layout;
    b.newLayout = dst.layout;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = u.image;
    b.subresourceRange = u.range;
    out.images.push_back(b);
}

// One resource's use, against what its state says of the uses before; updates the state.
void order(const Use& u, Barriers& out) {
    SyncState& st = *u.state;
    const Access a = u.access;
    const VkAccessFlags2 writes = a.access & kWriteAccesses, reads = a.access & ~kWriteAccesses;
    if (u.image && a.layout != VK_IMAGE_LAYOUT_UNDEFINED && a.layout != st.layout) {
        addTransition(out, u, st, a);
        st.layout = a.layout;
        // The transition is a write that the use's stages see; later uses order after them.
        afterWrite(st, a.stages, writes);
        if (!writes) {
            addVisible(st, a.stages, reads);
            afterRead(st, a.stages);
        }
        return;
    }
    if (writes) {
        // After a write: wait for it and make it visible; after reads only: wait for them.
        addMemory(out, st.writeStages | st.readStages, st.writeAccess, a);
        afterWrite(st, a.stages, writes);
        return;
    }
    if (st.pendingWrite() && !visibleTo(st, a.stages, reads)) {
        addMemory(out, st.writeStages, st.writeAccess, a);
        addVisible(st, a.stages, reads);
    }
    afterRead(st, a.stages);
}

} // namespace

Bindings& Bindings::storageBuffer(uint32_t binding, const Buffer& b, Access a) {
    m_descriptors.storageBuffer(binding, b.handle());
    m_uses.push_back(Use::of(b, a));
    return *this;
}

Bindings& Bindings::texelBuffer(uint32_t binding, const Buffer& b, const BufferView& view, Access a) {
    m_descriptors.uniformTexelBuffer(binding, view.handle());
    m_uses.push_back(Use::of(b, a));
    return *this;
}

Bindings& Bindings::storageImage(uint32_t binding, const Image& i, Access a, VkImageView view) {
    m_descriptors.storageImage(binding, view ? view : i.view());
    m_uses.push_back(Use::of(i, a));
    return *this;
}

Bindings& Bindings::sampledImage(uint32_t binding, const Image& i, VkImageView view, VkSampler sampler, Access a) {
    m_descriptors.sampledImage(binding, view, sampler);
    m_uses.push_back(Use::of(i, a));
    return *this;
}

Bindings& Bindings::also(const Use& u) {
    m_uses.push_back(u);
    return *this;
}

void Recorder::beginPass(const char* name) {
    endPass();
    m_pendingPass = name;
}

void Recorder::endPass() {
    if (m_pendingPass) require(std::span<const Use>{}); // a pass without commands still gets its span
    if (m_passOpen && m_timer) m_timer->end(m_cmd);
    m_passOpen = false;
}

Barriers planBarriers(std::span<const Use> uses) {
    // One use per resource: a command that binds a resource twice uses it both ways.
    std::vector<Use> merged;
    merged.reserve(uses.size());
    for (const Use& u : uses) {
        Use* same = nullptr;
        for (Use& m : merged)
            if (m.state == u.state) same = &m;
        if (!same) {
            merged.push_back(u);
            continue;
        }
        assert(same->access.layout == u.access.layout || u.access.layout == VK_IMAGE_LAYOUT_UNDEFINED);
        same->access.stages |= u.access.stages;
        same->access.access |= u.access.access;
        same->discard = same->discard && u.discard;
    }
    Barriers out;
    for (const Use& u : merged)
        order(u, out);
    return out;
}

void Recorder::require(std::span<const Use> uses) {
    const Barriers b = planBarriers(uses);
    if (!b.empty()) {
        VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.memoryBarrierCount = b.memory ? 1 : 0;
        dep.pMemoryBarriers = b.memory ? &*b.memory : nullptr;
        dep.imageMemoryBarrierCount = uint32_t(b.images.size());
        dep.pImageMemoryBarriers = b.images.data();
        vkCmdPipelineBarrier2(m_cmd, &dep);
    }
    if (m_pendingPass) {
        if (m_timer) m_timer->begin(m_cmd, m_pendingPass);
        m_pendingPass = nullptr;
        m_passOpen = true;
    }
}

void Recorder::bind(const Pipeline& p, const void* params, uint32_t bytes, const Bindings& b,
                    std::span<const VkDescriptorSet> extraSets) const {
    vkCmdBindPipeline(m_cmd, p.bindPoint(), p.handle());
    if (bytes) vkCmdPushConstants(m_cmd, p.layout(), p.pushStages(), 0, bytes, params);
    b.descriptors().push(*m_ctx, m_cmd, p);
    if (!extraSets.empty())
        vkCmdBindDescriptorSets(m_cmd, p.bindPoint(), p.layout(), 1, uint32_t(extraSets.size()), extraSets.data(), 0,
                                nullptr);
}

void Recorder::dispatchRaw(const Pipeline& p, const void* params, uint32_t bytes, const Bindings& b, glm::uvec3 groups,
                           std::span<const VkDescriptorSet> extraSets) {
    require(b.uses());
    bind(p, params, bytes, b, extraSets);
    vkCmdDispatch(m_cmd, groups.x, groups.y, groups.z);
}

void Recorder::dispatchIndirectRaw(const Pipeline& p, const void* params, uint32_t bytes, const Bindings& b,
                                   const Buffer& args, VkDeviceSize offset,
                                   std::span<const VkDescriptorSet> extraSets) {
    std::vector<Use> uses(b.uses().begin(), b.uses().end());
    uses.push_back(Use::of(args, use::kIndirectRead));
    require(uses);
    bind(p, params, bytes, b, extraSets);
    vkCmdDispatchIndirect(m_cmd, args.handle(), offset);
}

void Recorder::drawRaw(const Pipeline& p, const void* params, uint32_t bytes, const Bindings& b,
                       const RenderTargets& targets, uint32_t vertices, std::span<const VkDescriptorSet> extraSets) {
    std::vector<Use> uses(b.uses().begin(), b.uses().end());
    for (const Attachment& a : targets.colors)
        uses.push_back(a.use);
    if (targets.depth) uses.push_back(targets.depth->use);
    require(uses);
    const auto info = [](const Attachment& a) {
        VkRenderingAttachmentInfo r{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        r.imageView = a.view;
        r.imageLayout = a.use.access.layout;
        r.loadOp = a.load;
        r.storeOp = a.store;
        r.clearValue = a.clear;
        return r;
    };
    std::vector<VkRenderingAttachmentInfo> colors;
    for (const Attachment& a : targets.colors)
        colors.push_back(info(a));
    VkRenderingAttachmentInfo depth{};
    if (targets.depth) depth = info(*targets.depth);
    VkRenderingInfo r{VK_STRUCTURE_TYPE_RENDERING_INFO};
    r.renderArea = {{0, 0}, targets.extent};
    r.layerCount = 1;
    r.colorAttachmentCount = uint32_t(colors.size());
    r.pColorAttachments = colors.data();
    r.pDepthAttachment = targets.depth ? &depth : nullptr;
    vkCmdBeginRendering(m_cmd, &r);
    const VkViewport viewport{0.0f, 0.0f, float(targets.extent.width), float(targets.extent.height), 0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, targets.extent};
    vkCmdSetViewport(m_cmd, 0, 1, &viewport);
    vkCmdSetScissor(m_cmd, 0, 1, &scissor);
    bind(p, params, bytes, b, extraSets);
    vkCmdDraw(m_cmd, vertices, 1, 0, 0);
    vkCmdEndRendering(m_cmd);
}

void Recorder::fill(const Buffer& b, uint32_t value) {
    require(Use::of(b, use::kFill));
    vkCmdFillBuffer(m_cmd, b.handle(), 0, VK_WHOLE_SIZE, value);
}

void Recorder::copy(const Buffer& src, const Buffer& dst, std::span<const VkBufferCopy> regions) {
    const Use uses[] = {Use::of(src, use::kCopySource), Use::of(dst, use::kCopyDestination)};
    require(uses);
    vkCmdCopyBuffer(m_cmd, src.handle(), dst.handle(), uint32_t(regions.size()), regions.data());
}

void Recorder::copy(const Buffer& src, const Buffer& dst) {
    const VkBufferCopy whole{0, 0, src.size()};
    copy(src, dst, std::span<const VkBufferCopy>(&whole, 1));
}

void Recorder::copy(const Buffer& src, const Image& dst, std::span<const VkBufferImageCopy> regions, bool discard) {
    const Use uses[] = {Use::of(src, use::kCopySource), Use::of(dst, use::kCopyDestination, discard)};
    require(uses);
    vkCmdCopyBufferToImage(m_cmd, src.handle(), dst.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           uint32_t(regions.size()), regions.data());
}

void Recorder::copy(const Image& src, const Buffer& dst, std::span<const VkBufferImageCopy> regions) {
    const Use uses[] = {Use::of(src, use::kCopySource), Use::of(dst, use::kCopyDestination)};
    require(uses);
    vkCmdCopyImageToBuffer(m_cmd, src.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.handle(),
                           uint32_t(regions.size()), regions.data());
}

Result<void> recordAndWait(const Context& ctx, Submitter& submitter, const std::function<void(Recorder&)>& commands) {
    auto cmd = submitter.begin();
    PENUMBRA_TRY(cmd);
    {
        Recorder rec(ctx, *cmd);
        commands(rec);
    }
    return submitter.submitAndWait(*cmd);
}

} // namespace penumbra::vk
