// The whole-settings check every render makes first (penumbra/settings.h has the enums' names).
#pragma once

#include "penumbra/error.h"
#include "penumbra/settings.h"

namespace penumbra {

// Sizes, counts and ranges of `s` on their own, before the device or the scene is consulted.
Result<void> validateSettings(const RenderSettings& s);

} // namespace penumbra
