// Device choice: preference order, overrides, and errors that name each device's rejections.
#include <gtest/gtest.h>

#include <vulkan/vulkan.h>

#include "vk/device_select.h"

using namespace penumbra::vk;

namespace {
std::vector<DeviceCandidate> sample() {
    return {{"llvmpipe (LLVM 15.0.6, 256 bits)", DeviceKind::Cpu, "llvmpipe Mesa 22.3.6", VK_API_VERSION_1_3, {}},
            {"Old GPU", DeviceKind::Discrete, "x", VK_API_VERSION_1_1, {"Vulkan 1.1 < 1.3"}},
            {"Laptop iGPU", DeviceKind::Integrated, "y", VK_API_VERSION_1_3, {}},
            {"NVIDIA H100", DeviceKind::Discrete, "z", VK_API_VERSION_1_3, {}}};
}
} // namespace

TEST(DeviceSelect, PrefersDiscreteThenIntegratedThenCpu) {
    auto cs = sample();
    EXPECT_EQ(*chooseDevice(cs, ""), 3u);
    cs.pop_back();
    EXPECT_EQ(*chooseDevice(cs, ""), 2u) << "the discrete device left is rejected";
    cs.pop_back();
    EXPECT_EQ(*chooseDevice(cs, ""), 0u);
}

TEST(DeviceSelect, OverrideByIndexOrName) {
    auto cs = sample();
    EXPECT_EQ(*chooseDevice(cs, "0"), 0u);
    EXPECT_EQ(*chooseDevice(cs, "LLVMPIPE"), 0u) << "case-insensitive substring";
    EXPECT_EQ(*chooseDevice(cs, "h100"), 3u);
}

TEST(DeviceSelect, ErrorsNameTheProblem) {
    auto cs = sample();
    auto rejected = chooseDevice(cs, "old");
    ASSERT_FALSE(rejected);
    EXPECT_NE(rejected.error().message.find("Vulkan 1.1 < 1.3"), std::string::npos) << rejected.error().message;
    auto missing = chooseDevice(cs, "7");
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().kind, penumbra::ErrorKind::BadInput);
    EXPECT_NE(missing.error().message.find("[3] NVIDIA H100"), std::string::npos) << missing.error().message;
    auto none = chooseDevice({cs[1]}, "");
    ASSERT_FALSE(none);
    EXPECT_NE(none.error().message.find("Old GPU (Vulkan 1.1 < 1.3)"), std::string::npos) << none.error().message;
    EXPECT_FALSE(chooseDevice({}, ""));
}
