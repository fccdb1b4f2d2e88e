// A host's device lent to Penumbra (penumbra/vulkan_host.h): requirements named when missing,
// frames written into the host's image in its format and ordered by its semaphores, equal to
// the frames of a Penumbra-owned device, also with two frames in flight; and the view camera
// that a viewer moves.
#include <cstring>

#include <gtest/gtest.h>

#include "compute_device.h"
#include "gpu_test.h"
#include "penumbra/renderer.h"
#include "penumbra/scene.h"
#include "penumbra/vulkan_host.h"
#include "host_lend.h"

using namespace penumbra;

namespace {

RenderSettings small(Quality q) {
    RenderSettings s;
    s.width = 48;
    s.height = 32;
    s.spp = 2;
    s.seed = 3;
    s.quality = q;
    s.maxDepth = 3;
    s.readBackRadiance = false;
    return s;
}

// A timeline semaphore of the host's, at value 0.
VkResult createTimeline(VkDevice d, VkSemaphore* semaphore) {
    VkSemaphoreTypeCreateInfo type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
    type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
    VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &type};
    return vkCreateSemaphore(d, &info, nullptr, semaphore);
}

// The host's image and what it reads back: a colour attachment that can be copied.
struct HostTarget {
    vk::Image image;
    vk::Buffer readback;

    static HostTarget make(test::ComputeDevice& d, uint32_t w, uint32_t h, VkFormat format) {
        HostTarget t;
        auto image =
            vk::Image::create(d.ctx->device(), *d.alloc,
                              {w, h, format, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT});
        EXPECT_TRUE(image.ok()) << image.error().message;
        t.image = std::move(*image);
        auto buffer = vk::Buffer::create(d.ctx->device(), *d.alloc, VkDeviceSize(w) * h * 4,
                                         VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback);
        EXPECT_TRUE(buffer.ok());
        t.readback = std::move(*buffer);
        return t;
    }

    HostImage target(const RenderSettings& s) const {
        HostImage h;
        h.image = image.handle();
        h.view = image.view();
        h.format = image.desc().format;
        h.width = s.width, h.height = s.height;
        h.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        h.nextStages = VK_PIPELINE_STAGE_2_COPY_BIT;
        h.nextAccess = VK_ACCESS_2_TRANSFER_READ_BIT;
        return h;
    }

    // The host's own copy out (after the render returned), as RGBA.
    Image8 read(test::ComputeDevice& d) const {
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {image.desc().width, image.desc().height, 1};
        // Where the render left the image (target()'s newLayout, after nextStages).
        image.sync() = vk::SyncState::after(VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT);
        EXPECT_TRUE(vk::recordAndWait(*d.ctx, d.submitter, [&](vk::Recorder& rec) {
                        rec.copy(image, readback, std::span(&region, 1));
                        rec.require(vk::Use::of(readback, vk::use::kHostRead));
                    }).ok());
        Image8 out(image.desc().width, image.desc().height);
        std::memcpy(out.pixels.data(), readback.mapped(), out.pixels.size());
        const VkFormat f = image.desc().format;
        if (f == VK_FORMAT_B8G8R8A8_SRGB || f == VK_FORMAT_B8G8R8A8_UNORM)
            for (size_t i = 0; i < out.pixels.size(); i += 4)
                std::swap(out.pixels[i], out.pixels[i + 2]);
        return out;
    }
};

class HostDeviceTest : public test::GpuTest {};

} // namespace

TEST_F(HostDeviceTest, MissingRequirementsAreNamed) {
    auto host = test::ComputeDevice::create();
    ASSERT_TRUE(host);
    HostDevice h = test::lend(*host->ctx);
    h.extensions.clear();
    h.features.dynamicRendering = false;
    h.apiVersion = VK_API_VERSION_1_2;
    auto r = Renderer::createOnHostDevice(h);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::Unsupported);
    for (const char* named : {"VK_KHR_push_descriptor enabled", "dynamicRendering enabled", "Vulkan 1.3"})
        EXPECT_NE(r.error().message.find(named), std::string::npos) << r.error().message;
    h = test::lend(*host->ctx);
    h.queueFamily = 99;
    r = Renderer::createOnHostDevice(h);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("queue family 99"), std::string::npos) << r.error().message;
}

// Every format a host may give, in raster and hybrid quality: the bits of Penumbra's own.
TEST_F(HostDeviceTest, FramesInTheHostsImageEqualPenumbrasOwn) {
    auto host = test::ComputeDevice::create();
    ASSERT_TRUE(host);
    const size_t before = host->ctx->validationLog().count();
    {
        auto lent = Renderer::createOnHostDevice(test::lend(*host->ctx));
        ASSERT_TRUE(lent.ok()) << lent.error().message;
        EXPECT_FALSE(lent->validationEnabled()); // the host's messenger reports
        const Scene scene = makeDemoScene();
        auto prepared = lent->prepare(scene);
        ASSERT_TRUE(prepared.ok());
        struct Case {
            VkFormat format;
            OutputEncoding encoding;
            Quality quality;
        };
        for (const Case& c : {Case{VK_FORMAT_B8G8R8A8_SRGB, OutputEncoding::SrgbFramebuffer, Quality::Raster},
                              Case{VK_FORMAT_R8G8B8A8_SRGB, OutputEncoding::SrgbFramebuffer, Quality::Hybrid},
                              Case{VK_FORMAT_B8G8R8A8_UNORM, OutputEncoding::Pow22, Quality::Raster},
                              Case{VK_FORMAT_R8G8B8A8_UNORM, OutputEncoding::SrgbExact, Quality::Raster}}) {
            RenderSettings s = small(c.quality);
            s.encoding = c.encoding;
            auto own = test::renderer().render(scene, s);
            ASSERT_TRUE(own.ok()) << own.error().message;
            HostTarget t = HostTarget::make(*host, s.width, s.height, c.format);
            auto out = lent->render(*prepared, s, t.target(s));
            ASSERT_TRUE(out.ok()) << out.error().message;
            EXPECT_TRUE(out->display.pixels.empty()); // written to the host's image instead
            const Image8 got = t.read(*host);
            EXPECT_EQ(got.pixels, own->display.pixels) << "format " << c.format << ", " << toString(c.quality);
        }
    } // Penumbra's objects go first, then the host's
    EXPECT_TRUE(test::noValidationMessagesSince(host->ctx->validationLog(), before));
}

TEST_F(HostDeviceTest, TheRenderWaitsForAndSignalsTheHostsSemaphores) {
    auto host = test::ComputeDevice::create();
    ASSERT_TRUE(host);
    const size_t before = host->ctx->validationLog().count();
    VkDevice d = host->ctx->device();
    VkSemaphore ready = VK_NULL_HANDLE, done = VK_NULL_HANDLE;
    ASSERT_EQ(createTimeline(d, &ready), VK_SUCCESS);
    ASSERT_EQ(createTimeline(d, &done), VK_SUCCESS);
    {
        auto lent = Renderer::createOnHostDevice(test::lend(*host->ctx));
        ASSERT_TRUE(lent.ok()) << lent.error().message;
        auto prepared = lent->prepare(makeDemoScene());
        ASSERT_TRUE(prepared.ok());
        const RenderSettings s = small(Quality::Raster);
        HostTarget t = HostTarget::make(*host, s.width, s.height, VK_FORMAT_R8G8B8A8_SRGB);
        HostImage target = t.target(s);
        target.wait = {{ready, 1, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT}};
        target.signal = {{done, 5, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT}};
        VkSemaphoreSignalInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SIGNAL_INFO};
        signal.semaphore = ready;
        signal.value = 1;
        ASSERT_EQ(vkSignalSemaphore(d, &signal), VK_SUCCESS); // the host's earlier work is done
        auto out = lent->render(*prepared, s, target);
        ASSERT_TRUE(out.ok()) << out.error().message;
        uint64_t value = 0;
        ASSERT_EQ(vkGetSemaphoreCounterValue(d, done, &value), VK_SUCCESS);
        EXPECT_EQ(value, 5u); // signalled by the time render returns
    }
    vkDestroySemaphore(d, ready, nullptr);
    vkDestroySemaphore(d, done, nullptr);
    EXPECT_TRUE(test::noValidationMessagesSince(host->ctx->validationLog(), before));
}

// Two frames in flight into two host images (Renderer::submit): the host's own submission waits
// on frameCompletion, Penumbra's timeline, on the device; then the images hold Penumbra's bits.
TEST_F(HostDeviceTest, SubmittedFramesCompleteOnTheHostsQueue) {
    auto host = test::ComputeDevice::create();
    ASSERT_TRUE(host);
    const size_t before = host->ctx->validationLog().count();
    VkDevice d = host->ctx->device();
    VkSemaphore hostDone = VK_NULL_HANDLE;
    ASSERT_EQ(createTimeline(d, &hostDone), VK_SUCCESS);
    {
        auto lent = Renderer::createOnHostDevice(test::lend(*host->ctx));
        ASSERT_TRUE(lent.ok()) << lent.error().message;
        const Scene scene = makeDemoScene();
        auto prepared = lent->prepare(scene);
        ASSERT_TRUE(prepared.ok());
        RenderSettings a = small(Quality::Raster), b = small(Quality::Raster);
        b.seed = 11;
        auto ownA = test::renderer().render(scene, a), ownB = test::renderer().render(scene, b);
        ASSERT_TRUE(ownA.ok() && ownB.ok());
        HostTarget ta = HostTarget::make(*host, a.width, a.height, VK_FORMAT_B8G8R8A8_SRGB);
        HostTarget tb = HostTarget::make(*host, b.width, b.height, VK_FORMAT_R8G8B8A8_SRGB);
        auto fa = lent->submit(*prepared, a, ta.target(a));
        ASSERT_TRUE(fa.ok()) << fa.error().message;
        auto fb = lent->submit(*prepared, b, tb.target(b));
        ASSERT_TRUE(fb.ok()) << fb.error().message;

        // The host's work after the second frame, ordered on the device by Penumbra's timeline.
        const HostSemaphore done = frameCompletion(*lent, *fb);
        ASSERT_NE(done.semaphore, VK_NULL_HANDLE);
        EXPECT_EQ(done.value, fb->timeline);
        VkSemaphoreSubmitInfo waitInfo{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
        waitInfo.semaphore = done.semaphore;
        waitInfo.value = done.value;
        waitInfo.stageMask = done.stages;
        VkSemaphoreSubmitInfo signalInfo{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
        signalInfo.semaphore = hostDone;
        signalInfo.value = 1;
        signalInfo.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
        VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
        submit.waitSemaphoreInfoCount = 1;
        submit.pWaitSemaphoreInfos = &waitInfo;
        submit.signalSemaphoreInfoCount = 1;
        submit.pSignalSemaphoreInfos = &signalInfo;
        ASSERT_EQ(vkQueueSubmit2(host->ctx->queue(), 1, &submit, VK_NULL_HANDLE), VK_SUCCESS);
        VkSemaphoreWaitInfo w{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
        const uint64_t one = 1;
        w.semaphoreCount = 1;
        w.pSemaphores = &hostDone;
        w.pValues = &one;
        ASSERT_EQ(vkWaitSemaphores(d, &w, 60ull * 1000 * 1000 * 1000), VK_SUCCESS);
        EXPECT_TRUE(lent->ready(*fa)); // the device finished both
        EXPECT_TRUE(lent->ready(*fb));

        EXPECT_EQ(ta.read(*host).pixels, ownA->display.pixels);
        EXPECT_EQ(tb.read(*host).pixels, ownB->display.pixels);
        auto outB = lent->wait(*fb), outA = lent->wait(*fa);
        ASSERT_TRUE(outA.ok() && outB.ok());
        EXPECT_TRUE(outA->display.pixels.empty());
        EXPECT_EQ(outB->spp, b.spp);
    }
    vkDestroySemaphore(d, hostDone, nullptr);
    EXPECT_TRUE(test::noValidationMessagesSince(host->ctx->validationLog(), before));
}

TEST_F(HostDeviceTest, BadHostImagesAreRefusedBeforeAnyWork) {
    auto host = test::ComputeDevice::create();
    ASSERT_TRUE(host);
    auto lent = Renderer::createOnHostDevice(test::lend(*host->ctx));
    ASSERT_TRUE(lent.ok());
    auto prepared = lent->prepare(makeDemoScene());
    ASSERT_TRUE(prepared.ok());
    const RenderSettings s = small(Quality::Raster);
    HostTarget t = HostTarget::make(*host, s.width, s.height, VK_FORMAT_R8G8B8A8_UNORM);
    HostImage bad = t.target(s);
    bad.width = 47;
    auto r = lent->render(*prepared, s, bad);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("47x32"), std::string::npos) << r.error().message;
    r = lent->render(*prepared, s, t.target(s)); // UNORM for srgb-framebuffer
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("needs an _SRGB host image"), std::string::npos) << r.error().message;
    bad = t.target(s);
    bad.format = VK_FORMAT_R16G16B16A16_SFLOAT;
    r = lent->render(*prepared, s, bad);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::BadInput);
}

// RenderSettings::view: the scene's camera given as a view renders the same bits; a moved
// view renders another image and starts the accumulation again; what is read back does not.
TEST_F(HostDeviceTest, TheViewCameraReplacesTheScenesAndRestartsAccumulation) {
    const Scene scene = makeDemoScene();
    auto prepared = test::renderer().prepare(scene);
    ASSERT_TRUE(prepared.ok());
    RenderSettings s = small(Quality::Raster);
    s.accumulate = true;
    auto byIndex = test::renderer().render(*prepared, s);
    ASSERT_TRUE(byIndex.ok());
    s.view = scene.cameras[0];
    s.readBackRadiance = true; // asked for later: the accumulation goes on
    auto byView = test::renderer().render(*prepared, s);
    ASSERT_TRUE(byView.ok());
    EXPECT_EQ(byView->spp, 2 * s.spp);
    RenderSettings once = small(Quality::Raster);
    once.spp = 2 * s.spp;
    once.accumulate = true;
    once.readBackRadiance = true;
    auto prepared2 = test::renderer().prepare(scene);
    ASSERT_TRUE(prepared2.ok());
    auto single = test::renderer().render(*prepared2, once);
    ASSERT_TRUE(single.ok());
    EXPECT_EQ(byView->mean.pixels, single->mean.pixels);

    s.view->position.x += 0.5f;
    auto moved = test::renderer().render(*prepared, s);
    ASSERT_TRUE(moved.ok());
    EXPECT_EQ(moved->spp, s.spp);
    EXPECT_NE(moved->display.pixels, byIndex->display.pixels);

    s.view->target = s.view->position;
    auto bad = test::renderer().render(*prepared, s);
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("view camera"), std::string::npos) << bad.error().message;
}
