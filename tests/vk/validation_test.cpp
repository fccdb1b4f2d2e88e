// The validation layer is on in tests and its messages fail them: prove it with a
// deliberate error, and check that a renderer's whole life (including shutdown) is clean.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include "gpu_test.h"
#include "vk/context.h"

using namespace penumbra;

TEST(Validation, DeliberateErrorIsCaughtAndFailsTheTest) {
    auto ctx = vk::Context::create(test::contextOptions());
    ASSERT_TRUE(ctx) << ctx.error().message;
    ASSERT_TRUE((*ctx)->validationEnabled());
    vk::ValidationLog& log = (*ctx)->validationLog();
    const size_t before = log.count();

    // A zero-sized buffer is invalid (VUID-VkBufferCreateInfo-size-00912).
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = 0;
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    (void)vkCreateBuffer((*ctx)->device(), &info, nullptr, &buffer);
    if (buffer) vkDestroyBuffer((*ctx)->device(), buffer, nullptr);

    EXPECT_GT(log.count(), before);
    bool found = false;
    for (const auto& m : log.messages())
        found = found || m.find("VUID-VkBufferCreateInfo-size-00912") != std::string::npos;
    EXPECT_TRUE(found) << "the message names the rule that was broken";
    // The check every GPU test runs must turn this into a failure that prints the message.
    EXPECT_NONFATAL_FAILURE(EXPECT_TRUE(test::noValidationMessagesSince(log, before)),
                            "VUID-VkBufferCreateInfo-size-00912");
    log.clear();
}

TEST(Validation, RendererLifetimeIsClean) {
    const size_t before = vk::processValidationMessageCount();
    {
        auto r = Renderer::create({true, ""});
        ASSERT_TRUE(r) << r.error().message;
        RenderSettings s;
        s.width = 48;
        s.height = 32;
        s.spp = 3;
        auto out = r->render(makeDemoScene(), s);
        ASSERT_TRUE(out) << out.error().message;
    } // device and instance destroyed here: leaked objects would be reported now
    EXPECT_EQ(vk::processValidationMessageCount(), before);
}
