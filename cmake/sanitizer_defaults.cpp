// Sanitizer defaults compiled into every executable of the asan preset (never into the
// engine library, so a host application keeps its own). Leaks that belong
// to the Vulkan loader, lavapipe/LLVM, the validation layer and the window system are suppressed, so a report
// means a leak in Penumbra's own code.
//
// The loader dlclose()s the driver and the layer at vkDestroyInstance, long before
// LeakSanitizer runs at exit; their leaked blocks would then have stacks in unmapped
// code ("<unknown module>") that no suppression can match. Pinning them with
// RTLD_NODELETE keeps their stacks symbolizable. (The slow unwinder,
// fast_unwind_on_malloc=0, is not an option: with lavapipe it deadlocks the process.)
#include <dlfcn.h>

#include <initializer_list>

extern "C" const char* __asan_default_options() {
    return "detect_leaks=1";
}
// The suppression summary LeakSanitizer prints at exit would be a second line on stderr after
// an error's one line (tests/cli/cli_test.sh holds every error to one line).
extern "C" const char* __lsan_default_options() {
    return "print_suppressions=0";
}
extern "C" const char* __ubsan_default_options() {
    return "print_stacktrace=1:halt_on_error=1";
}
extern "C" const char* __lsan_default_suppressions() {
    return "leak:libvulkan.so\n"
           "leak:libvulkan_lvp.so\n"
           "leak:libLLVM\n"
           "leak:libVkLayer_khronos_validation.so\n"
           // penumbra-viewer's window system: X11, xcb and GLFW keep what they cache until exit
           "leak:libX11.so\n"
           "leak:libxcb\n"
           "leak:libglfw.so\n";
}

namespace {
struct PinVulkanLibraries {
    PinVulkanLibraries() {
        for (const char* lib : {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so"})
            (void)dlopen(lib, RTLD_NOW | RTLD_NODELETE | RTLD_GLOBAL);
    }
} g_pin;
} // namespace
