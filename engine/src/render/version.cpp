// Penumbra's version and the --version report (penumbra/version.h).
#include "penumbra/version.h"

#include "penumbra/renderer.h"

namespace penumbra {

std::string_view version() {
    return PENUMBRA_VERSION_STRING;
}

std::string versionReport(std::string_view program, const std::string& device) {
    std::string out = std::string(program) + " " + std::string(version()) + "\n";
    RendererCreateInfo info;
    info.device = device;
    auto renderer = Renderer::create(info);
    if (!renderer) return out + "device: none: " + renderer.error().message + "\n";
    const DeviceReport& d = renderer->device();
    return out + "device: " + d.name + " [" + d.kind + ", Vulkan " + d.apiVersion + "]\ndriver: " + d.driver + "\n";
}

} // namespace penumbra
