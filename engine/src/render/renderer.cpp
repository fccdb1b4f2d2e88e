// Renderer: the public facade (penumbra/renderer.h) and the sequence of passes per quality.
//   raster     per sample: the G-buffer (jittered), then the deferred pass shades it into the
//              running mean and M2;
//   hybrid     per sample: the G-buffer, then the path pass traces from its hits (with an open
//              thin lens the FeatureSet has no G-buffer: as reference);
//   reference  per sample: the path pass traces from the camera;
// then the resolve: with the gather, the pinhole's G-buffer and the depth-of-field pass; with
// automatic exposure the exposure pass (metering what is encoded); the encode pass; the
// copies to the host.
// Each pass declares what it reads and writes (render/passes/), and the frame recorder places
// the barriers (vk/recorder.h). SceneResources builds what a frame's effects need; TargetCache
// keeps the targets and what their mean has accumulated; FrameSubmission submits. A frame is
// submitted into one of kMaxFramesInFlight slots (its timestamp pools, its host-visible copies,
// what wait() needs to finish its RenderOutput); render() is submit, then wait.
#include "penumbra/renderer.h"
#include "penumbra/vulkan_host.h"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <functional>

#include "features/feature_set.h"
#include "precompute/view.h"
#include "render/frame_submission.h"
#include "render/frame_targets.h"
#include "render/pass_cache.h"
#include "render/passes/deferred.h"
#include "render/passes/dof_gather.h"
#include "render/passes/encode.h"
#include "render/passes/exposure.h"
#include "render/passes/gbuffer.h"
#include "render/passes/path_trace.h"
#include "render/passes/wavefront.h"
#include "render/scene_resources.h"
#include "render/variants.h"
#include "settings/settings.h"
#include "shared/random.h"
#include "vk/context.h"

namespace penumbra {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string versionString(uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

DeviceReport reportOf(uint32_t index, const vk::DeviceCandidate& c) {
    return {index, c.name, std::string(vk::toString(c.kind)), c.driver, versionString(c.apiVersion), c.rejections};
}

// The path passes' variant for a frame with these effects (hybrid when its paths start at the
// G-buffer).
render::PathVariant pathVariant(const render::SceneResources& scene, const FeatureSet& f, const RenderSettings& s) {
    const bool hybrid = s.quality == Quality::Hybrid && f.active(Effect::GBuffer);
    render::PathVariant variant = render::pathVariantFor(scene.gpu().features, f, s, hybrid);
    variant.environmentKind = scene.gpu().environmentKind;
    return variant;
}

// The wavefront's: the path variant with the scene's shade keys.
render::WavefrontVariant wavefrontVariant(const render::SceneResources& scene, const render::PathVariant& path) {
    return {path, scene.gpu().shadeKeys};
}

std::string frameName(const RenderSettings& s) {
    return "rendering a " + std::to_string(s.width) + "x" + std::to_string(s.height) + " " +
           std::string(toString(s.quality)) + " frame";
}

} // namespace

struct PreparedScene::Impl {
    uint64_t serial = 0; // unique per renderer: what progressive accumulation continues
    render::SceneResources scene;
    double prepareMs = 0.0;
    // The renderer's submitter and the timeline value of the last frame of this scene: its
    // resources outlive that frame's work on the device.
    vk::Submitter* submitter = nullptr;
    uint64_t lastUse = 0;

    void waitForFrames() const {
        if (submitter && lastUse) (void)submitter->wait(lastUse); // a lost device answers at once
    }
};

PreparedScene::PreparedScene(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
PreparedScene::PreparedScene(PreparedScene&&) noexcept = default;
PreparedScene& PreparedScene::operator=(PreparedScene&& o) noexcept {
    if (this != &o) {
        if (m_impl) m_impl->waitForFrames();
        m_impl = std::move(o.m_impl);
    }
    return *this;
}
PreparedScene::~PreparedScene() {
    if (m_impl) m_impl->waitForFrames();
}
double PreparedScene::prepareMs() const {
    return m_impl->prepareMs;
}

using KernelStatsReader = std::function<std::vector<render::WavefrontKernelStats>()>;

// One frame in flight, or a free place for one (frame == 0).
struct FrameSlot {
    render::FrameSubmission::Pools timers; // one timestamp pool per command buffer of the frame in flight
    render::FrameReadbacks readbacks;
    uint64_t frame = 0;    // FrameTicket::frame
    uint64_t timeline = 0; // FrameTicket::timeline
    RenderSettings settings;
    bool hostImage = false;
    RenderOutput out; // what was known at submit: filled in by wait()
    // The wavefront's kernel statistics, read from its (shared) state once the frame finished.
    KernelStatsReader kernelStats;

    void release() {
        frame = timeline = 0;
        out = {};
        kernelStats = nullptr;
    }
};

// Tickets name their renderer: one of another is refused, not mistaken for one of this one's.
std::atomic<uint64_t> g_nextRenderer{1};

struct Renderer::Impl {
    // Declaration order is destruction order reversed: the context goes last.
    std::unique_ptr<vk::Context> ctx;
    std::unique_ptr<vk::MemoryAllocator> alloc;
    vk::Submitter submitter;
    std::optional<render::RenderDevice> device;
    render::TextureSetLayout textureLayout;
    render::StandIns standIns; // bound where a pipeline reads nothing
    std::optional<render::PassCache> passes;
    std::array<FrameSlot, Renderer::kMaxFramesInFlight> frameSlots;
    render::TargetCache targets;
    // The wavefront's kernel statistics of the frame being recorded (moved to its slot).
    KernelStatsReader kernelStats;
    DeviceReport report;
    uint64_t nextSceneSerial = 1;
    uint64_t nextFrame = 1;
    uint64_t id = g_nextRenderer.fetch_add(1);

    // Penumbra's submissions finish before anything they use is destroyed (a render that
    // failed half-way may leave some in flight); the host's device is not waited for.
    ~Impl() {
        if (ctx) (void)submitter.waitIdle();
    }
    static Result<Renderer> onContext(std::unique_ptr<vk::Context> ctx);
    Error during(const std::string& what, Error e) const;
    Result<void> usable() const;
    Result<void> check(const RenderSettings& s, size_t cameraCount, const HostImage* host = nullptr) const;
    Result<PreparedScene::Impl> prepare(const Scene& scene);
    Result<FrameTicket> submit(PreparedScene::Impl& prepared, const RenderSettings& s, const HostImage* host,
                               const ProgressCallback& progress);
    Result<RenderOutput> wait(const FrameTicket& ticket);
    // The slot of this ticket's frame in flight, or the error that says why there is none.
    Result<FrameSlot*> slotOf(const FrameTicket& ticket);
    const FrameSlot* findSlot(const FrameTicket& ticket) const;
    uint32_t inFlight() const;
    // Reads the kernel statistics of the frames in flight that have them, once the device has
    // finished those frames: before the wavefront state they live in is written again.
    Result<void> settleKernelStats();
    // After a failure: what the targets' SyncStates say was recorded may never have run, so the
    // next frame makes them anew, once the device is idle (the frames in flight that read the
    // wavefront state get their statistics first).
    void dropTargets() {
        if (submitter.waitIdle()) (void)settleKernelStats();
        for (FrameSlot& slot : frameSlots)
            slot.kernelStats = nullptr;
        targets.drop();
    }

    // One frame of `s` from `camera`, its effects decided.
    struct Frame {
        const render::SceneResources& scene;
        const RenderSettings& s;
        const Camera& camera;
        const FeatureSet& f;
        gpu::LensCameraGpu lens;
        render::FrameTargets& t;
    };
    // The G-buffer pass for the frame's materials: raster and hybrid samples, the gather's pinhole.
    Result<const render::GBufferPass*> gbufferPass(const Frame& frame) {
        return passes->get<render::GBufferPass>(render::materialFeaturesFor(frame.scene.gpu().features, frame.f));
    }
    Result<void> rasterSamples(render::FrameSubmission& submission, const Frame& frame, uint32_t first);
    Result<void> tracedSamples(render::FrameSubmission& submission, const Frame& frame, uint32_t first);
    Result<uint64_t> resolve(render::FrameSubmission& submission, const Frame& frame, uint32_t samples,
                             const HostImage* host, const render::FrameReadbacks& readbacks);
};

namespace {

std::vector<KernelStats> kernelStatsOf(const KernelStatsReader& read) {
    std::vector<KernelStats> out;
    for (const render::WavefrontKernelStats& k : read())
        out.push_back({k.name, k.shade ? render::shadeKeyName(k.shadeBits) : "", k.dispatches, k.items, k.lanes});
    return out;
}

} // namespace

// The settings, against the device and a scene with `cameraCount` cameras.
Result<void> Renderer::Impl::check(const RenderSettings& s, size_t cameraCount, const HostImage* host) const {
    PENUMBRA_TRY(validateSettings(s));
    PENUMBRA_TRY(render::checkTargetLimits(*ctx, s));
    if (s.view)
        PENUMBRA_TRY(validateCamera(*s.view, "view camera"));
    else if (s.camera >= cameraCount)
        return badInput("camera " + std::to_string(s.camera) + " does not exist: the scene has " +
                        std::to_string(cameraCount) + " camera(s), numbered from 0");
    if (host) PENUMBRA_TRY(render::checkHostImage(*host, s));
    return {};
}

Result<PreparedScene::Impl> Renderer::Impl::prepare(const Scene& scene) {
    PENUMBRA_TRY(validateScene(scene));
    const auto t0 = Clock::now();
    PreparedScene::Impl p;
    PENUMBRA_ASSIGN(p.scene, render::SceneResources::prepare(*device, textureLayout, standIns, scene));
    p.prepareMs = msSince(t0);
    p.serial = nextSceneSerial++;
    p.submitter = &submitter;
    return p;
}

uint32_t Renderer::Impl::inFlight() const {
    uint32_t n = 0;
    for (const FrameSlot& slot : frameSlots)
        n += slot.frame != 0;
    return n;
}

const FrameSlot* Renderer::Impl::findSlot(const FrameTicket& ticket) const {
    if (ticket.renderer != id || ticket.frame == 0) return nullptr;
    for (const FrameSlot& slot : frameSlots)
        if (slot.frame == ticket.frame) return &slot;
    return nullptr;
}

Result<FrameSlot*> Renderer::Impl::slotOf(const FrameTicket& ticket) {
    if (const FrameSlot* slot = findSlot(ticket)) return const_cast<FrameSlot*>(slot);
    const std::string frame = "frame ticket " + std::to_string(ticket.frame);
    if (ticket.frame == 0 && ticket.renderer == 0)
        return badInput("an empty frame ticket: no frame was submitted with it");
    if (ticket.renderer != id) return badInput(frame + " is another renderer's");
    if (ticket.frame >= nextFrame) return badInput(frame + " was never submitted");
    return badInput(frame + " was waited for already (each frame is waited for once)");
}

Result<void> Renderer::Impl::settleKernelStats() {
    for (FrameSlot& slot : frameSlots)
        if (slot.frame && slot.kernelStats) {
            PENUMBRA_TRY(submitter.wait(slot.timeline));
            slot.out.paths.kernels = kernelStatsOf(slot.kernelStats);
            slot.kernelStats = nullptr;
        }
    return {};
}

Result<FrameTicket> Renderer::Impl::submit(PreparedScene::Impl& prepared, const RenderSettings& s,
                                           const HostImage* host, const ProgressCallback& progress) {
    const auto callStart = Clock::now();
    render::SceneResources& scene = prepared.scene;
    PENUMBRA_TRY(check(s, scene.cameras().size(), host));
    FrameSlot* slot = nullptr;
    for (FrameSlot& candidate : frameSlots)
        if (!slot && candidate.frame == 0) slot = &candidate;
    if (!slot) {
        std::string frames;
        for (const FrameSlot& busy : frameSlots)
            frames += (frames.empty() ? "" : ", ") + std::to_string(busy.frame);
        return badInput(std::to_string(frameSlots.size()) +
                        " frames are in flight already (the most there may be; frames " + frames +
                        "): wait for one before submitting another");
    }
    PENUMBRA_TRY(settleKernelStats());
    const Camera& camera = s.view ? *s.view : scene.cameras()[s.camera];
    RenderOutput& out = slot->out;
    out = {};
    // Whatever fails below leaves the slot free.
    struct Release {
        FrameSlot* slot;
        ~Release() {
            if (slot) slot->release();
        }
    } release{slot};
    PENUMBRA_ASSIGN(out.focusDistance, precompute::focusDistance(scene.world(), camera, s));
    const bool cpu = ctx->deviceInfo().kind == vk::DeviceKind::Cpu;
    out.features = features::decideFeatures(scene.traits(), s, camera, {cpu});

    // Only what this frame's effects need is made: each once per scene, kept for later frames.
    auto t0 = Clock::now();
    PENUMBRA_TRY(scene.ensure(*device, *passes, out.features, s, camera));
    out.timings.uploadMs = msSince(t0);
    // Auto's megakernel for a short render on a CPU saves the wavefront's pipeline compiles; where
    // an earlier frame built them for this scene, the faster wavefront costs nothing more.
    if (s.pathKernel == PathKernel::Auto && s.quality != Quality::Raster &&
        !out.features.active(Effect::Wavefront) &&
        passes->has<render::WavefrontPass>(wavefrontVariant(scene, pathVariant(scene, out.features, s))))
        out.features = features::decideFeatures(scene.traits(), s, camera, {cpu, true});

    t0 = Clock::now();
    render::FrameTargets* t = nullptr;
    PENUMBRA_ASSIGN(t, targets.get(*device, s, host ? host->format : render::displayFormatFor(s)));
    PENUMBRA_TRY(slot->readbacks.prepare(*device, s, host != nullptr));
    const uint32_t first = targets.firstSample(prepared.serial, s, camera, out.focusDistance); // progressive: go on
    targets.startFrame();
    kernelStats = nullptr;
    out.spp = first + s.spp;
    const Frame frame{scene, s, camera, out.features, precompute::lensCamera(camera, s, out.focusDistance), *t};
    render::FrameSubmission submission(*device, slot->timers, out.timings, &progress, callStart);
    Result<void> recorded = s.quality == Quality::Raster ? rasterSamples(submission, frame, first)
                                                         : tracedSamples(submission, frame, first);
    Result<uint64_t> submitted =
        recorded ? resolve(submission, frame, out.spp, host, slot->readbacks) : Result<uint64_t>(recorded.error());
    if (!submitted) {
        // Frames in flight before this one keep their own copies and finish as they would.
        kernelStats = nullptr;
        dropTargets();
        return submitted.error();
    }
    // The device runs the next frame's samples after this one's: it goes on from here.
    targets.finished(prepared.serial, s, camera, out.focusDistance, out.spp);
    prepared.lastUse = *submitted;
    out.timings.renderMs = msSince(t0); // wait() adds the time it waits for the device
    release.slot = nullptr;
    slot->frame = nextFrame++;
    slot->timeline = *submitted;
    slot->settings = s;
    slot->settings.view.reset(); // what reading back needs; the camera may go
    slot->hostImage = host != nullptr;
    slot->kernelStats = std::move(kernelStats);
    kernelStats = nullptr;
    return FrameTicket{slot->frame, slot->timeline, id};
}

Result<RenderOutput> Renderer::Impl::wait(const FrameTicket& ticket) {
    FrameSlot* slot = nullptr;
    PENUMBRA_ASSIGN(slot, slotOf(ticket));
    const std::string what = frameName(slot->settings) + (slot->hostImage ? " into the host's image" : "");
    if (auto ok = usable(); !ok) {
        slot->release();
        return ok.error();
    }
    auto t0 = Clock::now();
    RenderOutput& out = slot->out;
    if (auto done = render::FrameSubmission::complete(*device, slot->timers, out.timings, slot->timeline); !done) {
        slot->release();
        dropTargets(); // as after a failed submit
        return during(what, done.error());
    }
    out.timings.renderMs += msSince(t0);
    t0 = Clock::now();
    render::unpackReadbacks(slot->readbacks, slot->settings, slot->hostImage, out);
    if (slot->kernelStats) out.paths.kernels = kernelStatsOf(slot->kernelStats);
    out.timings.readbackMs = msSince(t0);
    RenderOutput result = std::move(out);
    slot->release();
    return result;
}

// Per sample: the G-buffer with the sample's jitter, then the deferred pass shades it into the
// mean and M2.
Result<void> Renderer::Impl::rasterSamples(render::FrameSubmission& submission, const Frame& frame, uint32_t first) {
    const auto& [scene, s, camera, f, lens, t] = frame;
    const render::GBufferPass* gbuffer = nullptr;
    PENUMBRA_ASSIGN(gbuffer, gbufferPass(frame));
    render::DeferredVariant variant = render::deferredVariantFor(f, s, scene.gpu());
    // Sample 0 has its own pipeline, which writes without reading the mean and M2.
    const render::DeferredPass* deferred = nullptr;
    const render::DeferredPass* deferredFirst = nullptr;
    if (first + s.spp > 1) PENUMBRA_ASSIGN(deferred, passes->get<render::DeferredPass>(variant));
    variant.firstSample = true;
    if (first == 0) PENUMBRA_ASSIGN(deferredFirst, passes->get<render::DeferredPass>(variant));
    const render::DeferredLighting lighting = scene.deferredLighting(variant);
    const render::DeferredTiles* tiles = nullptr;
    PENUMBRA_ASSIGN(tiles, t.tileLists(*device));
    gpu::RasterParams raster = precompute::rasterParams(camera, s);
    gpu::DeferredParams shade = precompute::deferredParams(camera, s, raster);
    const render::Accumulation accum = t.accumulation();
    const glm::vec2 pixelToNdc = 2.0f / glm::vec2(float(s.width), float(s.height));
    return submission.samples(first, s.spp, 1, [&](vk::Recorder& rec, uint32_t i, uint32_t) {
        raster.jitterNdc = precompute::jitter(s.seed, i, s) * pixelToNdc;
        shade.jitterNdc = raster.jitterNdc;
        shade.sampleIndex = i;
        gbuffer->record(rec, scene.gpu(), t.gbuffer, raster);
        (i == 0 ? deferredFirst : deferred)->record(rec, scene.gpu(), lighting, t.gbuffer, *tiles, accum, shade);
    });
}

// Per sample: one path per pixel (hybrid: from the sample's G-buffer), into the mean and M2.
Result<void> Renderer::Impl::tracedSamples(render::FrameSubmission& submission, const Frame& frame, uint32_t first) {
    const auto& [scene, s, camera, f, lens, t] = frame;
    const render::PathVariant variant = pathVariant(scene, f, s);
    const bool hybrid = variant.fromGBuffer;
    const bool megakernel = !f.active(Effect::Wavefront);
    const render::PathTracePass* path = nullptr;
    const render::WavefrontPass* wavefront = nullptr;
    const render::WavefrontTargets* state = nullptr;
    render::WavefrontPass::Launch launch{0, 1};
    if (megakernel) {
        PENUMBRA_ASSIGN(path, passes->get<render::PathTracePass>(variant));
    } else {
        const render::WavefrontVariant wv = wavefrontVariant(scene, variant);
        PENUMBRA_ASSIGN(wavefront, passes->get<render::WavefrontPass>(wv));
        const uint32_t slots = render::WavefrontPass::shadowSlots(wv, scene.gpu().lightCount);
        const uint32_t keys = uint32_t(wv.keys.size());
        launch = render::WavefrontPass::launchFor(*ctx, wv, uint64_t(s.width) * s.height, s.spp, slots);
        PENUMBRA_ASSIGN(state, t.wavefrontTargets(*device, launch.capacity, slots, keys));
        kernelStats = [wavefront, state] { return wavefront->stats(*state); };
    }
    const render::GBufferPass* gbuffer = nullptr;
    if (hybrid) PENUMBRA_ASSIGN(gbuffer, gbufferPass(frame));
    gpu::PathTraceParams params{};
    params.camera = lens;
    if (f.active(Effect::DepthOfFieldGather)) params.camera.apertureRadius = 0.0f; // the gather blurs a pinhole image
    params.size = {s.width, s.height};
    params.seed = gpu::foldSeed(s.seed);
    params.maxDepth = s.maxDepth;
    params.rouletteDepth = s.rouletteDepth;
    params.envTableSize = scene.lightingTableSize();
    params.emitterCount = scene.gpu().emitterCount;
    params.radianceClamp = s.radianceClamp;
    const render::LightingTable table = scene.lightingTable(variant.envSampling);
    const render::PathAccumulation accum = t.pathAccumulation();
    gpu::RasterParams raster = precompute::rasterParams(camera, s);
    const glm::vec2 pixelToNdc = 2.0f / glm::vec2(float(s.width), float(s.height));
    return submission.samples(first, s.spp, launch.batch, [&](vk::Recorder& rec, uint32_t i, uint32_t n) {
        params.sampleIndex = i;
        if (gbuffer) { // n is 1
            raster.jitterNdc = params.jitterNdc = precompute::jitter(s.seed, i, s) * pixelToNdc;
            gbuffer->record(rec, scene.gpu(), t.gbuffer, raster);
        }
        if (wavefront)
            wavefront->record(rec, scene.gpu(), scene.bvh(), table, t.gbuffer, accum, *state, params, n, i == first);
        else
            path->record(rec, scene.gpu(), scene.bvh(), table, t.gbuffer, accum, params);
    });
}

// The gather (when its effect is on), the metering (automatic or meter exposure), the encode into Penumbra's display
// image or the host's, the copies to the host. `samples`: how many the mean (and the path counters) hold.
Result<uint64_t> Renderer::Impl::resolve(render::FrameSubmission& submission, const Frame& frame, uint32_t samples,
                                         const HostImage* host, const render::FrameReadbacks& readbacks) {
    const auto& [scene, s, camera, f, lens, t] = frame;
    const VkFormat format = host ? host->format : t.display.desc().format;
    const render::EncodeSetup encodeSetup = render::encodeSetup(s, format, samples);
    const render::EncodePass* encode = nullptr;
    PENUMBRA_ASSIGN(encode, passes->get<render::EncodePass>(encodeSetup.variant));
    const bool gather = f.active(Effect::DepthOfFieldGather);
    const render::GBufferPass* gbuffer = nullptr;
    const render::DofGatherPass* dof = nullptr;
    const render::DofTargets* dofTargets = nullptr;
    if (gather) {
        PENUMBRA_ASSIGN(gbuffer, gbufferPass(frame));
        PENUMBRA_ASSIGN(dof, passes->get<render::DofGatherPass>());
        PENUMBRA_ASSIGN(dofTargets, t.gatherTargets(*device));
    }
    const render::ExposurePass* exposure = nullptr;
    if (render::metersExposure(s)) PENUMBRA_ASSIGN(exposure, passes->get<render::ExposurePass>());
    const gpu::DofParams dofParams{
        lens, {s.width, s.height}, 0, float(s.height) / (2.0f * lens.focusDistance * lens.tanHalfFovY)};
    vk::SyncState hostState; // how the host left its image: its wait orders the earlier use
    if (host) hostState = vk::SyncState::after(host->oldLayout, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
    const render::EncodeTarget target =
        host ? render::EncodeTarget::host(host->image, host->view, {s.width, s.height}, hostState)
             : render::EncodeTarget::of(t.display);
    std::vector<HostSemaphore> signals = host ? host->signal : std::vector<HostSemaphore>{};
    for (HostSemaphore& h : signals)
        h.stages |= host->nextStages; // the transition into newLayout happens before the signal
    return submission.finish(
        [&](vk::Recorder& rec) {
            const vk::Buffer* radiance = &t.mean;
            const vk::BufferView* radianceTexels = &t.meanTexels;
            if (gather) {
                // The pinhole's own G-buffer at the pixel centres (the samples' were jittered, or
                // were never made), then the gather from the mean.
                gbuffer->record(rec, scene.gpu(), t.gbuffer, precompute::rasterParams(camera, s));
                dof->record(rec, t.mean, t.gbuffer, *dofTargets, dofParams);
                radiance = &dofTargets->image;
                radianceTexels = &dofTargets->imageTexels;
            }
            if (exposure) exposure->record(rec, *radiance, t.exposure); // before encode reads it
            encode->record(rec, *radiance, *radianceTexels, t.pathCounters, t.exposure.result, target, encodeSetup.params);
            if (host)
                rec.require(vk::Use::external(host->image, VK_IMAGE_ASPECT_COLOR_BIT, hostState,
                                              {host->nextStages, host->nextAccess, host->newLayout}));
            render::recordReadbacks(rec, t, readbacks, *radiance, s, host != nullptr);
        },
        host ? std::span<const HostSemaphore>(host->wait) : std::span<const HostSemaphore>{}, signals);
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

Result<Renderer> Renderer::create(const RendererCreateInfo& info) {
    vk::ContextOptions options;
    options.validation = info.validation || vk::validationRequestedByEnvironment();
    options.deviceOverride = info.device;
    if (options.deviceOverride.empty())
        if (const char* env = std::getenv("PENUMBRA_DEVICE")) options.deviceOverride = env;
    auto ctx = vk::Context::create(options);
    PENUMBRA_TRY(ctx);
    auto renderer = Impl::onContext(std::move(*ctx));
    if (!renderer) return Error{renderer.error().kind, "setting up the renderer: " + renderer.error().message};
    return renderer;
}

Result<Renderer> Renderer::createOnHostDevice(const HostDevice& host) {
    auto ctx = vk::Context::adopt(host);
    PENUMBRA_TRY(ctx);
    auto renderer = Impl::onContext(std::move(*ctx));
    if (!renderer) return Error{renderer.error().kind, "setting up the renderer: " + renderer.error().message};
    return renderer;
}

Result<Renderer> Renderer::Impl::onContext(std::unique_ptr<vk::Context> ctx) {
    auto impl = std::make_unique<Impl>();
    impl->ctx = std::move(ctx);
    impl->alloc = std::make_unique<vk::MemoryAllocator>(impl->ctx->physicalDevice(), impl->ctx->device());
    PENUMBRA_ASSIGN(impl->submitter, vk::Submitter::create(*impl->ctx));
    impl->device.emplace(render::RenderDevice{*impl->ctx, *impl->alloc, impl->submitter});
    PENUMBRA_ASSIGN(impl->textureLayout, render::TextureSetLayout::create(*impl->ctx));
    impl->passes.emplace(render::PassContext{*impl->ctx, impl->textureLayout.handle()});
    PENUMBRA_ASSIGN(impl->standIns, render::StandIns::create(*impl->device));
    for (FrameSlot& slot : impl->frameSlots)
        for (vk::TimestampQueries& timer : slot.timers)
            PENUMBRA_ASSIGN(timer,
                            vk::TimestampQueries::create(*impl->ctx, render::FrameSubmission::kTimestampsPerPool));
    impl->report = reportOf(impl->ctx->deviceIndex(), impl->ctx->deviceInfo());
    return Renderer(std::move(impl));
}

Result<std::vector<DeviceReport>> Renderer::listDevices() {
    auto cs = vk::Context::listDevices();
    PENUMBRA_TRY(cs);
    std::vector<DeviceReport> out;
    for (uint32_t i = 0; i < cs->size(); ++i)
        out.push_back(reportOf(i, (*cs)[i]));
    return out;
}

// A failure of the device (not of the input) says what was being done, and whether the
// Renderer can go on: after a lost device it cannot, and every later call says so at once.
Error Renderer::Impl::during(const std::string& what, Error e) const {
    if (e.kind != ErrorKind::RenderFailure) return e;
    e.message = what + ": " + e.message;
    if (ctx->lost()) e.message += "; the device is lost: this Renderer cannot be used any more (create a new one)";
    return e;
}

Result<void> Renderer::Impl::usable() const {
    if (ctx->lost())
        return renderFailure("the device " + report.name +
                             " was lost in an earlier call: this Renderer cannot be used any more (create a new one)");
    return {};
}

Result<RenderOutput> Renderer::render(const Scene& scene, const RenderSettings& settings,
                                      const ProgressCallback& progress) {
    PENUMBRA_TRY(m_impl->usable());
    PENUMBRA_TRY(m_impl->check(settings, scene.cameras.size())); // before the upload
    auto prepared = m_impl->prepare(scene);
    if (!prepared) return m_impl->during("preparing the scene", prepared.error());
    auto ticket = m_impl->submit(*prepared, settings, nullptr, progress);
    if (!ticket) return m_impl->during(frameName(settings), ticket.error());
    auto out = m_impl->wait(*ticket);
    if (out) out->timings.uploadMs += prepared->prepareMs;
    prepared->waitForFrames(); // a failed wait may leave work in flight
    return out;
}

Result<PreparedScene> Renderer::prepare(const Scene& scene) {
    PENUMBRA_TRY(m_impl->usable());
    auto p = m_impl->prepare(scene);
    if (!p) return m_impl->during("preparing the scene", p.error());
    return PreparedScene(std::make_unique<PreparedScene::Impl>(std::move(*p)));
}

Result<RenderOutput> Renderer::render(const PreparedScene& scene, const RenderSettings& settings,
                                      const ProgressCallback& progress) {
    auto ticket = submit(scene, settings, progress);
    PENUMBRA_TRY(ticket);
    return wait(*ticket);
}

Result<RenderOutput> Renderer::render(const PreparedScene& scene, const RenderSettings& settings,
                                      const HostImage& target, const ProgressCallback& progress) {
    auto ticket = submit(scene, settings, target, progress);
    PENUMBRA_TRY(ticket);
    return wait(*ticket);
}

Result<FrameTicket> Renderer::submit(const PreparedScene& scene, const RenderSettings& settings,
                                     const ProgressCallback& progress) {
    PENUMBRA_TRY(m_impl->usable());
    auto ticket = m_impl->submit(*scene.m_impl, settings, nullptr, progress);
    if (!ticket) return m_impl->during(frameName(settings), ticket.error());
    return ticket;
}

Result<FrameTicket> Renderer::submit(const PreparedScene& scene, const RenderSettings& settings,
                                     const HostImage& target, const ProgressCallback& progress) {
    PENUMBRA_TRY(m_impl->usable());
    auto ticket = m_impl->submit(*scene.m_impl, settings, &target, progress);
    if (!ticket) return m_impl->during(frameName(settings) + " into the host's image", ticket.error());
    return ticket;
}

Result<RenderOutput> Renderer::wait(const FrameTicket& frame) {
    return m_impl->wait(frame);
}

bool Renderer::ready(const FrameTicket& frame) const {
    const FrameSlot* slot = m_impl->findSlot(frame);
    return !slot || m_impl->submitter.completedValue() >= slot->timeline || m_impl->ctx->lost();
}

uint32_t Renderer::framesInFlight() const {
    return m_impl->inFlight();
}

HostSemaphore frameCompletion(const Renderer& renderer, const FrameTicket& frame) {
    if (frame.renderer != renderer.m_impl->id || frame.frame == 0) return {VK_NULL_HANDLE, 0, VK_PIPELINE_STAGE_2_NONE};
    return {renderer.m_impl->submitter.timeline(), frame.timeline, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT};
}

const DeviceReport& Renderer::device() const {
    return m_impl->report;
}
bool Renderer::validationEnabled() const {
    return m_impl->ctx->validationEnabled();
}
size_t Renderer::validationMessageCount() const {
    return m_impl->ctx->validationLog().count();
}
std::vector<std::string> Renderer::validationMessages() const {
    return m_impl->ctx->validationLog().messages();
}

} // namespace penumbra
