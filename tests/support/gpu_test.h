// Shared set-up for tests that use Vulkan: one Renderer per test process (validation on),
// and a fixture that fails any test during which a validation message appeared.
#pragma once

#include <gtest/gtest.h>

#include "penumbra/renderer.h"
#include "vk/context.h"

namespace penumbra::test {

Renderer& renderer();
void releaseRenderer();
// Options for tests that build their own vk::Context: validation on, PENUMBRA_DEVICE honoured.
vk::ContextOptions contextOptions();

// Success when `log` holds no more than `before` counted messages; otherwise lists them.
::testing::AssertionResult noValidationMessagesSince(const vk::ValidationLog& log, size_t before);

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override { m_before = renderer().validationMessageCount(); }
    void TearDown() override {
        const auto messages = renderer().validationMessages();
        EXPECT_EQ(renderer().validationMessageCount(), m_before)
            << "validation messages during the test; last: " << (messages.empty() ? "" : messages.back());
    }
    size_t m_before = 0;
};

} // namespace penumbra::test
