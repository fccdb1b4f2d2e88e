// Linked into the fuzz targets only (the regression test, fuzz_inputs_test.cpp, runs in the
// normal build, whose asan preset has its own defaults, cmake/sanitizer_defaults.cpp): the
// sanitizer defaults (UB stops the run with a stack, so libFuzzer saves the input) and the
// error contract check.
#include <sanitizer/common_interface_defs.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "fuzz_support.h"

extern "C" const char* __ubsan_default_options() {
    return "halt_on_error=1:print_stacktrace=1";
}
extern "C" const char* __asan_default_options() {
    return "detect_leaks=1";
}

namespace penumbra::fuzz {

namespace {
std::filesystem::path g_dir;
void removeDir() {
    removeScratchDir(g_dir);
}
} // namespace

const std::filesystem::path& targetScratchDir() {
    return g_dir;
}

void requireCleanResult(const Result<void>& result) {
    static const bool verbose = std::getenv("PENUMBRA_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "fuzz: %s\n", result ? "loaded" : result.error().message.c_str());
    if (result) return;
    const std::string why = errorContractViolation(result.error().message);
    if (why.empty()) return;
    // Through the sanitizers' report stream: make fuzz closes the targets' stderr
    // (-close_fd_mask, the loaders' warnings), and libFuzzer points that stream at its own.
    const std::string report = "fuzz: " + why + ": " + result.error().message;
    __sanitizer_report_error_summary(report.c_str());
    std::abort();
}

} // namespace penumbra::fuzz

// One scratch folder per fuzzing process, for the input file each run writes.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
    penumbra::fuzz::g_dir = penumbra::fuzz::makeScratchDir();
    std::atexit(penumbra::fuzz::removeDir);
    return 0;
}
