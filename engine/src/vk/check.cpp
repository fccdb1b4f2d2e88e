// VkResult names for error messages.
#include "vk/check.h"

namespace penumbra::vk {

const char* resultName(VkResult r) {
    switch (r) {
#define PENUMBRA_CASE(x)                                                                                               \
    case x: return #x;
        PENUMBRA_CASE(VK_SUCCESS)
        PENUMBRA_CASE(VK_NOT_READY)
        PENUMBRA_CASE(VK_TIMEOUT)
        PENUMBRA_CASE(VK_INCOMPLETE)
        PENUMBRA_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        PENUMBRA_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        PENUMBRA_CASE(VK_ERROR_INITIALIZATION_FAILED)
        PENUMBRA_CASE(VK_ERROR_DEVICE_LOST)
        PENUMBRA_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        PENUMBRA_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        PENUMBRA_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        PENUMBRA_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        PENUMBRA_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        PENUMBRA_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        PENUMBRA_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        PENUMBRA_CASE(VK_ERROR_FRAGMENTED_POOL)
        PENUMBRA_CASE(VK_ERROR_UNKNOWN)
        PENUMBRA_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        PENUMBRA_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        PENUMBRA_CASE(VK_ERROR_FRAGMENTATION)
        PENUMBRA_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
        PENUMBRA_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef PENUMBRA_CASE
    default: return "VK_RESULT_UNKNOWN";
    }
}

Error vkError(VkResult r, const char* expr, const char* file, int line) {
    return renderFailure(std::string("Vulkan call failed with ") + resultName(r) + ": " + expr + " at " + file + ":" +
                         std::to_string(line));
}

} // namespace penumbra::vk
