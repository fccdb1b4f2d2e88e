// Device faults (vk/faults.h injects them): out of device memory while preparing or rendering
// is reported with what was being done, and the Renderer goes on working; a lost device is
// reported, and every later call on that Renderer refuses at once without crashing.
#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/renderer.h"
#include "penumbra/scene.h"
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

// A scene larger than the device binds is refused before anything is built, naming the limit
// (lavapipe binds 128 MiB per storage buffer: 1.8 million world-space vertices of 76 bytes).
TEST_F(DeviceFault, ASceneLargerThanTheDeviceBindsIsRefused) {
    Scene scene = makeDemoScene();
    const uint32_t copies = 600000; // one triangle each: 1.8 million vertices, 137 MB
    Mesh tri;
    tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    tri.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    tri.indices = {0, 1, 2};
    scene.meshes.push_back(tri);
    scene.instances.reserve(scene.instances.size() + copies);
    for (uint32_t i = 0; i < copies; ++i)
        scene.instances.push_back({uint32_t(scene.meshes.size() - 1), glm::mat4(1.0f)});
    auto prepared = test::renderer().prepare(scene);
    if (prepared.ok()) GTEST_SKIP() << "this device binds more than 137 MB per storage buffer";
    EXPECT_EQ(prepared.error().kind, ErrorKind::Unsupported);
    EXPECT_TRUE(contains(prepared.error().message, "MiB of vertex data in one storage buffer"))
        << prepared.error().message;
    EXPECT_TRUE(contains(prepared.error().message, "maxStorageBufferRange")) << prepared.error().message;
    EXPECT_TRUE(test::renderer().prepare(makeDemoScene()).ok()); // and the renderer goes on
}
