// RenderSettings: everything that says how to render, independent of what is rendered.
// Filled by the CLI, the viewer or a host application; validated by Renderer::render.
// Each settings enum's values and names are one table (namedValues): the command line, its
// messages and the viewer's panel all read it, so a new value is one row there.
#pragma once

#include <cstdint>
#include <optional>

#include <glm/glm.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "penumbra/camera.h"

namespace penumbra {

// One value of a settings enum with its name (as the command line, the viewer and stats spell it).
template <typename E> struct NamedValue {
    E value;
    std::string_view name;
};

// Every value of settings enum E with its name, value i at index i. Specialised for each
// settings enum after the last of them; any other type does not compile.
template <typename E> std::span<const NamedValue<E>> namedValues() = delete;

// How linear radiance becomes display values (docs/techniques.md, section 1).
enum class OutputEncoding {
    SrgbFramebuffer, // write linear values to an _SRGB attachment: the hardware applies the exact sRGB curve
    SrgbExact,       // UNORM attachment, the exact piecewise sRGB curve applied in the shader
    Pow22,           // UNORM attachment, the lecture's pure power law rgb = L^(1/2.2)
    Linear,          // no encoding (for devices with gamma 1, or data inspection)
};

std::string_view toString(OutputEncoding e);
std::optional<OutputEncoding> parseOutputEncoding(std::string_view s);

// Tone mapping of exposed linear radiance, before the output encoding (shared/tonemap.h).
// PNG output shows it; EXR output is the linear radiance before exposure and tone mapping.
enum class Tonemap {
    None,       // clamp to [0, 1]
    Reinhard,   // x / (1 + x)
    Aces,       // Narkowicz's fit of the ACES filmic curve
    PbrNeutral, // Khronos PBR Neutral: base colours kept, highlights compressed and desaturated
    Agx,        // AgX's base look (as Blender 4.0 and Filament): a log2 sigmoid in its own primaries
};

std::string_view toString(Tonemap t);
std::optional<Tonemap> parseTonemap(std::string_view s);

// How a frame's exposure is chosen (shared/exposure.h; docs/techniques.md, section 1.4).
enum class ExposureMode {
    Manual, // RenderSettings::exposure, as given
    // The frame's own: its linear radiance metered on the device, the log-average luminance
    // Lavg = exp(mean(ln(1e-4 + Y))) over the finite pixels mapped to middle grey,
    // EV = log2(0.18 / Lavg), clamped to [-16, 16] (RenderOutput::exposure says what it chose).
    Auto,
    // RenderSettings::exposure as given, and the frame metered as Auto would: for a host that
    // adapts its exposure over frames itself (the viewer smooths toward the metered EV).
    Meter,
};

std::string_view toString(ExposureMode m);
std::optional<ExposureMode> parseExposureMode(std::string_view s);

// The microfacet model every material's specular lobe uses (shared/brdf.h; docs/techniques.md, section 5).
enum class BrdfModel {
    Ggx,           // GGX D, Smith G, Schlick F: glTF's model (alpha = roughness^2)
    BlinnPhong,    // the lecture's Blinn-Phong D, Cook-Torrance G, Schlick F, peak matched to GGX
    Beckmann,      // Beckmann D, Smith G for Beckmann, Schlick F
    GgxCorrelated, // GGX D, the height-correlated Smith G (less darkening when rough), Schlick F
    // The other pairings of a D with a G, to compare the terms one at a time:
    GgxCookTorrance,      // GGX D, the lecture's Cook-Torrance V-cavity G
    BeckmannCookTorrance, // Beckmann D, Cook-Torrance G
    BeckmannCorrelated,   // Beckmann D, height-correlated Smith G
};

std::string_view toString(BrdfModel m);
std::optional<BrdfModel> parseBrdfModel(std::string_view s);

// What becomes of a shading normal (interpolated or normal-mapped) that would let the view
// direction's reflection fall below the geometric surface (docs/techniques.md, section 4).
enum class NormalStrategy {
    None,   // nothing: such pixels may go dark or leak light
    Flip,   // a shading normal facing away from the viewer is mirrored to face it
    Keller, // bent so the reflected view direction stays just above the surface (Keller et al. 2017)
    Switch, // where the mapped normal fails (the view or its reflection below), Lambert about the geometric normal
    // Microfacet-based normal mapping (Schuessler et al. 2017): the mapped normal and a tangent
    // facet as one microsurface, energy-conserving, in path tracing; raster shades the bend.
    Microfacet,
};

std::string_view toString(NormalStrategy n);
std::optional<NormalStrategy> parseNormalStrategy(std::string_view s);

// How much of the light transport is simulated.
enum class Quality {
    Raster,    // the G-buffer shaded by punctual lights and the prefiltered environment, no shadows:
               // fast and approximate
    Hybrid,    // path tracing from the raster G-buffer's first hits (with an aperture: as Reference)
    Reference, // path tracing from the camera through the BVH (thin lens, shadows, indirect light)
};

std::string_view toString(Quality q);
std::optional<Quality> parseQuality(std::string_view s);

// How the path tracer finds the environment (punctual lights are always sampled: no
// direction from a material can hit them).
enum class LightSampling {
    Mis,  // light samples and material samples, weighted by the power heuristic
    Brdf, // material samples only
    Nee,  // light samples only (next event estimation)
};

std::string_view toString(LightSampling l);
std::optional<LightSampling> parseLightSampling(std::string_view s);

// How light samples choose environment directions (both unbiased: the radiance is always the
// environment's own in the chosen direction; they differ in how well the choice follows it).
enum class EnvironmentSampling {
    Auto,    // uniform for a uniform environment (its exact distribution: no table), else table
    Uniform, // directions uniform on the sphere, pdf 1 / (4 pi): no table at all
    Table,   // texels by luminance x sin(theta) through an alias table (shared/env_sampling.h)
    Sphere,  // the triangles of a tessellated sphere by their luminance integral, then a point
             // uniform in the triangle (shared/env_sphere.h)
};

std::string_view toString(EnvironmentSampling e);
std::optional<EnvironmentSampling> parseEnvironmentSampling(std::string_view s);

// Where the path tracer's random numbers come from (shaders/shared/random.h), and the
// sub-pixel positions of the G-buffer's samples (raster and hybrid quality).
enum class SampleSequence {
    Independent, // a hash of (seed, pixel, sample, dimension): every sample independent
    Sobol,       // the default: Owen-scrambled Sobol in groups of four dimensions (Burley 2020): stratified
                 // at every power-of-two sample count, so the error falls faster
};

std::string_view toString(SampleSequence s);
std::optional<SampleSequence> parseSampleSequence(std::string_view s);

// How the path tracer runs on the device (docs/techniques.md, "Path tracer kernels"): the
// same paths, the same numbers to the bit, either way.
enum class PathKernel {
    Auto,       // the default: the wavefront on a GPU; on a CPU device the wavefront for a render of
                // kWavefrontPathsOnCpu paths or more (pixels x spp), for an accumulating host (the
                // viewer) and, once the renderer holds its pipelines for the scene, for a render of
                // kWavefrontBuiltPathsOnCpu paths or more; else the megakernel (FeatureSet says
                // which and why)
    Megakernel, // one shader follows each path through all its bounces
    Wavefront,  // a kernel per stage (start, extend, escape, shade per material key, shadow,
                // finish) with queues between them, so each runs only the paths with its work
};

// On a CPU device (lavapipe) the wavefront's path pass is faster (1.07-1.5x, docs/techniques.md
// 6.0), but it compiles 5 + shade-key pipelines where the megakernel compiles one (0.2-0.3 s
// more with Mesa's shader cache warm, 0.7-1.0 s cold): it pays from about this many paths.
inline constexpr uint64_t kWavefrontPathsOnCpu = uint64_t(1) << 21;
// Once a renderer holds the wavefront's pipelines for a scene (an earlier frame built them), its
// path pass is the faster from about this many paths on a CPU device; below, its dispatches per
// bounce (about 1 ms a render on lavapipe) cost more than it saves (docs/techniques.md 6.0).
inline constexpr uint64_t kWavefrontBuiltPathsOnCpu = uint64_t(1) << 13;

std::string_view toString(PathKernel k);
std::optional<PathKernel> parsePathKernel(std::string_view s);

// How an open aperture's depth of field is made.
enum class DepthOfField {
    ThinLens, // camera rays from points on the lens (path tracing; raster quality has none)
    Gather,   // a post-process on the pinhole image: each pixel gathers the neighbours whose
              // circle of confusion (from G-buffer depth) covers it
};

std::string_view toString(DepthOfField d);
std::optional<DepthOfField> parseDepthOfField(std::string_view s);

// How the BVH that path tracing walks is built (engine/src/accel/bvh.h).
enum class BvhQuality {
    Sah,  // binned SAH, 32 bins, leaves of at most 4 triangles: the fastest to trace
    Fast, // binned SAH with 4 bins and leaves of up to 7 triangles: quicker to build, slower to trace
};

std::string_view toString(BvhQuality b);
std::optional<BvhQuality> parseBvhQuality(std::string_view s);

// What the image shows: the shaded scene, or one G-buffer channel to look at
// (shaders/shared/gbuffer.h). Data views (all but base-color, specular and emission) are
// written as they are: no exposure, tone mapping or output encoding.
enum class DebugView {
    None,
    Depth,           // distance d from the eye as d / (d + distance to the camera's target)
    ShadingNormal,   // n / 2 + 1/2, after normal mapping and the normal strategy
    GeometricNormal, // n / 2 + 1/2, the triangle's, on the viewer's side
    BaseColor,       // linear base colour after textures, encoded like the image
    Metallic,
    Roughness,
    Specular,     // KHR_materials_specular colour x factor, encoded like the image
    Emission,     // emitted radiance, encoded like the image
    MaterialId,   // a colour per material
    TriangleId,   // a colour per triangle
    Barycentrics, // (1 - b1 - b2, b1, b2) of the hit triangle
    // Path tracing (hybrid or reference quality): the mean number of surface interactions per
    // path, 0 (black) through blue, cyan and yellow to red at max depth: where the light's
    // paths are long, and where roulette or the depth limit ends them.
    PathLength,
};

std::string_view toString(DebugView v);
std::optional<DebugView> parseDebugView(std::string_view s);
// Whether a view shows data as it is (no exposure, tone mapping or encoding).
bool isDataView(DebugView v);

// Whether quality `q` shows debug view `v`: path-length counts the path tracer's interactions
// (hybrid or reference); the G-buffer channel views are drawn by the raster G-buffer's shading
// (raster: path tracing writes its radiance instead); none, the shaded image, shows at every quality.
bool showsDebugView(Quality q, DebugView v);
// The quality to render debug view `v` at in place of `q`: `q` where it shows `v`, else the
// first quality that does (hybrid for path-length, raster for the G-buffer channels).
Quality qualityForDebugView(DebugView v, Quality q);
// Why quality `q` cannot show debug view `v`, one line naming both; empty where it can.
std::string explainDebugViewQuality(DebugView v, Quality q);

// The settings enums' tables (engine/src/settings/settings.cpp), one per enum.
template <> std::span<const NamedValue<OutputEncoding>> namedValues<OutputEncoding>();
template <> std::span<const NamedValue<Tonemap>> namedValues<Tonemap>();
template <> std::span<const NamedValue<ExposureMode>> namedValues<ExposureMode>();
template <> std::span<const NamedValue<BrdfModel>> namedValues<BrdfModel>();
template <> std::span<const NamedValue<NormalStrategy>> namedValues<NormalStrategy>();
template <> std::span<const NamedValue<Quality>> namedValues<Quality>();
template <> std::span<const NamedValue<LightSampling>> namedValues<LightSampling>();
template <> std::span<const NamedValue<EnvironmentSampling>> namedValues<EnvironmentSampling>();
template <> std::span<const NamedValue<SampleSequence>> namedValues<SampleSequence>();
template <> std::span<const NamedValue<PathKernel>> namedValues<PathKernel>();
template <> std::span<const NamedValue<DepthOfField>> namedValues<DepthOfField>();
template <> std::span<const NamedValue<BvhQuality>> namedValues<BvhQuality>();
template <> std::span<const NamedValue<DebugView>> namedValues<DebugView>();

// A type with a namedValues table: one of the enums above.
template <typename E>
concept SettingsEnum = requires {
    namedValues<E>();
};

// The value of E named `s`, if any.
template <SettingsEnum E> std::optional<E> parseEnum(std::string_view s) {
    for (const NamedValue<E>& n : namedValues<E>())
        if (n.name == s) return n.value;
    return std::nullopt;
}

// Words as an English list for messages: "a", "a or b", "a, b or c" (`last` joins the last two).
std::string englishList(std::span<const std::string_view> words, std::string_view last = "or");

// The names of E's values as an English list, in the table's order: "raster, hybrid or reference".
template <SettingsEnum E> std::string nameList(std::string_view last = "or") {
    std::vector<std::string_view> names;
    for (const NamedValue<E>& n : namedValues<E>())
        names.push_back(n.name);
    return englishList(names, last);
}

struct RenderSettings {
    uint32_t width = 512;
    uint32_t height = 512;
    // Samples per pixel. 1 samples each pixel centre (a plain raster image); N > 1 averages N
    // uniformly jittered positions in the pixel: an unbiased box-filtered estimate whose
    // per-pixel variance is also returned.
    uint32_t spp = 1;
    uint64_t seed = 0;   // fixes every random choice: same seed, same driver, same bits
    uint32_t camera = 0; // index into Scene::cameras
    // A camera for this frame in place of Scene::cameras[camera]: an interactive viewer's
    // orbit or fly camera. Moving it starts progressive accumulation again.
    std::optional<Camera> view;
    OutputEncoding encoding = OutputEncoding::SrgbFramebuffer;
    float exposure = 0.0f; // EV: linear radiance is scaled by 2^exposure before encoding (manual, meter)
    // Manual (the default) applies `exposure`; Auto meters each frame and applies its own EV
    // (`--exposure auto`); Meter applies `exposure` and meters too. Neither this, `exposure`
    // nor `tonemap` changes a sample, so changing them keeps progressive accumulation going.
    ExposureMode exposureMode = ExposureMode::Manual;
    Tonemap tonemap = Tonemap::None;
    BrdfModel brdf = BrdfModel::Ggx;
    NormalStrategy normalStrategy = NormalStrategy::Keller;
    // Multiple-scattering compensation: rough lobes keep the energy that single scattering
    // among their facets loses (a white GGX metal at roughness 1 reflects 38% of what arrives
    // on average without it, 100% with it), the lobe scaled by 1 + F0 (1 / E - 1) from the
    // directional-albedo table. Off by default: glTF's BRDF is the single-scattering one.
    bool energyCompensation = false;
    // Face size of the environment cube (the skybox, later the prefiltered lighting): a power
    // of two in 16..4096, or 0 for about one texel per pixel at the camera's field of view.
    uint32_t environmentCubeSize = 0;
    Quality quality = Quality::Raster;
    // Path tracing: surface interactions per path at most, and the first at which Russian
    // roulette may end a path (survivors are divided by their survival probability).
    uint32_t maxDepth = 5;
    uint32_t rouletteDepth = 3;
    LightSampling sampling = LightSampling::Mis;
    SampleSequence sampleSequence = SampleSequence::Sobol;
    PathKernel pathKernel = PathKernel::Auto;
    // Path tracing: scale each path's radiance down to at most this largest component, which
    // tames fireflies at the price of bias (energy is lost). 0: off, the default.
    float radianceClamp = 0.0f;
    EnvironmentSampling environmentSampling = EnvironmentSampling::Auto;
    // The environment's intensity and its rotation about +y (degrees, counter-clockwise seen
    // from above) in place of the scene's (Environment::intensity, rotationDegrees): a viewer's
    // sliders. A change writes the environment's uniforms again and makes what was made from
    // it (the skybox and lighting cubes, the sampling tables) anew when a frame needs it;
    // nothing else of a PreparedScene is made again, and the accumulation starts again.
    std::optional<float> environmentIntensity;
    std::optional<float> environmentRotation;
    // Thin lens (path tracing), overriding the camera's: the aperture radius in metres (0 is a
    // pinhole), the focus distance along the view axis in metres, and the aperture's shape
    // (0: a disc; n >= 3: a regular n-gon, whose corners the bokeh shows).
    std::optional<float> apertureRadius;
    std::optional<float> focusDistance;
    uint32_t apertureBlades = 0;
    // Focus on the surface under this pixel (x, y from the image's top-left, pixels): the focus
    // distance becomes the axial depth of what the pinhole ray through the pixel's centre
    // hits first (an error when it hits nothing). Overrides focusDistance.
    std::optional<glm::uvec2> focusAt;
    // How depth of field is made when the aperture is open: traced through the thin lens
    // (path tracing), or approximated from a pinhole image and its G-buffer depth by a
    // circle-of-confusion gather (any quality: fast, but wrong at occlusion boundaries and
    // always round). With a pinhole both are the pinhole image.
    DepthOfField depthOfField = DepthOfField::ThinLens;
    BvhQuality bvhQuality = BvhQuality::Sah;
    DebugView debugView = DebugView::None;
    // Progressive rendering: fold this frame's samples into the previous frame's running mean
    // when it was made from the same PreparedScene with the same settings (all but spp), so a
    // viewer's frames converge; anything else starts again. The image after frames of n1, n2,
    // ... samples is the one a single frame of n1 + n2 + ... samples gives, to the bit. Every
    // sample is then jittered in its pixel, the first one too.
    bool accumulate = false;
    // Copy the mean radiance and the variance into RenderOutput (false: the display image only,
    // what an interactive frame needs; saves two float images' copies).
    bool readBackRadiance = true;
    // Copy the last sample's G-buffer into RenderOutput::gbuffer (for tests and hosts that
    // continue from it).
    bool readBackGBuffer = false;
    // Effects simulated even where the scene does not call for them (effectBit of each, of
    // those isForceable allows: penumbra/features.h), on the scene's own, neutral input: a
    // test or benchmark of what skipping them saves. The image stays the same.
    uint32_t forcedEffects = 0;

    bool operator==(const RenderSettings&) const = default;

    static constexpr uint32_t kMaxDimension = 16384;
    static constexpr uint32_t kMaxSpp = 1u << 20;
    static constexpr uint32_t kMaxDepth = 1024;
};

// What RenderSettings::environmentCubeSize may be, for messages.
inline constexpr std::string_view kEnvironmentCubeSizeRange = "0 (automatic) or a power of two in 16..4096";
// Whether `size` is a valid RenderSettings::environmentCubeSize (kEnvironmentCubeSizeRange).
bool isValidEnvironmentCubeSize(uint32_t size);
// What RenderSettings::apertureBlades may be, for messages.
inline constexpr std::string_view kApertureBladesRange = "0 (a disc) or 3..64";
// Whether `blades` is a valid RenderSettings::apertureBlades (kApertureBladesRange).
bool isValidApertureBlades(uint32_t blades);

} // namespace penumbra
