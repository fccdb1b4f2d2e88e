// RangeAllocator: alignment, exhaustion, coalescing; chooseMemoryType: required vs preferred.
#include <gtest/gtest.h>

#include "vk/memory.h"

using penumbra::vk::RangeAllocator;

TEST(RangeAllocator, AlignsAndExhausts) {
    RangeAllocator a(1024);
    auto x = a.allocate(100, 1);
    auto y = a.allocate(100, 256);
    ASSERT_TRUE(x && y);
    EXPECT_EQ(*x, 0u);
    EXPECT_EQ(*y, 256u);
    EXPECT_EQ(a.freeBytes(), 1024u - 200u);
    EXPECT_FALSE(a.allocate(1024, 1)) << "more than what is free";
    EXPECT_FALSE(a.allocate(16, 3)) << "alignment must be a power of two";
    EXPECT_FALSE(a.allocate(0, 1)) << "zero-size allocations are refused";
}

TEST(RangeAllocator, CoalescesOnFree) {
    RangeAllocator a(4096);
    std::vector<VkDeviceSize> offsets;
    for (int i = 0; i < 16; ++i)
        offsets.push_back(*a.allocate(256, 256));
    EXPECT_EQ(a.freeBytes(), 0u);
    EXPECT_FALSE(a.allocate(1, 1));
    // Free in a scattered order; the list must merge back to one range.
    for (int i : {3, 1, 2, 0, 15, 8, 9, 4, 5, 6, 7, 10, 12, 11, 14, 13})
        a.free(offsets[i], 256);
    EXPECT_EQ(a.freeBytes(), 4096u);
    EXPECT_EQ(a.freeRangeCount(), 1u);
    EXPECT_EQ(*a.allocate(4096, 4096), 0u);
}

TEST(RangeAllocator, IgnoresDoubleFree) {
    RangeAllocator a(1024);
    auto x = *a.allocate(512, 1);
    a.free(x, 512);
    a.free(x, 512);
    EXPECT_EQ(a.freeBytes(), 1024u);
}

TEST(MemoryType, RequiredThenPreferred) {
    VkPhysicalDeviceMemoryProperties p{};
    p.memoryTypeCount = 3;
    p.memoryTypes[0].propertyFlags = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    p.memoryTypes[1].propertyFlags = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    p.memoryTypes[2].propertyFlags =
        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
    using penumbra::vk::chooseMemoryType;
    const auto hv = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    EXPECT_EQ(chooseMemoryType(p, 0b111, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT), 0u);
    EXPECT_EQ(chooseMemoryType(p, 0b111, hv, VK_MEMORY_PROPERTY_HOST_CACHED_BIT), 2u);
    EXPECT_EQ(chooseMemoryType(p, 0b011, hv, VK_MEMORY_PROPERTY_HOST_CACHED_BIT), 1u) << "type bits restrict";
    EXPECT_EQ(chooseMemoryType(p, 0b001, hv, 0), UINT32_MAX) << "no type has the required flags";
}
