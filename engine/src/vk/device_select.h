// Device choice as a pure function, so it is unit-tested without a Vulkan driver:
// candidates carry what the driver reported and the reasons Penumbra cannot use them.
// Order of preference: discrete, integrated, virtual, CPU; the first such device wins.
// An override (--device or PENUMBRA_DEVICE) is an index or a case-insensitive name substring.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "penumbra/error.h"

namespace penumbra::vk {

enum class DeviceKind { Discrete, Integrated, Virtual, Cpu, Other };
std::string_view toString(DeviceKind k);

struct DeviceCandidate {
    std::string name;
    DeviceKind kind = DeviceKind::Other;
    std::string driver; // "<driverName> <driverInfo>", e.g. "llvmpipe Mesa 22.3.6 (LLVM 15.0.6)"
    uint32_t apiVersion = 0;
    std::vector<std::string> rejections; // empty: usable
};

// Index of the device to use, or an error that names every candidate and its rejections.
Result<uint32_t> chooseDevice(const std::vector<DeviceCandidate>& candidates, std::string_view override);

} // namespace penumbra::vk
