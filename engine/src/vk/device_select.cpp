// Device choice: preference order and overrides (see device_select.h).
#include "vk/device_select.h"

#include <algorithm>
#include <cctype>

namespace penumbra::vk {

std::string_view toString(DeviceKind k) {
    switch (k) {
    case DeviceKind::Discrete: return "discrete";
    case DeviceKind::Integrated: return "integrated";
    case DeviceKind::Virtual: return "virtual";
    case DeviceKind::Cpu: return "cpu";
    default: return "other";
    }
}

namespace {

std::string lower(std::string_view s) {
    std::string r(s);
    std::transform(r.begin(), r.end(), r.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return r;
}

std::string describe(const std::vector<DeviceCandidate>& cs) {
    std::string s;
    for (size_t i = 0; i < cs.size(); ++i) {
        s += (i ? "; " : "") + std::string("[") + std::to_string(i) + "] " + cs[i].name;
        for (size_t j = 0; j < cs[i].rejections.size(); ++j)
            s += (j ? ", " : " (") + cs[i].rejections[j];
        if (!cs[i].rejections.empty()) s += ")";
    }
    return s;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i)
        s += (i ? ", " : "") + v[i];
    return s;
}

} // namespace

Result<uint32_t> chooseDevice(const std::vector<DeviceCandidate>& cs, std::string_view override) {
    if (cs.empty()) return unsupported("no Vulkan device found (is mesa-vulkan-drivers installed?)");
    if (!override.empty()) {
        const bool isIndex = std::all_of(override.begin(), override.end(), [](char c) { return c >= '0' && c <= '9'; });
        std::vector<uint32_t> matches;
        if (isIndex) {
            unsigned long idx = override.size() > 9 ? cs.size() : std::stoul(std::string(override));
            if (idx < cs.size()) matches.push_back(uint32_t(idx));
        } else {
            for (uint32_t i = 0; i < cs.size(); ++i)
                if (lower(cs[i].name).find(lower(override)) != std::string::npos) matches.push_back(i);
        }
        if (matches.empty())
            return badInput("device '" + std::string(override) +
                            "' matches no Vulkan device; devices: " + describe(cs));
        for (uint32_t i : matches)
            if (cs[i].rejections.empty()) return i;
        const auto& c = cs[matches.front()];
        return unsupported("device '" + c.name + "' cannot run Penumbra: " + joined(c.rejections));
    }
    static constexpr DeviceKind kOrder[] = {DeviceKind::Discrete, DeviceKind::Integrated, DeviceKind::Virtual,
                                            DeviceKind::Cpu, DeviceKind::Other};
    for (DeviceKind kind : kOrder)
        for (uint32_t i = 0; i < cs.size(); ++i)
            if (cs[i].kind == kind && cs[i].rejections.empty()) return i;
    return unsupported("no Vulkan device can run Penumbra: " + describe(cs));
}

} // namespace penumbra::vk
