// What a command does with a resource (Access: stages, accesses, the image layout it needs),
// and what the frame recorder (vk/recorder.h) knows of each resource's last uses (SyncState).
// Passes declare Accesses; only the recorder turns them into barriers and transitions.
#pragma once

#include <array>
#include <cstdint>

#include <vulkan/vulkan.h>

namespace penumbra::vk {

// One use of a resource by a command: in these stages, with these accesses, and (images) in
// this layout. A use whose accesses include a write orders every later use after it.
struct Access {
    VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 access = VK_ACCESS_2_NONE;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED; // images only; UNDEFINED for buffers
};

constexpr VkAccessFlags2 kWriteAccesses =
    VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_HOST_WRITE_BIT |
    VK_ACCESS_2_MEMORY_WRITE_BIT;

// The uses Penumbra's passes make. Storage images and attachments of Penumbra's own images
// stay in GENERAL; sampled images are SHADER_READ_ONLY_OPTIMAL.
namespace use {
constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
constexpr VkPipelineStageFlags2 kFragment = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
constexpr VkPipelineStageFlags2 kVertex = VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT;
constexpr VkAccessFlags2 kStorageRead = VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
constexpr VkAccessFlags2 kStorageWrite = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
constexpr VkAccessFlags2 kSampledRead = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT; // also uniform texel buffers

constexpr Access kComputeRead{kCompute, kStorageRead, VK_IMAGE_LAYOUT_GENERAL};
constexpr Access kComputeWrite{kCompute, kStorageWrite, VK_IMAGE_LAYOUT_GENERAL};
constexpr Access kComputeReadWrite{kCompute, kStorageRead | kStorageWrite, VK_IMAGE_LAYOUT_GENERAL};
constexpr Access kComputeTexels{kCompute, kSampledRead}; // a uniform texel buffer
constexpr Access kComputeSampled{kCompute, kSampledRead, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
constexpr Access kVertexRead{kVertex, kStorageRead};
constexpr Access kVertexTexels{kVertex, kSampledRead}; // a uniform texel buffer
constexpr Access kFragmentRead{kFragment, kStorageRead};
constexpr Access kFragmentTexels{kFragment, kSampledRead};
constexpr Access kFragmentSampled{kFragment, kSampledRead, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
// Sampled by fragment and compute shaders: where uploads and builds leave their images.
constexpr Access kSampled{kFragment | kCompute, kSampledRead, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
constexpr Access kColorAttachment{VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                  VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL};
constexpr Access kDepthAttachment{
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
    VK_IMAGE_LAYOUT_GENERAL};
constexpr Access kCopySource{VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                             VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
constexpr Access kCopyDestination{VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
constexpr Access kFill{VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT}; // vkCmdFillBuffer
constexpr Access kIndirectRead{VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT};
constexpr Access kHostRead{VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT};
// Read by anything later (an uploaded buffer).
constexpr Access kAnyRead{VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT};
} // namespace use

// What the recorder knows of one resource's uses so far; it lives with the resource (every
// vk::Buffer and vk::Image has one), so the knowledge carries over command buffers and frames.
// Commands on one queue are ordered by barriers in later command buffers too.
struct SyncState {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    // The last write (or layout transition, with no access) that later uses must wait for.
    VkPipelineStageFlags2 writeStages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 writeAccess = VK_ACCESS_2_NONE;
    // Stages that read since the last write: a later write waits for them.
    VkPipelineStageFlags2 readStages = VK_PIPELINE_STAGE_2_NONE;
    // Where the last write has been made visible: (stages, accesses) pairs.
    struct Visible {
        VkPipelineStageFlags2 stages;
        VkAccessFlags2 access;
    };
    std::array<Visible, 4> visible{};
    uint32_t visibleCount = 0;

    bool pendingWrite() const { return writeStages != VK_PIPELINE_STAGE_2_NONE || writeAccess != VK_ACCESS_2_NONE; }
    // A resource that something outside the recorder left in `layout`, last used in `stages`
    // (a host's image, its earlier use ordered by the host's semaphore).
    static SyncState after(VkImageLayout layout, VkPipelineStageFlags2 stages) {
        SyncState s;
        s.layout = layout;
        s.writeStages = stages;
        return s;
    }
};

} // namespace penumbra::vk
