// The exposure pass (render/passes/exposure.h) on buffers of radiance written here: the
// log-average luminance and its EV against a double-precision reference, non-finite pixels
// left out, sizes that end inside a workgroup and span many, the clamp, and the same bits on
// every run.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "compute_device.h"
#include "render/passes/exposure.h"
#include "test_util.h"

using namespace penumbra;

namespace {

// What the pass computes, from its definition: Y = 0.2126 R + 0.7152 G + 0.0722 B (BT.709),
// Lavg = exp(mean(ln(1e-4 + max(Y, 0)))) over the pixels whose Y is finite,
// EV = log2(0.18 / Lavg) clamped to [-16, 16].
struct Expected {
    double ev = 0.0, logAverage = 0.0;
    uint32_t pixels = 0;
};
Expected reference(const std::vector<glm::vec4>& radiance) {
    double sum = 0.0;
    Expected e;
    for (const glm::vec4& c : radiance) {
        const double y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
        if (!std::isfinite(y)) continue;
        sum += std::log(1e-4 + std::max(y, 0.0));
        ++e.pixels;
    }
    if (e.pixels == 0) return e;
    e.logAverage = std::exp(sum / e.pixels);
    e.ev = std::clamp(std::log2(0.18 / e.logAverage), -16.0, 16.0);
    return e;
}

struct Metered {
    gpu::ExposureGpu result{};
    size_t validationMessages = 0;
};

Result<Metered> meter(test::ComputeDevice& d, const std::vector<glm::vec4>& radiance) {
    auto pass = render::ExposurePass::create(render::PassContext{*d.ctx, VK_NULL_HANDLE}, {});
    PENUMBRA_TRY(pass);
    auto targets = render::ExposureTargets::create(d.ctx->device(), *d.alloc, uint32_t(radiance.size()));
    PENUMBRA_TRY(targets);
    const size_t bytes = radiance.size() * sizeof(glm::vec4);
    auto buffer = vk::Buffer::create(d.ctx->device(), *d.alloc, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                     vk::MemoryUsage::Readback);
    PENUMBRA_TRY(buffer);
    buffer->upload(radiance.data(), bytes);
    const size_t before = d.ctx->validationLog().count();
    PENUMBRA_TRY(vk::recordAndWait(*d.ctx, d.submitter, [&](vk::Recorder& rec) {
        pass->record(rec, *buffer, *targets);
        rec.copy(targets->result, targets->readback);
        rec.require(vk::Use::of(targets->readback, vk::use::kHostRead));
    }));
    Metered m;
    std::memcpy(&m.result, targets->readback.mapped(), sizeof(m.result));
    m.validationMessages = d.ctx->validationLog().count() - before;
    return m;
}

std::vector<glm::vec4> randomRadiance(size_t n, uint32_t seed) {
    test::TestRng rng{seed};
    std::vector<glm::vec4> r(n);
    for (glm::vec4& c : r)
        c = glm::vec4(std::exp2(rng.uniform() * 16.0f - 8.0f), std::exp2(rng.uniform() * 16.0f - 8.0f),
                      rng.uniform() < 0.05f ? 0.0f : std::exp2(rng.uniform() * 16.0f - 8.0f), 1.0f);
    return r;
}

} // namespace

TEST(ExposureGpu, LogAverageAndEvFollowTheDefinition) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    // One pixel, a part of a workgroup, exactly one, one and a bit, many (a 1920x1080 frame).
    for (size_t n : {size_t(1), size_t(1000), size_t(8192), size_t(8193), size_t(1920 * 1080)}) {
        const std::vector<glm::vec4> radiance = randomRadiance(n, uint32_t(n));
        auto m = meter(*d, radiance);
        ASSERT_TRUE(m) << m.error().message;
        const Expected e = reference(radiance);
        std::printf("%zu pixels: EV %.6f (reference %.6f), Lavg %.6g (%.6g)\n", n, m->result.ev, e.ev,
                    m->result.logAverage, e.logAverage);
        EXPECT_EQ(m->result.pixels, e.pixels);
        EXPECT_NEAR(m->result.ev, e.ev, 1e-4) << n;
        EXPECT_NEAR(m->result.logAverage / e.logAverage, 1.0, 1e-4) << n;
        EXPECT_NEAR(m->result.scale, std::exp2(e.ev), 1e-4 * std::exp2(e.ev)) << n;
        EXPECT_EQ(m->validationMessages, 0u);
    }
}

TEST(ExposureGpu, UniformRadianceMapsToMiddleGreyAndTwiceAsBrightIsOneEvLess) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    for (float l : {0.05f, 0.5f, 1.0f, 3.0f}) {
        auto once = meter(*d, std::vector<glm::vec4>(5000, glm::vec4(l, l, l, 1.0f)));
        auto twice = meter(*d, std::vector<glm::vec4>(5000, glm::vec4(2 * l, 2 * l, 2 * l, 1.0f)));
        ASSERT_TRUE(once && twice);
        // Y = l (the weights sum to 1); the epsilon shifts EV by log2(1 + 1e-4 / l), under 3e-3.
        EXPECT_NEAR(once->result.ev, std::log2(0.18 / l), 3e-3) << l;
        EXPECT_NEAR(once->result.ev, std::log2(0.18 / (l + 1e-4)), 1e-4) << l;
        EXPECT_NEAR(once->result.ev - twice->result.ev, 1.0, 3e-3) << l;
    }
}

TEST(ExposureGpu, NonFinitePixelsAreLeftOut) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<glm::vec4> clean(4096, glm::vec4(0.36f, 0.36f, 0.36f, 1.0f));
    std::vector<glm::vec4> dirty = clean;
    for (size_t i = 0; i < dirty.size(); i += 97)
        dirty[i] = i % 2 ? glm::vec4(inf, 0.0f, 0.0f, 1.0f) : glm::vec4(0.1f, nan, 0.2f, 1.0f);
    dirty.push_back(glm::vec4(-inf, 1.0f, 1.0f, 1.0f));
    dirty.push_back(glm::vec4(inf, -inf, 0.0f, 1.0f)); // NaN luminance
    auto a = meter(*d, clean);
    auto b = meter(*d, dirty);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->result.pixels, 4096u);
    EXPECT_EQ(b->result.pixels, 4096u - (4096u + 96u) / 97u);
    EXPECT_TRUE(std::isfinite(b->result.ev));
    EXPECT_NEAR(b->result.ev, a->result.ev, 1e-5) << "the same grey without them";
    EXPECT_NEAR(a->result.ev, std::log2(0.18 / (0.36 + 1e-4)), 1e-4);
    // Nothing finite at all: EV 0, nothing counted.
    auto none = meter(*d, std::vector<glm::vec4>(10, glm::vec4(nan)));
    ASSERT_TRUE(none);
    EXPECT_EQ(none->result.pixels, 0u);
    EXPECT_EQ(none->result.ev, 0.0f);
    EXPECT_EQ(none->result.scale, 1.0f);
}

TEST(ExposureGpu, TheEvIsClampedAndBlackCountsAsTheEpsilon) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    auto black = meter(*d, std::vector<glm::vec4>(300, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)));
    auto bright = meter(*d, std::vector<glm::vec4>(300, glm::vec4(1e9f)));
    auto dim = meter(*d, std::vector<glm::vec4>(300, glm::vec4(1e-9f)));
    ASSERT_TRUE(black && bright && dim);
    EXPECT_NEAR(black->result.ev, std::log2(0.18 / 1e-4), 1e-3); // 10.81 EV: black is the epsilon
    EXPECT_NEAR(black->result.logAverage, 1e-4, 1e-8);
    EXPECT_EQ(bright->result.ev, -16.0f);
    EXPECT_NEAR(dim->result.ev, std::log2(0.18 / (1e-4 + 1e-9)), 1e-3);
}

TEST(ExposureGpu, RepeatsToTheBit) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const std::vector<glm::vec4> radiance = randomRadiance(640 * 480 + 17, 3);
    auto a = meter(*d, radiance);
    auto b = meter(*d, radiance);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(std::memcmp(&a->result, &b->result, sizeof(gpu::ExposureGpu)), 0);
}
