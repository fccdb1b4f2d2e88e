// Renderer: owns a Vulkan device (chosen automatically, or by name/index) and renders a
// Scene with RenderSettings into CPU images. Errors come back as values.
//
//   auto r = penumbra::Renderer::create({});
//   auto out = r->render(penumbra::makeDemoScene(), settings);
//   // out->display: 8-bit display-encoded; out->mean: linear radiance; out->variance
//
// A host that owns its Vulkan device lends it instead (Renderer::createOnHostDevice) and
// has frames written into its own images: penumbra/vulkan_host.h.
//
// A host that keeps two frames in flight submits and waits separately (Renderer::submit):
//
//   auto a = r->submit(prepared, settings);   // returns once the frame is on the device
//   ...                                       // the host's own work for the next frame
//   auto b = r->submit(prepared, next);       // recorded while the device runs `a`
//   auto outA = r->wait(*a);                  // what render() would have returned for `a`
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "penumbra/error.h"
#include "penumbra/features.h"
#include "penumbra/image.h"
#include "penumbra/scene.h"
#include "penumbra/settings.h"
#include "penumbra/timings.h"

namespace penumbra {

struct HostDevice; // penumbra/vulkan_host.h
struct HostImage;
struct HostSemaphore;

struct RendererCreateInfo {
    // Enable VK_LAYER_KHRONOS_validation with synchronization validation. Also enabled by
    // the environment variable PENUMBRA_VALIDATION=1.
    bool validation = false;
    // Device index or case-insensitive name substring. Empty: PENUMBRA_DEVICE if set,
    // otherwise the first discrete, then integrated, then CPU device that qualifies.
    std::string device;
};

// A Vulkan device as Penumbra sees it (Renderer::listDevices, Renderer::device).
struct DeviceReport {
    uint32_t index = 0;
    std::string name;
    std::string kind;   // discrete, integrated, virtual, cpu, other
    std::string driver; // driver name and version string, e.g. "llvmpipe Mesa 22.3.6 (LLVM 15.0.6)"
    std::string apiVersion;
    std::vector<std::string> rejections; // why Penumbra cannot use it; empty when usable
};

// The G-buffer of the last sample (RenderSettings::readBackGBuffer): its channels' 32-bit
// words per pixel, as shaders/shared/gbuffer.h lays them out.
struct GBufferOutput {
    ImageU32 hit;      // triangle id (0xFFFFFFFF: nothing hit), barycentrics b1, b2, geometric normal
    ImageU32 surface;  // distance from the eye, shading normal, material id
    ImageU32 albedo;   // base colour, metallic (float bits)
    ImageU32 emission; // emitted radiance, roughness (float bits)
};

// What one kernel of the wavefront path tracer did over a render call: the dispatches that
// ran, the paths they worked on and the lanes they launched (workgroups x their size). Its
// occupancy, items over lanes, says how full its lanes were.
struct KernelStats {
    std::string name; // start, extend, escape, shade, shadow, finish
    std::string key;  // shade kernels: what their materials have (emissive, normal map, ...)
    uint64_t dispatches = 0, items = 0, lanes = 0;
    double occupancy() const { return lanes ? double(items) / double(lanes) : 0.0; }
};

// What path tracing cost, summed over the samples in the mean (zero in raster quality).
struct PathStats {
    uint64_t paths = 0;               // pixels x samples
    uint64_t rays = 0;                // traced: camera, continuation and shadow rays
    uint64_t nodeVisits = 0;          // BVH nodes read
    uint64_t interactions = 0;        // surface interactions; over `paths`, the mean path length
    uint64_t rejected = 0;            // samples with a non-finite radiance, dropped (0 in a healthy render)
    std::vector<KernelStats> kernels; // this render call's, in the order they run
};

// The exposure a frame was encoded with (RenderSettings::exposureMode).
struct ExposureReport {
    float ev = 0.0f;         // applied before tone mapping: the settings' (manual, meter) or the metered EV
                             // (auto); 0 for data views, which are shown as they are
    bool metered = false;    // auto and meter (not data views): the radiance was metered
    float meteredEv = 0.0f;  // log2(0.18 / logAverage), clamped to [-16, 16]; 0 with no finite pixel
    float logAverage = 0.0f; // the log-average luminance, exp(mean(ln(1e-4 + Y)))
    uint32_t pixels = 0;     // the finite pixels metered (non-finite ones are left out)
};

// What one render call gives back.
struct RenderOutput {
    Image8 display; // display-encoded per RenderSettings::encoding, alpha 255
    // Both empty unless RenderSettings::readBackRadiance.
    ImageF mean;      // linear radiance, the per-pixel mean over all samples (before exposure)
    ImageF variance;  // per-pixel sample variance of one sample (zero when spp == 1)
    uint32_t spp = 0; // samples per pixel in the mean: this frame's and those accumulated before
    FrameTimings timings;
    GBufferOutput gbuffer; // empty unless RenderSettings::readBackGBuffer
    PathStats paths;
    FeatureSet features;        // the effects this frame simulated, and why (penumbra/features.h)
    float focusDistance = 0.0f; // metres: the thin lens's (RenderSettings::focusAt resolved)
    ExposureReport exposure;
};

// How far a render call has got: the samples of this call the device has finished, of all it
// takes (RenderSettings::spp), and the wall-clock time since the call began.
struct RenderProgress {
    uint32_t samplesDone = 0;
    uint32_t samplesTotal = 0;
    double elapsedMs = 0.0;
};

// Called on the rendering thread as a render call's command buffers finish (about every 32
// samples, and at least once, when all samples are done; the resolve and read-back follow).
// Return false to cancel: the call stops recording, waits for what it submitted, and returns
// an ErrorKind::Cancelled error; nothing is read back, progressive accumulation starts again
// at the next call, and the renderer stays usable.
using ProgressCallback = std::function<bool(const RenderProgress&)>;

class Renderer;

// A frame submitted with Renderer::submit, to wait for with Renderer::wait (once) or to
// poll with Renderer::ready. A plain value: copying it names the same frame.
struct FrameTicket {
    uint64_t frame = 0;    // 1, 2, ... in submission order per Renderer; 0: no frame
    uint64_t timeline = 0; // the value of the Renderer's timeline semaphore that the frame's last
                           // command buffer signals (a host's device waits on it:
                           // penumbra::frameCompletion in penumbra/vulkan_host.h)
    uint64_t renderer = 0; // which Renderer submitted it (unique in the process)
};

// A scene uploaded to a renderer's device once, to be rendered many times: the frames of an
// interactive viewer, a benchmark's repeats. It keeps what rendering needs of the Scene (its
// cameras and environment, the lighting cubes made from it), so the Scene may change or go
// away afterwards; it must not outlive the Renderer that prepared it. Destroying it (or moving
// another into it) while frames of it are in flight waits until the device has finished them;
// their tickets stay valid and wait() still returns their output.
class PreparedScene {
public:
    PreparedScene(PreparedScene&&) noexcept;
    PreparedScene& operator=(PreparedScene&&) noexcept;
    ~PreparedScene();

    double prepareMs() const; // CPU: upload and environment lighting, including the waits

    struct Impl;

private:
    friend class Renderer;
    explicit PreparedScene(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

// Renders Scenes with RenderSettings on one device, its own or a host's. Move-only; not
// thread-safe: one thread at a time calls it (every call below, submit, wait and ready too).
//
// Frames in flight (submit, then wait):
// - At most kMaxFramesInFlight (2) frames are in flight: submitted and not yet waited for.
//   Another submit, or a render(), is then refused with a BadInput error before any work (a
//   HostImage's semaphores untouched); wait for one first.
// - The device runs frames in submission order. A frame that accumulates goes on from the
//   frame submitted before it, finished or not: submit(1 spp), submit(2 spp), submit(3 spp)
//   give the bits render() gives for 1, 2 and 3, and the last one those of one frame of 6.
//   Frames may be waited for in any order.
// - While a frame is in flight the caller may change or destroy everything it passed to
//   submit (the RenderSettings and its camera, the ProgressCallback, the HostImage struct),
//   render and submit other frames, and destroy the PreparedScene (its destructor waits for
//   the device). A HostImage's Vulkan objects (image, view, semaphores) must live, and the
//   host must leave the image alone, until the frame's signal semaphores are signalled.
// - A frame whose settings need new targets or scene data (another size, environment
//   intensity or rotation, BVH quality, skybox size) first waits for the device to finish the
//   frames in flight that use the old ones, as does a frame after one with wavefront kernel
//   statistics (which live in shared state); such a submit returns later, nothing else changes.
// - A progress callback hears of samples as they finish, so submit with one returns once the
//   frame's samples are done on the device (only the resolve is then still in flight).
// - Destroying the Renderer waits for every frame in flight; their outputs are dropped.
class Renderer {
public:
    static constexpr uint32_t kMaxFramesInFlight = 2;

    // Penumbra creates and owns its instance and device.
    static Result<Renderer> create(const RendererCreateInfo& info);
    // On the host's device (penumbra/vulkan_host.h): an Unsupported error names every
    // requirement the device lacks or was not created with.
    static Result<Renderer> createOnHostDevice(const HostDevice& host);
    static Result<std::vector<DeviceReport>> listDevices();

    Renderer(Renderer&&) noexcept;
    Renderer& operator=(Renderer&&) noexcept;
    ~Renderer();

    // Upload and render once (timings.uploadMs covers the preparation). `progress`, when
    // given, hears how far the samples have got and may cancel (ProgressCallback).
    Result<RenderOutput> render(const Scene& scene, const RenderSettings& settings,
                                const ProgressCallback& progress = {});
    // Upload once, render many times: frames after the first at the same size reuse their
    // targets too.
    Result<PreparedScene> prepare(const Scene& scene);
    Result<RenderOutput> render(const PreparedScene& scene, const RenderSettings& settings,
                                const ProgressCallback& progress = {});
    // The same frame written into the host's image (penumbra/vulkan_host.h) instead of
    // RenderOutput::display; mean and variance are still copied when readBackRadiance.
    Result<RenderOutput> render(const PreparedScene& scene, const RenderSettings& settings, const HostImage& target,
                                const ProgressCallback& progress = {});

    // render(scene, settings[, target]) is submit, then wait: submit checks the input (the same
    // errors), records the frame and submits it, and returns without waiting for the device.
    Result<FrameTicket> submit(const PreparedScene& scene, const RenderSettings& settings,
                               const ProgressCallback& progress = {});
    Result<FrameTicket> submit(const PreparedScene& scene, const RenderSettings& settings, const HostImage& target,
                               const ProgressCallback& progress = {});
    // Waits until the device has finished the frame, then reads it back: the output render()
    // would have given. Each ticket is waited for once; a ticket waited for before, never
    // submitted or of another Renderer gives a BadInput error (nothing else changes). A device
    // failure gives the RenderFailure render() would have, and ends the frame.
    Result<RenderOutput> wait(const FrameTicket& frame);
    // True when wait(frame) returns without blocking: the device has finished the frame, or the
    // ticket is not one in flight (wait says why), or the device is lost.
    bool ready(const FrameTicket& frame) const;
    uint32_t framesInFlight() const; // submitted and not waited for

    const DeviceReport& device() const;
    bool validationEnabled() const; // false on a lent device: its messages are the host's
    // Validation messages (warnings and errors) seen since creation.
    size_t validationMessageCount() const;
    std::vector<std::string> validationMessages() const;

    struct Impl;

private:
    friend HostSemaphore frameCompletion(const Renderer& renderer, const FrameTicket& frame);
    explicit Renderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

} // namespace penumbra
