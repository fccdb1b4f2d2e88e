// Frames in flight (Renderer::submit, wait, ready): two frames submitted before either is
// waited for give the synchronous path's bits, accumulation across frames in flight included;
// misused tickets and a third frame are clear errors; what a frame in flight uses survives
// settings that replace targets or scene data, and a PreparedScene or Renderer destroyed with
// frames in flight goes cleanly.
#include <cstring>
#include <optional>

#include <gtest/gtest.h>

#include "compute_device.h"
#include "gpu_test.h"
#include "penumbra/renderer.h"
#include "penumbra/vulkan_host.h"
#include "host_lend.h"

using namespace penumbra;

namespace {

RenderSettings small(Quality q, uint32_t spp, uint32_t seed = 7) {
    RenderSettings s;
    s.width = 64;
    s.height = 48;
    s.spp = spp;
    s.seed = seed;
    s.quality = q;
    s.maxDepth = 3;
    return s;
}

bool sameBits(const ImageF& a, const ImageF& b) {
    return a.pixels.size() == b.pixels.size() &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// Everything read back, to the bit (timings aside).
void expectSameFrame(const RenderOutput& got, const RenderOutput& want, const std::string& what) {
    EXPECT_EQ(got.spp, want.spp) << what;
    EXPECT_EQ(got.display.pixels, want.display.pixels) << what;
    EXPECT_TRUE(sameBits(got.mean, want.mean)) << what << ": mean";
    EXPECT_TRUE(sameBits(got.variance, want.variance)) << what << ": variance";
    EXPECT_EQ(got.paths.rays, want.paths.rays) << what;
    EXPECT_EQ(got.paths.interactions, want.paths.interactions) << what;
    EXPECT_EQ(got.paths.kernels.size(), want.paths.kernels.size()) << what;
    for (size_t i = 0; i < std::min(got.paths.kernels.size(), want.paths.kernels.size()); ++i) {
        EXPECT_EQ(got.paths.kernels[i].name, want.paths.kernels[i].name) << what;
        EXPECT_EQ(got.paths.kernels[i].items, want.paths.kernels[i].items) << what << ": " << got.paths.kernels[i].name;
    }
    EXPECT_EQ(got.exposure.meteredEv, want.exposure.meteredEv) << what;
    EXPECT_EQ(got.focusDistance, want.focusDistance) << what;
}

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

class AsyncFrames : public test::GpuTest {
protected:
    void TearDown() override {
        EXPECT_EQ(test::renderer().framesInFlight(), 0u) << "a test left frames in flight";
        test::GpuTest::TearDown();
    }
};

struct AccumulationCase {
    const char* name;
    Quality quality;
    PathKernel kernel;
};
class AsyncAccumulation : public AsyncFrames, public ::testing::WithParamInterface<AccumulationCase> {};

} // namespace

TEST_F(AsyncFrames, TwoInFlightGiveTheSynchronousBits) {
    Renderer& r = test::renderer();
    auto scene = r.prepare(makeDemoScene());
    ASSERT_TRUE(scene) << scene.error().message;
    RenderSettings a = small(Quality::Raster, 2, 1), b = small(Quality::Raster, 3, 2);
    b.exposureMode = ExposureMode::Meter; // a readback of its own
    auto wantA = r.render(*scene, a), wantB = r.render(*scene, b);
    ASSERT_TRUE(wantA && wantB);

    auto ta = r.submit(*scene, a);
    ASSERT_TRUE(ta) << ta.error().message;
    auto tb = r.submit(*scene, b);
    ASSERT_TRUE(tb) << tb.error().message;
    EXPECT_EQ(r.framesInFlight(), 2u);
    EXPECT_LT(ta->frame, tb->frame);
    EXPECT_LT(ta->timeline, tb->timeline);
    auto gotA = r.wait(*ta);
    ASSERT_TRUE(gotA) << gotA.error().message;
    EXPECT_EQ(r.framesInFlight(), 1u);
    auto gotB = r.wait(*tb);
    ASSERT_TRUE(gotB) << gotB.error().message;
    expectSameFrame(*gotA, *wantA, "first frame in flight");
    expectSameFrame(*gotB, *wantB, "second frame in flight");
    EXPECT_TRUE(gotB->exposure.metered);

    // Waited for in the other order: the same.
    ta = r.submit(*scene, a);
    tb = r.submit(*scene, b);
    ASSERT_TRUE(ta && tb);
    gotB = r.wait(*tb);
    EXPECT_TRUE(r.ready(*ta)); // the device runs frames in submission order
    gotA = r.wait(*ta);
    ASSERT_TRUE(gotA && gotB);
    expectSameFrame(*gotA, *wantA, "first frame, waited for second");
    expectSameFrame(*gotB, *wantB, "second frame, waited for first");
    EXPECT_GT(gotA->timings.gpuTotalMs, 0.0);
    EXPECT_GT(gotB->timings.gpuTotalMs, 0.0);
}

// Frames of 1, 2 and 3 samples with the next submitted before the last is waited for: each
// the synchronous frame's bits, the last one those of one frame of 6.
TEST_P(AsyncAccumulation, OneTwoThreeInFlightEqualSix) {
    Renderer& r = test::renderer();
    const auto settings = [&](uint32_t spp) {
        RenderSettings s = small(GetParam().quality, spp);
        s.accumulate = true;
        s.pathKernel = GetParam().kernel;
        return s;
    };
    auto whole = r.prepare(makeDemoScene()), sync = r.prepare(makeDemoScene()), async = r.prepare(makeDemoScene());
    ASSERT_TRUE(whole && sync && async);
    auto six = r.render(*whole, settings(6));
    ASSERT_TRUE(six) << six.error().message;
    std::vector<RenderOutput> want;
    for (uint32_t spp : {1u, 2u, 3u}) {
        auto out = r.render(*sync, settings(spp));
        ASSERT_TRUE(out) << out.error().message;
        want.push_back(std::move(*out));
    }

    auto t1 = r.submit(*async, settings(1));
    auto t2 = r.submit(*async, settings(2));
    ASSERT_TRUE(t1 && t2);
    auto o1 = r.wait(*t1);
    auto t3 = r.submit(*async, settings(3));
    ASSERT_TRUE(t3) << t3.error().message;
    auto o2 = r.wait(*t2);
    auto o3 = r.wait(*t3);
    ASSERT_TRUE(o1 && o2 && o3);
    EXPECT_EQ(o1->spp, 1u);
    EXPECT_EQ(o2->spp, 3u);
    EXPECT_EQ(o3->spp, 6u);
    expectSameFrame(*o1, want[0], "1 sample");
    expectSameFrame(*o2, want[1], "1 + 2 samples");
    expectSameFrame(*o3, want[2], "1 + 2 + 3 samples");
    EXPECT_TRUE(sameBits(o3->mean, six->mean)) << "1 + 2 + 3 samples in flight differ from 6 in one frame";
    EXPECT_TRUE(sameBits(o3->variance, six->variance));
    EXPECT_EQ(o3->display.pixels, six->display.pixels);
}

INSTANTIATE_TEST_SUITE_P(Qualities, AsyncAccumulation,
                         ::testing::Values(AccumulationCase{"raster", Quality::Raster, PathKernel::Auto},
                                           AccumulationCase{"hybrid", Quality::Hybrid, PathKernel::Auto},
                                           AccumulationCase{"reference", Quality::Reference, PathKernel::Auto},
                                           AccumulationCase{"wavefront", Quality::Reference, PathKernel::Wavefront}),
                         [](const ::testing::TestParamInfo<AccumulationCase>& c) { return c.param.name; });

TEST_F(AsyncFrames, MisusedTicketsAndAThirdFrameAreClearErrors) {
    Renderer& r = test::renderer();
    auto scene = r.prepare(makeDemoScene());
    ASSERT_TRUE(scene);
    const RenderSettings s = small(Quality::Raster, 1);
    auto want = r.render(*scene, s);
    ASSERT_TRUE(want);

    auto t = r.submit(*scene, s);
    ASSERT_TRUE(t) << t.error().message;
    auto once = r.wait(*t);
    ASSERT_TRUE(once) << once.error().message;
    auto twice = r.wait(*t);
    ASSERT_FALSE(twice);
    EXPECT_EQ(twice.error().kind, ErrorKind::BadInput);
    EXPECT_TRUE(contains(twice.error().message, "waited for already")) << twice.error().message;
    EXPECT_TRUE(r.ready(*t)); // wait would not block: it says why at once

    const auto refused = [&](const FrameTicket& bad, const char* says) {
        auto out = r.wait(bad);
        ASSERT_FALSE(out) << says;
        EXPECT_EQ(out.error().kind, ErrorKind::BadInput);
        EXPECT_TRUE(contains(out.error().message, says)) << out.error().message;
        EXPECT_TRUE(r.ready(bad));
    };
    refused(FrameTicket{}, "empty frame ticket");
    refused(FrameTicket{t->frame + 100, t->timeline + 100, t->renderer}, "never submitted");
    refused(FrameTicket{t->frame, t->timeline, t->renderer + 1000}, "another renderer's");
    EXPECT_EQ(frameCompletion(r, FrameTicket{}).semaphore, VK_NULL_HANDLE);
    EXPECT_EQ(frameCompletion(r, FrameTicket{t->frame, t->timeline, t->renderer + 1000}).semaphore, VK_NULL_HANDLE);
    const HostSemaphore done = frameCompletion(r, *t);
    EXPECT_NE(done.semaphore, VK_NULL_HANDLE);
    EXPECT_EQ(done.value, t->timeline);

    // A third frame, synchronous or not, is refused before any work; the two go on.
    auto a = r.submit(*scene, s), b = r.submit(*scene, s);
    ASSERT_TRUE(a && b);
    auto third = r.submit(*scene, s);
    ASSERT_FALSE(third);
    EXPECT_EQ(third.error().kind, ErrorKind::BadInput);
    EXPECT_TRUE(contains(third.error().message, "2 frames are in flight")) << third.error().message;
    auto sync = r.render(*scene, s);
    ASSERT_FALSE(sync);
    EXPECT_EQ(sync.error().kind, ErrorKind::BadInput);
    EXPECT_EQ(r.framesInFlight(), 2u);
    auto outA = r.wait(*a);
    ASSERT_TRUE(outA) << outA.error().message;
    auto c = r.submit(*scene, s); // a slot is free again
    ASSERT_TRUE(c) << c.error().message;
    auto outB = r.wait(*b), outC = r.wait(*c);
    ASSERT_TRUE(outB && outC);
    for (const RenderOutput* o : {&*outA, &*outB, &*outC})
        expectSameFrame(*o, *want, "after the refused frames");
}

// Another size (new targets) and another environment intensity and rotation (new uniforms and
// skybox) while the frame before is in flight: the device finishes it first.
TEST_F(AsyncFrames, SettingsThatReplaceWhatAFrameInFlightUsesWaitForIt) {
    Renderer& r = test::renderer();
    auto scene = r.prepare(makeDemoScene());
    ASSERT_TRUE(scene);
    RenderSettings a = small(Quality::Raster, 2);
    RenderSettings b = a;
    b.width = 80; // the same height: the same skybox, only new targets
    RenderSettings c = b;
    c.environmentIntensity = 2.5f, c.environmentRotation = 70.0f;
    RenderSettings d = small(Quality::Hybrid, 1); // the BVH, then another build quality
    RenderSettings e = d;
    e.bvhQuality = BvhQuality::Fast;
    std::vector<RenderOutput> want;
    for (const RenderSettings& s : {a, b, c, d, e}) {
        auto out = test::renderer().render(makeDemoScene(), s);
        ASSERT_TRUE(out) << out.error().message;
        want.push_back(std::move(*out));
    }
    std::optional<FrameTicket> previous;
    size_t i = 0;
    for (const RenderSettings& s : {a, b, c, d, e}) {
        auto t = r.submit(*scene, s);
        ASSERT_TRUE(t) << t.error().message;
        if (previous) {
            auto out = r.wait(*previous);
            ASSERT_TRUE(out) << out.error().message;
            expectSameFrame(*out, want[i - 1], "frame " + std::to_string(i - 1));
        }
        previous = *t;
        ++i;
    }
    auto last = r.wait(*previous);
    ASSERT_TRUE(last);
    expectSameFrame(*last, want.back(), "the last frame");
}

// A PreparedScene destroyed with frames in flight waits for them (their tickets stay good), and
// a Renderer destroyed with frames in flight goes cleanly: validated on the lending host's log,
// which outlives the Renderer.
TEST_F(AsyncFrames, DestroyingWithFramesInFlightIsClean) {
    auto host = test::ComputeDevice::create();
    ASSERT_TRUE(host);
    const size_t before = host->ctx->validationLog().count();
    const RenderSettings a = small(Quality::Raster, 2, 1), b = small(Quality::Hybrid, 1, 2);
    auto wantA = test::renderer().render(makeDemoScene(), a), wantB = test::renderer().render(makeDemoScene(), b);
    ASSERT_TRUE(wantA && wantB);
    {
        auto r = Renderer::createOnHostDevice(test::lend(*host->ctx));
        ASSERT_TRUE(r) << r.error().message;
        auto scene = r->prepare(makeDemoScene());
        ASSERT_TRUE(scene);
        auto ta = r->submit(*scene, a), tb = r->submit(*scene, b);
        ASSERT_TRUE(ta && tb);
        std::optional<PreparedScene> doomed(std::move(*scene));
        doomed.reset(); // waits for both frames
        EXPECT_TRUE(r->ready(*ta));
        EXPECT_TRUE(r->ready(*tb));
        auto gotA = r->wait(*ta), gotB = r->wait(*tb);
        ASSERT_TRUE(gotA && gotB) << (gotA ? gotB.error().message : gotA.error().message);
        expectSameFrame(*gotA, *wantA, "after its scene was destroyed");
        expectSameFrame(*gotB, *wantB, "after its scene was destroyed");

        // Moving another scene into one with frames in flight waits for them too.
        auto first = r->prepare(makeDemoScene()), second = r->prepare(makeDemoScene());
        ASSERT_TRUE(first && second);
        ta = r->submit(*first, a);
        ASSERT_TRUE(ta);
        *first = std::move(*second);
        EXPECT_TRUE(r->ready(*ta));
        ASSERT_TRUE(r->wait(*ta));

        // Never waited for: the scene (first, as the rules ask) and the Renderer go with them.
        std::optional<PreparedScene> kept(std::move(*first));
        ta = r->submit(*kept, a);
        tb = r->submit(*kept, b);
        ASSERT_TRUE(ta && tb);
        kept.reset();
        EXPECT_EQ(r->framesInFlight(), 2u); // finished on the device, not waited for
    }
    EXPECT_TRUE(test::noValidationMessagesSince(host->ctx->validationLog(), before));
}
