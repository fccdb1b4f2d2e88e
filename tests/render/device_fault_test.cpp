// Device faults (vk/faults.h injects them): out of device memory while preparing or rendering
// is reported with what was being done, and the Renderer goes on working; a lost device is
// reported, and every later call on that Renderer refuses at once without crashing.
#include <algorithm>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/renderer.h"
#include "penumbra/scene.h"
#include "shared/scene_gpu.h"
#include "vk/faults.h"

using namespace penumbra;

namespace {

RenderSettings small(uint32_t w, uint32_t h) {
    RenderSettings s;
    s.width = w, s.height = h;
    s.spp = 2;
    return s;
}

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

class DeviceFault : public test::GpuTest {
protected:
    void TearDown() override {
        vk::faults().allocation = 0;
        vk::faults().submission = 0;
        vk::faults().texelBufferElements = 0;
        test::GpuTest::TearDown();
    }
};

} // namespace

TEST_F(DeviceFault, OutOfMemoryWhilePreparingIsReportedAndTheRendererGoesOn) {
    const Scene scene = makeDemoScene();
    vk::faults().allocation = 1;
    auto failed = test::renderer().prepare(scene);
    ASSERT_FALSE(failed.ok());
    EXPECT_EQ(failed.error().kind, ErrorKind::RenderFailure);
    EXPECT_TRUE(contains(failed.error().message, "preparing the scene: out of device memory"))
        << failed.error().message;
    EXPECT_FALSE(contains(failed.error().message, "lost"));
    auto prepared = test::renderer().prepare(scene);
    ASSERT_TRUE(prepared.ok()) << prepared.error().message;
    auto out = test::renderer().render(*prepared, small(40, 30));
    ASSERT_TRUE(out.ok()) << out.error().message;
    auto fresh = test::renderer().render(scene, small(40, 30));
    ASSERT_TRUE(fresh.ok());
    EXPECT_EQ(out->display.pixels, fresh->display.pixels);
}

TEST_F(DeviceFault, OutOfMemoryWhileRenderingIsReportedAndTheRendererGoesOn) {
    auto prepared = test::renderer().prepare(makeDemoScene());
    ASSERT_TRUE(prepared.ok());
    vk::faults().allocation = 1; // a new size needs new targets
    auto failed = test::renderer().render(*prepared, small(37, 23));
    ASSERT_FALSE(failed.ok());
    EXPECT_TRUE(contains(failed.error().message, "rendering a 37x23 raster frame: out of device memory"))
        << failed.error().message;
    auto again = test::renderer().render(*prepared, small(37, 23));
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_EQ(again->spp, 2u);
}

// On a Renderer of its own: a lost device cannot be used again.
TEST_F(DeviceFault, ALostDeviceIsReportedAndRefusedFromThenOn) {
    auto r = Renderer::create({});
    ASSERT_TRUE(r.ok()) << r.error().message;
    auto prepared = r->prepare(makeDemoScene());
    ASSERT_TRUE(prepared.ok());
    RenderSettings s = small(32, 24);
    s.spp = 40; // two submissions of samples: the second is lost with the first in flight
    vk::faults().submission = 2;
    auto lost = r->render(*prepared, s);
    ASSERT_FALSE(lost.ok());
    EXPECT_EQ(lost.error().kind, ErrorKind::RenderFailure);
    EXPECT_TRUE(contains(lost.error().message, "rendering a 32x24 raster frame"));
    EXPECT_TRUE(contains(lost.error().message, "VK_ERROR_DEVICE_LOST")) << lost.error().message;
    EXPECT_TRUE(contains(lost.error().message, "cannot be used any more")) << lost.error().message;
    auto later = r->render(*prepared, s);
    ASSERT_FALSE(later.ok());
    EXPECT_TRUE(contains(later.error().message, "was lost in an earlier call")) << later.error().message;
    EXPECT_FALSE(r->prepare(makeDemoScene()).ok());
    EXPECT_EQ(r->validationMessageCount(), 0u);
    // Destroyed here, prepared scene first: no crash, no hang, no validation message.
}

// A scene larger than the device binds is refused before anything is built, naming the limit.
// Vertices are read as texel buffers of kVertexTexels texels each (lavapipe holds 2^27 texels
// in one: 26.8 million vertices, more than a test can build), so the device's limit is capped
// here to what the demo scene just exceeds.
TEST_F(DeviceFault, ASceneLargerThanTheDeviceBindsIsRefused) {
    const Scene scene = makeDemoScene();
    uint64_t vertices = 0, indices = 0;
    for (const Instance& inst : scene.instances) {
        vertices += scene.meshes[inst.mesh].positions.size();
        indices += scene.meshes[inst.mesh].indices.size();
    }
    const uint64_t need = std::max(vertices * gpu::kVertexTexels, indices); // texels of the largest buffer
    vk::faults().texelBufferElements = uint32_t(need - 1);
    auto prepared = test::renderer().prepare(scene);
    ASSERT_FALSE(prepared.ok());
    EXPECT_EQ(prepared.error().kind, ErrorKind::Unsupported);
    EXPECT_TRUE(contains(prepared.error().message, std::to_string(vertices) + " vertices"))
        << prepared.error().message;
    EXPECT_TRUE(contains(prepared.error().message, "(maxTexelBufferElements " + std::to_string(need - 1) + ")"))
        << prepared.error().message;
    vk::faults().texelBufferElements = uint32_t(need); // exactly enough
    EXPECT_TRUE(test::renderer().prepare(scene).ok());
    vk::faults().texelBufferElements = 0;
    EXPECT_TRUE(test::renderer().prepare(makeDemoScene()).ok()); // and the renderer goes on
}
