// The wavefront path tracer (engine/src/render/passes/wavefront.h) against the megakernel:
// the same paths, so the same bits of the mean, the variance and every counter, across the
// settings that change the path code (qualities, light sampling modes, environment
// strategies, samplers, normal strategies, compensation, clamp, depth limits, alpha cut-outs,
// emitters). Every statistical test of path_trace_test.cpp runs on the megakernel (the
// default on lavapipe); these equalities carry them over to the wavefront. Its kernel
// statistics account for every path.
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/renderer.h"
#include "penumbra/scene.h"
#include "vk/faults.h"

using namespace penumbra;

namespace {

class Wavefront : public test::GpuTest {};

RenderSettings small(Quality q) {
    RenderSettings s;
    s.width = 32;
    s.height = 20;
    s.spp = 3;
    s.seed = 5;
    s.quality = q;
    s.maxDepth = 5;
    s.rouletteDepth = 2;
    s.encoding = OutputEncoding::Linear;
    s.readBackRadiance = true;
    return s;
}

// The demo with one object cut out (alphaMode MASK below its cutoff) and one that emits, so the
// alpha and emitter code runs too.
Scene demoWithCutOutAndEmitter() {
    Scene scene = makeDemoScene();
    EXPECT_GE(scene.materials.size(), 4u);
    scene.materials[1].alphaMode = AlphaMode::Mask;
    scene.materials[1].alphaCutoff = 0.5f;
    scene.materials[1].baseColorFactor.a = 0.25f;
    scene.materials[2].emissiveFactor = glm::vec3(3.0f, 2.0f, 1.0f);
    // A lamp's usual material, a black Lambert: the sampler's lobe choice there is the general
    // one's (specularLobeProbability 1/2), so the counters of the paths that go on agree too.
    scene.materials[2].baseColorFactor = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    scene.materials[2].metallicFactor = 0.0f;
    scene.materials[2].specularFactor = 0.0f;
    // And a Lambert one, which the Lambert shade key takes.
    scene.materials[3].metallicFactor = 0.0f;
    scene.materials[3].specularFactor = 0.0f;
    return scene;
}

bool sameBits(const ImageF& a, const ImageF& b) {
    return a.pixels.size() == b.pixels.size() &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// The wavefront's paths against the megakernel's; `texelCap` (0: none) caps the device's
// maxTexelBufferElements for the wavefront's render only, after the scene is prepared.
void expectSame(const Scene& scene, RenderSettings s, const std::string& what, uint32_t texelCap = 0,
                std::vector<KernelStats>* kernels = nullptr) {
    SCOPED_TRACE(what);
    auto prepared = test::renderer().prepare(scene);
    ASSERT_TRUE(prepared) << prepared.error().message;
    s.pathKernel = PathKernel::Megakernel;
    auto mega = test::renderer().render(*prepared, s);
    ASSERT_TRUE(mega) << mega.error().message;
    s.pathKernel = PathKernel::Wavefront;
    vk::faults().texelBufferElements = texelCap;
    auto wave = test::renderer().render(*prepared, s);
    vk::faults().texelBufferElements = 0;
    ASSERT_TRUE(wave) << wave.error().message;
    if (kernels) *kernels = wave->paths.kernels;
    EXPECT_FALSE(mega->features.active(Effect::Wavefront));
    EXPECT_TRUE(wave->features.active(Effect::Wavefront));
    EXPECT_TRUE(mega->paths.kernels.empty());
    EXPECT_FALSE(wave->paths.kernels.empty());
    EXPECT_TRUE(sameBits(mega->mean, wave->mean)) << "the means differ";
    EXPECT_TRUE(sameBits(mega->variance, wave->variance)) << "the variances differ";
    EXPECT_EQ(mega->paths.paths, wave->paths.paths);
    EXPECT_EQ(mega->paths.rays, wave->paths.rays);
    EXPECT_EQ(mega->paths.nodeVisits, wave->paths.nodeVisits);
    EXPECT_EQ(mega->paths.interactions, wave->paths.interactions);
    EXPECT_EQ(mega->paths.rejected, wave->paths.rejected);
    double sum = 0.0;
    for (float v : wave->mean.pixels)
        sum += v;
    EXPECT_GT(sum, 0.0) << "a lit image";
}

} // namespace

TEST_F(Wavefront, TracesTheMegakernelsPathsToTheBit) {
    const Scene demo = makeDemoScene();
    const Scene cutOut = demoWithCutOutAndEmitter();
    const struct {
        const char* name;
        const Scene* scene;
        Quality quality;
        std::function<void(RenderSettings&)> change;
    } cases[] = {
        {"reference, thin lens", &demo, Quality::Reference, [](RenderSettings&) {}},
        {"hybrid from the G-buffer", &demo, Quality::Hybrid, [](RenderSettings& s) { s.apertureRadius = 0.0f; }},
        {"material samples only", &demo, Quality::Reference,
         [](RenderSettings& s) { s.sampling = LightSampling::Brdf; }},
        {"light samples only, depth 1", &demo, Quality::Reference,
         [](RenderSettings& s) {
             s.sampling = LightSampling::Nee;
             s.maxDepth = 1;
         }},
        {"sphere environment samples, independent sampler", &demo, Quality::Reference,
         [](RenderSettings& s) {
             s.environmentSampling = EnvironmentSampling::Sphere;
             s.sampleSequence = SampleSequence::Independent;
         }},
        {"microfacet normals", &demo, Quality::Reference,
         [](RenderSettings& s) { s.normalStrategy = NormalStrategy::Microfacet; }},
        {"switch normals, compensation, clamp", &demo, Quality::Reference,
         [](RenderSettings& s) {
             s.normalStrategy = NormalStrategy::Switch;
             s.energyCompensation = true;
             s.radianceClamp = 2.0f;
         }},
        {"cut-out and emitter, reference", &cutOut, Quality::Reference, [](RenderSettings&) {}},
        {"cut-out and emitter, hybrid, MIS off", &cutOut, Quality::Hybrid,
         [](RenderSettings& s) {
             s.apertureRadius = 0.0f;
             s.sampling = LightSampling::Nee;
         }},
    };
    for (const auto& c : cases) {
        RenderSettings s = small(c.quality);
        c.change(s);
        expectSame(*c.scene, s, c.name);
    }
}

// A device whose buffers hold fewer paths than the image has pixels gets the image in stripes
// (WavefrontPass::launchFor), each stripe's state in the same buffers: the same bits. Capping
// maxTexelBufferElements at 1024 leaves room for 128 or 256 paths (the largest view has 4 to
// 8 texels a path), so the 640 pixels take three or more stripes.
TEST_F(Wavefront, StripesAnImageLargerThanItsStateToTheBit) {
    for (Quality q : {Quality::Reference, Quality::Hybrid}) {
        RenderSettings s = small(q);
        if (q == Quality::Hybrid) s.apertureRadius = 0.0f;
        std::vector<KernelStats> kernels;
        expectSame(demoWithCutOutAndEmitter(), s, q == Quality::Hybrid ? "hybrid" : "reference", 1024, &kernels);
        bool sawStart = false;
        for (const KernelStats& k : kernels)
            if (k.name == "start") {
                sawStart = true;
                EXPECT_GE(k.dispatches, 3u * s.spp) << "three or more stripes a sample";
                EXPECT_EQ(k.items, uint64_t(s.width) * s.height * s.spp);
            }
        EXPECT_TRUE(sawStart);
    }
}

// Samples rendered 1 + 2 + 3 at a time are the bits of 6 in one call, on the wavefront too.
TEST_F(Wavefront, AccumulatesAcrossCallsAsInOne) {
    const Scene scene = makeDemoScene();
    RenderSettings s = small(Quality::Reference);
    s.pathKernel = PathKernel::Wavefront;
    s.accumulate = true;
    s.spp = 6;
    auto prepared = test::renderer().prepare(scene);
    ASSERT_TRUE(prepared) << prepared.error().message;
    auto once = test::renderer().render(*prepared, s);
    ASSERT_TRUE(once) << once.error().message;
    auto other = test::renderer().prepare(scene);
    ASSERT_TRUE(other) << other.error().message;
    std::optional<RenderOutput> last;
    for (uint32_t spp : {1u, 2u, 3u}) {
        s.spp = spp;
        auto out = test::renderer().render(*other, s);
        ASSERT_TRUE(out) << out.error().message;
        last = std::move(*out);
    }
    EXPECT_EQ(last->spp, 6u);
    EXPECT_TRUE(sameBits(once->mean, last->mean));
}

// Every path starts and finishes once per sample; the kernels between them work on what the
// queues held, never on more lanes than they launched.
TEST_F(Wavefront, ItsStatisticsAccountForEveryPath) {
    RenderSettings s = small(Quality::Reference);
    s.pathKernel = PathKernel::Wavefront;
    auto out = test::renderer().render(demoWithCutOutAndEmitter(), s);
    ASSERT_TRUE(out) << out.error().message;
    const uint64_t paths = uint64_t(s.width) * s.height * s.spp;
    uint64_t shaded = 0, extended = 0, escaped = 0;
    bool sawCutOut = false, sawEmissive = false, sawLambert = false;
    for (const KernelStats& k : out->paths.kernels) {
        SCOPED_TRACE(k.name + " " + k.key);
        EXPECT_LE(k.items, k.lanes);
        EXPECT_GT(k.dispatches, 0u);
        if (k.name == "start" || k.name == "finish") {
            EXPECT_EQ(k.items, paths);
            // A small image's samples go in one launch (WavefrontPass::launchFor); hybrid's
            // G-buffer holds one sample, so it launches each on its own.
            EXPECT_EQ(k.dispatches, 1u) << "reference quality: the 3 samples of 32x20 pixels in one launch";
        }
        if (k.name == "shade") shaded += k.items;
        if (k.name == "extend") extended += k.items;
        if (k.name == "escape") escaped += k.items;
        sawCutOut |= k.key.find("alpha-mask") != std::string::npos;
        sawEmissive |= k.key.find("emissive") != std::string::npos;
        sawLambert |= k.key.find("lambert") != std::string::npos;
    }
    EXPECT_TRUE(sawCutOut && sawEmissive && sawLambert)
        << "the cut-out, the emitter and the Lambert material have shade kernels of their own";
    EXPECT_EQ(out->paths.interactions, shaded) << "one shade item per interaction";
    // Every traced ray hits (a shade item, or past the depth limit) or escapes.
    EXPECT_LE(escaped + shaded, extended + paths);
    EXPECT_GT(escaped, 0u);
    EXPECT_EQ(out->paths.rejected, 0u);

    s.quality = Quality::Hybrid;
    s.apertureRadius = 0.0f; // a pinhole: hybrid paths start at the G-buffer
    auto hybrid = test::renderer().render(demoWithCutOutAndEmitter(), s);
    ASSERT_TRUE(hybrid) << hybrid.error().message;
    for (const KernelStats& k : hybrid->paths.kernels)
        if (k.name == "start" || k.name == "finish") {
            EXPECT_EQ(k.dispatches, s.spp) << k.name << ": hybrid launches one sample at a time";
            EXPECT_EQ(k.items, paths) << k.name;
        }
}
