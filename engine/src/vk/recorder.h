// The frame recorder: the one place Penumbra writes barriers and layout transitions. A pass
// declares what each command reads and writes (a Use per resource: vk/sync.h's Access), most
// often through the Bindings it pushes; the recorder compares each Use with what the resource's
// SyncState says of its earlier uses and places the barriers that order them, batched into one
// vkCmdPipelineBarrier2 before the command:
//   - a layout the use needs that the image is not in: a transition (from UNDEFINED when the
//     use discards the contents);
//   - a write before: read-after-write and write-after-write wait for it and see it;
//   - reads before a write: write-after-read waits for them;
//   - reads after reads: nothing.
// It also records the GPU timestamps around each named pass (beginPass/endPass), after the
// pass's first barrier, so a pass's time is its own commands'.
//
//   vk::Recorder rec(ctx, cmd, &timer);
//   rec.beginPass("deferred");
//   rec.dispatch(pipeline, params, vk::Bindings().storageBuffer(0, mean, vk::use::kComputeReadWrite), groups);
//   rec.endPass();
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "vk/pipeline.h"
#include "vk/resources.h"
#include "vk/sync.h"

namespace penumbra::vk {

class Context;
class Submitter;
class TimestampQueries;

// One resource and how a command uses it.
struct Use {
    SyncState* state = nullptr;
    VkImage image = VK_NULL_HANDLE; // VK_NULL_HANDLE: a buffer
    VkImageSubresourceRange range{};
    Access access;
    bool discard = false; // images: the command does not need the contents from before

    static Use of(const Buffer& b, Access a) { return {&b.sync(), VK_NULL_HANDLE, {}, a, false}; }
    static Use of(const Image& i, Access a, bool discard = false) {
        return {&i.sync(), i.handle(), i.wholeRange(), a, discard};
    }
    // An image Penumbra does not own (a host's), tracked in `state` for this recording.
    static Use external(VkImage image, VkImageAspectFlags aspect, SyncState& state, Access a) {
        return {&state, image, {aspect, 0, 1, 0, 1}, a, false};
    }
};

// A command's descriptor set 0, pushed when it records, together with each resource's Use.
// Resources it reads through other sets (the texture set) are added with also().
class Bindings {
public:
    Bindings& storageBuffer(uint32_t binding, const Buffer& b, Access a);
    Bindings& texelBuffer(uint32_t binding, const Buffer& b, const BufferView& view, Access a);
    Bindings& storageImage(uint32_t binding, const Image& i, Access a, VkImageView view = VK_NULL_HANDLE);
    Bindings& sampledImage(uint32_t binding, const Image& i, VkImageView view, VkSampler sampler, Access a);
    Bindings& also(const Use& u);

    const PushDescriptors& descriptors() const { return m_descriptors; }
    std::span<const Use> uses() const { return m_uses; }

private:
    PushDescriptors m_descriptors;
    std::vector<Use> m_uses;
};

// The barriers that order a command's uses after the earlier uses of their resources: one
// memory barrier for the buffers and the images that keep their layout, one image barrier per
// transition. planBarriers() updates the uses' SyncStates as if they were recorded.
struct Barriers {
    std::optional<VkMemoryBarrier2> memory;
    std::vector<VkImageMemoryBarrier2> images;
    bool empty() const { return !memory && images.empty(); }
};
Barriers planBarriers(std::span<const Use> uses);

// One attachment of a draw: its Use's layout is the attachment layout.
struct Attachment {
    Use use;
    VkImageView view = VK_NULL_HANDLE;
    VkAttachmentLoadOp load = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    VkAttachmentStoreOp store = VK_ATTACHMENT_STORE_OP_STORE;
    VkClearValue clear{};
};

struct RenderTargets {
    std::vector<Attachment> colors;
    std::optional<Attachment> depth;
    VkExtent2D extent{};
};

class Recorder {
public:
    // `timer` (optional) receives the passes' timestamps; it is reset by the caller.
    Recorder(const Context& ctx, VkCommandBuffer cmd, TimestampQueries* timer = nullptr)
        : m_ctx(&ctx), m_cmd(cmd), m_timer(timer) {}
    ~Recorder() { endPass(); }
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    VkCommandBuffer cmd() const { return m_cmd; }
    const Context& context() const { return *m_ctx; }

    // The commands until endPass() are one pass in FrameTimings (`name` must outlive the
    // timer's drain: a string literal).
    void beginPass(const char* name);
    void endPass();

    // Orders these uses after every earlier use of their resources (barriers as needed).
    void require(std::span<const Use> uses);
    void require(const Use& u) { require(std::span<const Use>(&u, 1)); }

    template <typename Params>
    void dispatch(const Pipeline& p, const Params& params, const Bindings& b, glm::uvec3 groups,
                  std::span<const VkDescriptorSet> extraSets = {}) {
        dispatchRaw(p, &params, sizeof(Params), b, groups, extraSets);
    }
    // A dispatch whose group counts the device reads from `args` at `offset` (a
    // VkDispatchIndirectCommand a shader wrote).
    template <typename Params>
    void dispatchIndirect(const Pipeline& p, const Params& params, const Bindings& b, const Buffer& args,
                          VkDeviceSize offset, std::span<const VkDescriptorSet> extraSets = {}) {
        dispatchIndirectRaw(p, &params, sizeof(Params), b, args, offset, extraSets);
    }
    // A draw of `vertices` vertices (no vertex buffers) into `targets`, inside one rendering.
    template <typename Params>
    void draw(const Pipeline& p, const Params& params, const Bindings& b, const RenderTargets& targets,
              uint32_t vertices, std::span<const VkDescriptorSet> extraSets = {}) {
        drawRaw(p, &params, sizeof(Params), b, targets, vertices, extraSets);
    }

    void fill(const Buffer& b, uint32_t value); // every byte of the buffer, as 32-bit words
    void copy(const Buffer& src, const Buffer& dst, std::span<const VkBufferCopy> regions);
    void copy(const Buffer& src, const Buffer& dst); // the whole of src
    void copy(const Buffer& src, const Image& dst, std::span<const VkBufferImageCopy> regions, bool discard);
    void copy(const Image& src, const Buffer& dst, std::span<const VkBufferImageCopy> regions);

private:
    void dispatchRaw(const Pipeline& p, const void* params, uint32_t bytes, const Bindings& b, glm::uvec3 groups,
                     std::span<const VkDescriptorSet> extraSets);
    void dispatchIndirectRaw(const Pipeline& p, const void* params, uint32_t bytes, const Bindings& b,
                             const Buffer& args, VkDeviceSize offset, std::span<const VkDescriptorSet> extraSets);
    void drawRaw(const Pipeline& p, const void* params, uint32_t bytes, const Bindings& b, const RenderTargets& targets,
                 uint32_t vertices, std::span<const VkDescriptorSet> extraSets);
    void bind(const Pipeline& p, const void* params, uint32_t bytes, const Bindings& b,
              std::span<const VkDescriptorSet> extraSets) const;

    const Context* m_ctx;
    VkCommandBuffer m_cmd;
    TimestampQueries* m_timer;
    const char* m_pendingPass = nullptr; // named, its first timestamp not written yet
    bool m_passOpen = false;
};

// Records `commands` into a command buffer of their own, submits it and waits for it: an
// upload or a one-time build whose inputs die with the caller.
Result<void> recordAndWait(const Context& ctx, Submitter& submitter, const std::function<void(Recorder&)>& commands);

} // namespace penumbra::vk
