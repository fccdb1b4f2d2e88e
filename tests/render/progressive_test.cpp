// Progressive accumulation (RenderSettings::accumulate): frames of a few samples each add up
// to the image one frame of all of them gives, to the bit, in every quality; any change of
// settings or scene starts again.
#include <cstring>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/renderer.h"

using namespace penumbra;

namespace {

RenderSettings progressive(Quality q, uint32_t spp) {
    RenderSettings s;
    s.width = 64;
    s.height = 48;
    s.spp = spp;
    s.seed = 7;
    s.quality = q;
    s.maxDepth = 3;
    s.accumulate = true;
    return s;
}

bool sameBits(const ImageF& a, const ImageF& b) {
    return a.pixels.size() == b.pixels.size() &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

class Progressive : public test::GpuTest, public ::testing::WithParamInterface<Quality> {};
class ProgressiveFocus : public test::GpuTest {};

} // namespace

TEST_P(Progressive, FramesAddUpToOneFrameOfAllTheirSamples) {
    Renderer& r = test::renderer();
    auto scene = r.prepare(makeDemoScene());
    ASSERT_TRUE(scene) << scene.error().message;
    auto whole = r.render(*scene, progressive(GetParam(), 6));
    ASSERT_TRUE(whole) << whole.error().message;
    auto other = r.prepare(makeDemoScene()); // a different prepared scene starts again
    ASSERT_TRUE(other);
    RenderOutput last;
    for (uint32_t spp : {1u, 2u, 3u}) {
        auto frame = r.render(*other, progressive(GetParam(), spp));
        ASSERT_TRUE(frame) << frame.error().message;
        last = std::move(*frame);
    }
    EXPECT_EQ(whole->spp, 6u);
    EXPECT_EQ(last.spp, 6u);
    EXPECT_TRUE(sameBits(whole->mean, last.mean)) << "1 + 2 + 3 samples differ from 6 in one frame";
    EXPECT_TRUE(sameBits(whole->variance, last.variance));
    EXPECT_EQ(whole->display.pixels, last.display.pixels);
    EXPECT_EQ(whole->paths.rays, last.paths.rays);

    // Any other setting of the samples starts again (exposure and tone mapping act after the
    // mean and do not: tests/render/exposure_render_test.cpp); so does switching accumulation off.
    RenderSettings changed = progressive(GetParam(), 2);
    changed.seed = 5;
    auto restarted = r.render(*other, changed);
    ASSERT_TRUE(restarted);
    EXPECT_EQ(restarted->spp, 2u);
    auto again = r.render(*other, changed);
    ASSERT_TRUE(again);
    EXPECT_EQ(again->spp, 4u);
    changed.accumulate = false;
    auto single = r.render(*other, changed);
    ASSERT_TRUE(single);
    EXPECT_EQ(single->spp, 2u);
    changed.accumulate = true;
    auto fresh = r.render(*other, changed);
    ASSERT_TRUE(fresh);
    EXPECT_EQ(fresh->spp, 2u);
}

INSTANTIATE_TEST_SUITE_P(Qualities, Progressive,
                         ::testing::Values(Quality::Raster, Quality::Hybrid, Quality::Reference),
                         [](const ::testing::TestParamInfo<Quality>& q) { return std::string(toString(q.param)); });

// Focusing on a pixel (focusAt, as the viewer's Ctrl+click) starts the accumulation once: the
// next frame, which gives the distance it resolved to instead of the pixel, goes on from it.
TEST_F(ProgressiveFocus, FocusAtAPixelRestartsOnce) {
    Renderer& r = test::renderer();
    auto scene = r.prepare(makeDemoScene());
    ASSERT_TRUE(scene) << scene.error().message;
    RenderSettings s = progressive(Quality::Reference, 2);
    s.apertureRadius = 0.1f;
    auto before = r.render(*scene, s);
    ASSERT_TRUE(before) << before.error().message;
    s.focusAt = glm::uvec2(32, 30);
    auto focused = r.render(*scene, s);
    ASSERT_TRUE(focused) << focused.error().message;
    EXPECT_EQ(focused->spp, 2u) << "a new focus starts again";
    EXPECT_NE(focused->focusDistance, before->focusDistance);
    s.focusAt.reset();
    s.focusDistance = focused->focusDistance;
    auto next = r.render(*scene, s);
    ASSERT_TRUE(next) << next.error().message;
    EXPECT_EQ(next->spp, 4u) << "the distance focusAt resolved to is the same lens: it goes on";
    s.focusDistance = focused->focusDistance * 1.5f;
    auto moved = r.render(*scene, s);
    ASSERT_TRUE(moved) << moved.error().message;
    EXPECT_EQ(moved->spp, 2u) << "another distance starts again";
}
