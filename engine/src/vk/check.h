// PENUMBRA_VK_CHECK: always on. A Vulkan call that fails where failure is not expected
// (out of memory, device lost) turns into a RenderFailure naming the VkResult, the
// expression and file:line, returned from the enclosing function (which returns a Result).
#pragma once

#include <string>

#include <vulkan/vulkan.h>

#include "penumbra/error.h"

namespace penumbra::vk {

const char* resultName(VkResult r);
Error vkError(VkResult r, const char* expr, const char* file, int line);

} // namespace penumbra::vk

#define PENUMBRA_VK_CHECK(expr)                                                                                        \
    do {                                                                                                               \
        if (VkResult penumbraVkResult_ = (expr); penumbraVkResult_ < 0)                                                \
            return ::penumbra::vk::vkError(penumbraVkResult_, #expr, __FILE__, __LINE__);                              \
    } while (0)
