// main() for the test binaries that use Vulkan: records device, driver (Mesa and LLVM
// versions) and lavapipe's vector width in the log before the tests run.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "gpu_test.h"
#include "image_compare.h"

namespace penumbra::test {

namespace {
std::unique_ptr<Renderer> g_renderer;
}

Renderer& renderer() {
    if (!g_renderer) {
        auto r = Renderer::create({true, ""});
        if (!r) {
            std::fprintf(stderr, "cannot create the test renderer: %s\n", r.error().message.c_str());
            std::exit(1);
        }
        g_renderer = std::make_unique<Renderer>(std::move(*r));
    }
    return *g_renderer;
}

void releaseRenderer() {
    g_renderer.reset();
}

vk::ContextOptions contextOptions() {
    vk::ContextOptions o;
    o.validation = true;
    if (const char* d = std::getenv("PENUMBRA_DEVICE")) o.deviceOverride = d;
    return o;
}

::testing::AssertionResult noValidationMessagesSince(const vk::ValidationLog& log, size_t before) {
    if (log.count() <= before) return ::testing::AssertionSuccess();
    auto result = ::testing::AssertionFailure() << (log.count() - before) << " validation message(s):";
    for (const auto& m : log.messages())
        result << "\n  " << m;
    return result;
}

} // namespace penumbra::test

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    // lavapipe's SIMD width (and subgroup size) otherwise follows the CPU: 8 lanes with AVX2,
    // 16 with AVX-512. Pinned before the driver loads, so images repeat to the bit.
    setenv("LP_NATIVE_VECTOR_WIDTH", "256", 0);
    // Listing tests (ctest discovery) needs no device.
    if (!::testing::GTEST_FLAG(list_tests)) {
        const auto& d = penumbra::test::renderer().device();
        const char* width = std::getenv("LP_NATIVE_VECTOR_WIDTH");
        std::printf("test device: [%u] %s; driver: %s; Vulkan %s; LP_NATIVE_VECTOR_WIDTH=%s\n", d.index, d.name.c_str(),
                    d.driver.c_str(), d.apiVersion.c_str(), width ? width : "(unset)");
        penumbra::test::setCurrentDriver(d.name + " | " + d.driver);
    }
    const int rc = RUN_ALL_TESTS();
    // Destroy the device before exit; leaks of Vulkan objects show as validation messages.
    const size_t before = penumbra::vk::processValidationMessageCount();
    penumbra::test::releaseRenderer();
    if (penumbra::vk::processValidationMessageCount() != before) {
        std::fprintf(stderr, "validation messages at shutdown\n");
        return 1;
    }
    return rc;
}
