// The frame recorder's barrier placement (vk/recorder.h planBarriers), from uses and
// SyncStates alone: no device. The GPU tests run every pass under synchronization validation;
// these pin down the decisions themselves, hazard by hazard.
#include <cstdint>

#include <gtest/gtest.h>

#include "vk/recorder.h"

using namespace penumbra::vk;

namespace {

const VkImage kImage = reinterpret_cast<VkImage>(uintptr_t(0x10));
constexpr VkImageSubresourceRange kColor{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};

Use bufferUse(SyncState& s, Access a) {
    return {&s, VK_NULL_HANDLE, {}, a, false};
}
Use imageUse(SyncState& s, Access a, bool discard = false) {
    return {&s, kImage, kColor, a, discard};
}
Barriers plan(const Use& u) {
    return planBarriers(std::span<const Use>(&u, 1));
}

} // namespace

TEST(Recorder, AFirstUseNeedsNoBarrier) {
    SyncState s;
    EXPECT_TRUE(plan(bufferUse(s, use::kComputeWrite)).empty());
    SyncState r;
    EXPECT_TRUE(plan(bufferUse(r, use::kComputeRead)).empty());
}

TEST(Recorder, ReadAfterWriteWaitsForTheWriteAndSeesIt) {
    SyncState s;
    (void)plan(bufferUse(s, use::kComputeWrite));
    const Barriers b = plan(bufferUse(s, use::kFragmentRead));
    ASSERT_TRUE(b.memory);
    EXPECT_TRUE(b.images.empty());
    EXPECT_EQ(b.memory->srcStageMask, use::kCompute);
    EXPECT_EQ(b.memory->srcAccessMask, use::kStorageWrite);
    EXPECT_EQ(b.memory->dstStageMask, use::kFragment);
    EXPECT_EQ(b.memory->dstAccessMask, use::kStorageRead);
    // Seen once by the fragment stage: a second read there needs nothing; another stage does.
    EXPECT_TRUE(plan(bufferUse(s, use::kFragmentRead)).empty());
    const Barriers copy = plan(bufferUse(s, use::kCopySource));
    ASSERT_TRUE(copy.memory);
    EXPECT_EQ(copy.memory->srcStageMask, use::kCompute);
    EXPECT_EQ(copy.memory->dstStageMask, VK_PIPELINE_STAGE_2_COPY_BIT);
}

TEST(Recorder, WriteAfterReadWaitsForEveryReader) {
    SyncState s;
    (void)plan(bufferUse(s, use::kComputeWrite));
    (void)plan(bufferUse(s, use::kFragmentRead));
    (void)plan(bufferUse(s, use::kCopySource));
    const Barriers b = plan(bufferUse(s, use::kComputeWrite));
    ASSERT_TRUE(b.memory);
    EXPECT_EQ(b.memory->srcStageMask, use::kCompute | use::kFragment | VK_PIPELINE_STAGE_2_COPY_BIT);
    EXPECT_EQ(b.memory->srcAccessMask, use::kStorageWrite);
    // Reads only before: an execution dependency.
    SyncState r;
    (void)plan(bufferUse(r, use::kComputeRead));
    const Barriers war = plan(bufferUse(r, use::kComputeWrite));
    ASSERT_TRUE(war.memory);
    EXPECT_EQ(war.memory->srcStageMask, use::kCompute);
    EXPECT_EQ(war.memory->srcAccessMask, VK_ACCESS_2_NONE);
}

TEST(Recorder, WriteAfterWriteWaitsForTheWrite) {
    SyncState s;
    (void)plan(bufferUse(s, use::kComputeReadWrite));
    const Barriers b = plan(bufferUse(s, use::kComputeReadWrite));
    ASSERT_TRUE(b.memory);
    EXPECT_EQ(b.memory->srcAccessMask, use::kStorageWrite);
    EXPECT_EQ(b.memory->dstAccessMask, use::kStorageRead | use::kStorageWrite);
}

TEST(Recorder, ALayoutChangeIsATransitionThatKeepsOrDiscardsTheContents) {
    SyncState s;
    const Barriers first = plan(imageUse(s, use::kColorAttachment, true));
    ASSERT_EQ(first.images.size(), 1u);
    EXPECT_EQ(first.images[0].oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
    EXPECT_EQ(first.images[0].newLayout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(first.images[0].srcStageMask, VK_PIPELINE_STAGE_2_NONE);
    // Same layout: a memory dependency only.
    const Barriers read = plan(imageUse(s, use::kComputeRead));
    EXPECT_TRUE(read.images.empty());
    ASSERT_TRUE(read.memory);
    EXPECT_EQ(read.memory->srcAccessMask, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    // Into a copy's layout, keeping what was written, after the write and the reader.
    const Barriers copy = plan(imageUse(s, use::kCopySource));
    ASSERT_EQ(copy.images.size(), 1u);
    EXPECT_FALSE(copy.memory);
    EXPECT_EQ(copy.images[0].oldLayout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(copy.images[0].newLayout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    EXPECT_EQ(copy.images[0].srcStageMask, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | use::kCompute);
    EXPECT_EQ(copy.images[0].srcAccessMask, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    EXPECT_EQ(s.layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    // The next write discards: from UNDEFINED, after the copy.
    const Barriers again = plan(imageUse(s, use::kColorAttachment, true));
    ASSERT_EQ(again.images.size(), 1u);
    EXPECT_EQ(again.images[0].oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
    EXPECT_EQ(again.images[0].srcStageMask, VK_PIPELINE_STAGE_2_COPY_BIT);
}

TEST(Recorder, AReadAfterATransitionByTheSameStagesNeedsNothing) {
    SyncState s;
    (void)plan(imageUse(s, use::kComputeWrite));
    ASSERT_EQ(plan(imageUse(s, use::kSampled)).images.size(), 1u);
    EXPECT_TRUE(plan(imageUse(s, use::kComputeSampled)).empty()); // compute was in the transition's scope
}

TEST(Recorder, ResourceBoundTwiceIsOneUseBothWays) {
    SyncState s;
    (void)plan(imageUse(s, use::kComputeWrite));
    const Use twice[] = {imageUse(s, use::kComputeRead), imageUse(s, use::kComputeWrite)};
    const Barriers b = planBarriers(twice);
    ASSERT_TRUE(b.memory);
    EXPECT_TRUE(b.images.empty());
    EXPECT_EQ(b.memory->dstAccessMask, use::kStorageRead | use::kStorageWrite);
}

TEST(Recorder, SeveralResourcesShareOneMemoryBarrier) {
    SyncState a, b;
    (void)plan(bufferUse(a, use::kComputeWrite));
    (void)plan(bufferUse(b, use::kCopyDestination));
    const Use both[] = {bufferUse(a, use::kFragmentRead), bufferUse(b, use::kComputeRead)};
    const Barriers out = planBarriers(both);
    ASSERT_TRUE(out.memory);
    EXPECT_EQ(out.memory->srcStageMask, use::kCompute | VK_PIPELINE_STAGE_2_COPY_BIT);
    EXPECT_EQ(out.memory->dstStageMask, use::kFragment | use::kCompute);
}

TEST(Recorder, AnUploadPublishedToEveryReaderNeedsNoBarrierLater) {
    SyncState s;
    (void)plan(bufferUse(s, use::kCopyDestination));
    ASSERT_TRUE(plan(bufferUse(s, use::kAnyRead)).memory);
    EXPECT_TRUE(plan(bufferUse(s, use::kComputeTexels)).empty());
    EXPECT_TRUE(plan(bufferUse(s, use::kVertexRead)).empty());
}

TEST(Recorder, TheHostReadsAfterItsWaitSoTheNextWriteDoesNotWaitForIt) {
    SyncState s;
    (void)plan(bufferUse(s, use::kCopyDestination));
    const Barriers read = plan(bufferUse(s, use::kHostRead));
    ASSERT_TRUE(read.memory);
    EXPECT_EQ(read.memory->dstStageMask, VK_PIPELINE_STAGE_2_HOST_BIT);
    const Barriers next = plan(bufferUse(s, use::kCopyDestination));
    ASSERT_TRUE(next.memory);
    EXPECT_EQ(next.memory->srcStageMask, VK_PIPELINE_STAGE_2_COPY_BIT); // the last write's, not the host's
}

TEST(Recorder, AHostsImageStartsWhereTheHostLeftIt) {
    SyncState s = SyncState::after(VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
    Access a = use::kColorAttachment;
    a.layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    const Barriers b = plan(imageUse(s, a));
    ASSERT_EQ(b.images.size(), 1u);
    EXPECT_EQ(b.images[0].oldLayout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
    EXPECT_EQ(b.images[0].srcStageMask, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
    EXPECT_EQ(b.images[0].srcAccessMask, VK_ACCESS_2_NONE);
}
