// The progress callback (penumbra/renderer.h): it hears every render call's samples as they
// finish, in order, ending at all of them; it can cancel, and a cancelled call returns its
// error, reads nothing back, and leaves the renderer working with the accumulation started
// again.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/renderer.h"

using namespace penumbra;

namespace {

struct Case {
    Quality quality;
    PathKernel kernel;
};

RenderSettings settings(Case c, uint32_t spp) {
    RenderSettings s;
    s.pathKernel = c.kernel;
    s.width = 48;
    s.height = 32;
    s.spp = spp;
    s.seed = 11;
    s.quality = c.quality;
    s.maxDepth = 3;
    s.accumulate = true;
    return s;
}

bool sameBits(const ImageF& a, const ImageF& b) {
    return a.pixels.size() == b.pixels.size() &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

class ProgressCallbackTest : public test::GpuTest, public ::testing::WithParamInterface<Case> {};

} // namespace

TEST_P(ProgressCallbackTest, CountsEverySampleInOrderAndTheImageIsTheSame) {
    Renderer& r = test::renderer();
    auto scene = r.prepare(makeDemoScene());
    ASSERT_TRUE(scene) << scene.error().message;
    const RenderSettings s = settings(GetParam(), 40); // more than one command buffer's worth
    auto plain = r.render(makeDemoScene(), s);
    ASSERT_TRUE(plain) << plain.error().message;

    std::vector<RenderProgress> heard;
    auto out = r.render(*scene, s, [&](const RenderProgress& p) {
        heard.push_back(p);
        return true;
    });
    ASSERT_TRUE(out) << out.error().message;
    ASSERT_GE(heard.size(), 2u) << "40 samples in one report: the callback hears only the end";
    for (size_t i = 0; i < heard.size(); ++i) {
        SCOPED_TRACE(i);
        EXPECT_EQ(heard[i].samplesTotal, 40u);
        EXPECT_LE(heard[i].samplesDone, 40u);
        if (i > 0) {
            EXPECT_GT(heard[i].samplesDone, heard[i - 1].samplesDone) << "each report is further on";
            EXPECT_GE(heard[i].elapsedMs, heard[i - 1].elapsedMs);
        }
    }
    EXPECT_EQ(heard.back().samplesDone, 40u) << "the last report says all samples are done";
    EXPECT_TRUE(sameBits(plain->mean, out->mean)) << "the callback's smaller command buffers change the image";
    EXPECT_EQ(plain->display.pixels, out->display.pixels);
}

TEST_P(ProgressCallbackTest, CancellingReturnsItsErrorAndTheRendererGoesOn) {
    Renderer& r = test::renderer();
    auto scene = r.prepare(makeDemoScene());
    ASSERT_TRUE(scene) << scene.error().message;
    // Two frames of 3 then one cancelled: the accumulation starts again after it.
    auto first = r.render(*scene, settings(GetParam(), 3));
    ASSERT_TRUE(first) << first.error().message;
    uint32_t calls = 0;
    auto cancelled = r.render(*scene, settings(GetParam(), 40), [&](const RenderProgress& p) {
        ++calls;
        EXPECT_LT(p.samplesDone, 40u) << "asked to stop at the first report, it went on";
        return false;
    });
    ASSERT_FALSE(cancelled);
    EXPECT_EQ(cancelled.error().kind, ErrorKind::Cancelled);
    EXPECT_NE(cancelled.error().message.find("cancelled"), std::string::npos) << cancelled.error().message;
    EXPECT_EQ(cancelled.error().message.find('\n'), std::string::npos) << "one line";
    EXPECT_EQ(calls, 1u) << "no report after the cancel";

    auto again = r.render(*scene, settings(GetParam(), 6));
    ASSERT_TRUE(again) << again.error().message;
    EXPECT_EQ(again->spp, 6u) << "the cancelled call's partial samples were folded in";
    auto fresh = r.render(makeDemoScene(), settings(GetParam(), 6));
    ASSERT_TRUE(fresh) << fresh.error().message;
    EXPECT_TRUE(sameBits(fresh->mean, again->mean)) << "after a cancel the renderer renders as a new one";
}

// The wavefront launches several samples at once at this size: the callback still hears of
// them in parts.
INSTANTIATE_TEST_SUITE_P(Qualities, ProgressCallbackTest,
                         ::testing::Values(Case{Quality::Raster, PathKernel::Auto},
                                           Case{Quality::Hybrid, PathKernel::Megakernel},
                                           Case{Quality::Reference, PathKernel::Megakernel},
                                           Case{Quality::Reference, PathKernel::Wavefront}),
                         [](const auto& param) {
                             return std::string(toString(param.param.quality)) + "_" +
                                    std::string(toString(param.param.kernel));
                         });
