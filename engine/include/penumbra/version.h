// Penumbra's version, and what a program's --version prints: the version and the Vulkan
// device and driver that program would render on.
#pragma once

#include <string>
#include <string_view>

namespace penumbra {

// "MAJOR.MINOR.PATCH", the project's version (CMakeLists.txt).
std::string_view version();

// The lines a program's --version prints: "<program> <version>", then the device it would
// render on by default or by `device` (an index or name substring, as RendererCreateInfo's,
// PENUMBRA_DEVICE when empty) with its kind, Vulkan version and driver, or why there is none.
std::string versionReport(std::string_view program, const std::string& device = {});

} // namespace penumbra
