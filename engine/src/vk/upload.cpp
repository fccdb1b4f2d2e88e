// Staged buffer upload (see upload.h).
#include "vk/upload.h"

#include <algorithm>

#include "vk/context.h"
#include "vk/recorder.h"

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
    for (const BufferUpload& p : parts)
        PENUMBRA_ASSIGN(*p.target, Buffer::create(ctx.device(), alloc, std::max(VkDeviceSize(p.bytes), kMinBufferBytes),
                                                  p.usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::GpuOnly));
    return recordAndWait(ctx, submitter, [&](Recorder& rec) {
        VkDeviceSize offset = 0;
        std::vector<Use> published;
        for (const BufferUpload& p : parts) {
            published.push_back(Use::of(*p.target, use::kAnyRead));
            if (p.bytes == 0) continue;
            staging->upload(p.data, p.bytes, offset);
            const VkBufferCopy region{offset, 0, p.bytes};
            rec.copy(*staging, *p.target, std::span(&region, 1));
            offset += aligned16(p.bytes);
        }
        rec.require(published); // whatever reads the buffers later sees the copies
    });
}

} // namespace penumbra::vk
