// Staged buffer upload (see upload.h).
#include "vk/upload.h"

#include <algorithm>

#include "vk/context.h"
#include "vk/sync.h"

namespace penumbra::vk {

namespace {
constexpr VkDeviceSize kMinBufferBytes = 16;
VkDeviceSize aligned16(size_t bytes) {
    return (VkDeviceSize(bytes) + 15) & ~VkDeviceSize(15);
}
} // namespace

Result<void> uploadBuffers(Context& ctx, MemoryAllocator& alloc, Submitter& submitter,
                           std::span<const BufferUpload> parts) {
    VkDeviceSize total = 0;
    for (const BufferUpload& p : parts)
        total += aligned16(p.bytes);
    auto staging = Buffer::create(ctx.device(), alloc, std::max(total, kMinBufferBytes),
                                  VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::Upload);
    PENUMBRA_TRY(staging);
    auto cmd = submitter.begin();
    PENUMBRA_TRY(cmd);
    VkDeviceSize offset = 0;
    for (const BufferUpload& p : parts) {
        auto b = Buffer::create(ctx.device(), alloc, std::max(VkDeviceSize(p.bytes), kMinBufferBytes),
                                p.usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::GpuOnly);
        PENUMBRA_TRY(b);
        *p.target = std::move(*b);
        if (p.bytes == 0) continue;
        staging->upload(p.data, p.bytes, offset);
        VkBufferCopy region{offset, 0, p.bytes};
        vkCmdCopyBuffer(*cmd, staging->handle(), p.target->handle(), 1, &region);
        offset += aligned16(p.bytes);
    }
    memoryBarrier(*cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
    return submitter.submitAndWait(*cmd);
}

} // namespace penumbra::vk
