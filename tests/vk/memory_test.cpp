// Suballocation on a real device: many small resources share few VkDeviceMemory blocks,
// large ones get their own, and everything is returned.
#include <gtest/gtest.h>

#include "gpu_test.h"
#include "vk/resources.h"

using namespace penumbra;

TEST(DeviceMemory, SmallBuffersShareBlocksAndAreReturned) {
    auto ctx = vk::Context::create(test::contextOptions());
    ASSERT_TRUE(ctx) << ctx.error().message;
    const size_t before = (*ctx)->validationLog().count();
    {
        vk::MemoryAllocator alloc((*ctx)->physicalDevice(), (*ctx)->device());
        std::vector<vk::Buffer> buffers;
        for (int i = 0; i < 200; ++i) {
            auto b = vk::Buffer::create((*ctx)->device(), alloc, 4096 + 16 * i, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                        vk::MemoryUsage::GpuOnly);
            ASSERT_TRUE(b) << b.error().message;
            buffers.push_back(std::move(*b));
        }
        EXPECT_EQ(alloc.blockCount(), 1u) << "200 small buffers fit one 64 MiB block";
        auto big = vk::Buffer::create((*ctx)->device(), alloc, 48u << 20, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                      vk::MemoryUsage::GpuOnly);
        ASSERT_TRUE(big);
        EXPECT_EQ(alloc.blockCount(), 2u) << "a buffer over half a block gets a dedicated allocation";
        auto upload =
            vk::Buffer::create((*ctx)->device(), alloc, 256, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload);
        ASSERT_TRUE(upload);
        EXPECT_NE(upload->mapped(), nullptr) << "upload memory is persistently mapped";
        buffers.clear();
        big->reset();
        upload->reset();
        EXPECT_EQ(alloc.blockCount(), 0u);
        EXPECT_EQ(alloc.bytesInUse(), 0u);
    }
    EXPECT_TRUE(test::noValidationMessagesSince((*ctx)->validationLog(), before));
}
