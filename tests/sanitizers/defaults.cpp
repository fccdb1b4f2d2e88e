// Sanitizer defaults compiled into the test binaries of the asan preset: whole stacks
// (Mesa and LLVM have no frame pointers) and suppressions for leaks that belong to the
// Vulkan loader, lavapipe/LLVM and the validation layer, so a report means Penumbra's own.
extern "C" const char* __asan_default_options() {
    return "detect_leaks=1:fast_unwind_on_malloc=0:malloc_context_size=64";
}
extern "C" const char* __ubsan_default_options() { return "print_stacktrace=1:halt_on_error=1"; }
extern "C" const char* __lsan_default_suppressions() {
    return "leak:libvulkan.so\n"
           "leak:libvulkan_lvp.so\n"
           "leak:libLLVM\n"
           "leak:libVkLayer_khronos_validation.so\n";
}
