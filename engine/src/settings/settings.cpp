// Settings: each enum's values with their names (namedValues hands the tables out; toString and
// the parse functions read them), and the check of a whole RenderSettings before anything is rendered.
#include "settings/settings.h"

#include <cmath>
#include <vector>

#include "penumbra/features.h"
#include "shared/brdf.h"
#include "shared/gbuffer.h"
#include "shared/normal_mapping.h"
#include "shared/tonemap.h"

namespace penumbra {

namespace {

// Each settings enum's values and their names, once, in the enums' order (checked below):
// namedValues hands them out, toString and the parse functions read them.
constexpr NamedValue<OutputEncoding> kEncodings[] = {{OutputEncoding::SrgbFramebuffer, "srgb-framebuffer"},
                                                     {OutputEncoding::SrgbExact, "srgb-exact"},
                                                     {OutputEncoding::Pow22, "pow22"},
                                                     {OutputEncoding::Linear, "linear"}};
constexpr NamedValue<BrdfModel> kBrdfModels[] = {{BrdfModel::Ggx, "ggx"},
                                                 {BrdfModel::BlinnPhong, "blinn-phong"},
                                                 {BrdfModel::Beckmann, "beckmann"},
                                                 {BrdfModel::GgxCorrelated, "ggx-correlated"},
                                                 {BrdfModel::GgxCookTorrance, "ggx-cook-torrance"},
                                                 {BrdfModel::BeckmannCookTorrance, "beckmann-cook-torrance"},
                                                 {BrdfModel::BeckmannCorrelated, "beckmann-correlated"}};
constexpr NamedValue<NormalStrategy> kNormalStrategies[] = {{NormalStrategy::None, "none"},
                                                            {NormalStrategy::Flip, "flip"},
                                                            {NormalStrategy::Keller, "keller"},
                                                            {NormalStrategy::Switch, "switch"},
                                                            {NormalStrategy::Microfacet, "microfacet"}};
constexpr NamedValue<Tonemap> kTonemaps[] = {{Tonemap::None, "none"},
                                             {Tonemap::Reinhard, "reinhard"},
                                             {Tonemap::Aces, "aces"},
                                             {Tonemap::PbrNeutral, "pbr-neutral"},
                                             {Tonemap::Agx, "agx"}};
constexpr NamedValue<ExposureMode> kExposureModes[] = {
    {ExposureMode::Manual, "manual"}, {ExposureMode::Auto, "auto"}, {ExposureMode::Meter, "meter"}};
constexpr NamedValue<Quality> kQualities[] = {
    {Quality::Raster, "raster"}, {Quality::Hybrid, "hybrid"}, {Quality::Reference, "reference"}};
constexpr NamedValue<LightSampling> kLightSamplings[] = {
    {LightSampling::Mis, "mis"}, {LightSampling::Brdf, "brdf"}, {LightSampling::Nee, "nee"}};
constexpr NamedValue<EnvironmentSampling> kEnvironmentSamplings[] = {{EnvironmentSampling::Auto, "auto"},
                                                                     {EnvironmentSampling::Uniform, "uniform"},
                                                                     {EnvironmentSampling::Table, "table"},
                                                                     {EnvironmentSampling::Sphere, "sphere"}};
constexpr NamedValue<DepthOfField> kDepthOfFields[] = {{DepthOfField::ThinLens, "thin-lens"},
                                                       {DepthOfField::Gather, "gather"}};
constexpr NamedValue<SampleSequence> kSampleSequences[] = {{SampleSequence::Independent, "independent"},
                                                           {SampleSequence::Sobol, "sobol"}};
constexpr NamedValue<PathKernel> kPathKernels[] = {
    {PathKernel::Auto, "auto"}, {PathKernel::Megakernel, "megakernel"}, {PathKernel::Wavefront, "wavefront"}};
constexpr NamedValue<BvhQuality> kBvhQualities[] = {{BvhQuality::Sah, "sah"}, {BvhQuality::Fast, "fast"}};
constexpr NamedValue<DebugView> kDebugViews[] = {{DebugView::None, "none"},
                                                 {DebugView::Depth, "depth"},
                                                 {DebugView::ShadingNormal, "shading-normal"},
                                                 {DebugView::GeometricNormal, "geometric-normal"},
                                                 {DebugView::BaseColor, "base-color"},
                                                 {DebugView::Metallic, "metallic"},
                                                 {DebugView::Roughness, "roughness"},
                                                 {DebugView::Specular, "specular"},
                                                 {DebugView::Emission, "emission"},
                                                 {DebugView::MaterialId, "material-id"},
                                                 {DebugView::TriangleId, "triangle-id"},
                                                 {DebugView::Barycentrics, "barycentrics"},
                                                 {DebugView::PathLength, "path-length"}};

// Value i at index i: what lets nameOf index the table, and what namedValues promises.
template <typename E, size_t N> constexpr bool inOrder(const NamedValue<E> (&table)[N]) {
    for (size_t i = 0; i < N; ++i)
        if (table[i].value != E(i)) return false;
    return true;
}
static_assert(inOrder(kEncodings) && inOrder(kBrdfModels) && inOrder(kNormalStrategies) && inOrder(kTonemaps) &&
              inOrder(kExposureModes) && inOrder(kQualities) && inOrder(kLightSamplings) &&
              inOrder(kEnvironmentSamplings) && inOrder(kDepthOfFields) && inOrder(kSampleSequences) &&
              inOrder(kPathKernels) && inOrder(kBvhQualities) && inOrder(kDebugViews));

template <SettingsEnum E> std::string_view nameOf(E v) {
    const std::span<const NamedValue<E>> table = namedValues<E>();
    return size_t(v) < table.size() ? table[size_t(v)].name : "?";
}

} // namespace

std::string englishList(std::span<const std::string_view> words, std::string_view last) {
    std::string list;
    for (size_t i = 0; i < words.size(); ++i) {
        if (i + 1 == words.size() && i > 0)
            list.append(" ").append(last).append(" ");
        else if (i > 0)
            list += ", ";
        list += words[i];
    }
    return list;
}

// Each settings enum's table handed out, and its toString and parse function read from it.
#define PENUMBRA_NAMED_ENUM(E, table, parse)                                                                           \
    template <> std::span<const NamedValue<E>> namedValues<E>() {                                                      \
        return table;                                                                                                  \
    }                                                                                                                  \
    std::string_view toString(E v) {                                                                                   \
        return nameOf(v);                                                                                              \
    }                                                                                                                  \
    std::optional<E> parse(std::string_view s) {                                                                       \
        return parseEnum<E>(s);                                                                                        \
    }
PENUMBRA_NAMED_ENUM(OutputEncoding, kEncodings, parseOutputEncoding)
PENUMBRA_NAMED_ENUM(Tonemap, kTonemaps, parseTonemap)
PENUMBRA_NAMED_ENUM(ExposureMode, kExposureModes, parseExposureMode)
PENUMBRA_NAMED_ENUM(BrdfModel, kBrdfModels, parseBrdfModel)
PENUMBRA_NAMED_ENUM(NormalStrategy, kNormalStrategies, parseNormalStrategy)
PENUMBRA_NAMED_ENUM(Quality, kQualities, parseQuality)
PENUMBRA_NAMED_ENUM(LightSampling, kLightSamplings, parseLightSampling)
PENUMBRA_NAMED_ENUM(EnvironmentSampling, kEnvironmentSamplings, parseEnvironmentSampling)
PENUMBRA_NAMED_ENUM(SampleSequence, kSampleSequences, parseSampleSequence)
PENUMBRA_NAMED_ENUM(PathKernel, kPathKernels, parsePathKernel)
PENUMBRA_NAMED_ENUM(DepthOfField, kDepthOfFields, parseDepthOfField)
PENUMBRA_NAMED_ENUM(BvhQuality, kBvhQualities, parseBvhQuality)
PENUMBRA_NAMED_ENUM(DebugView, kDebugViews, parseDebugView)
#undef PENUMBRA_NAMED_ENUM

bool isDataView(DebugView v) {
    return v != DebugView::None && v != DebugView::BaseColor && v != DebugView::Specular && v != DebugView::Emission;
}

bool showsDebugView(Quality q, DebugView v) {
    if (v == DebugView::None) return true;
    const bool traced = q != Quality::Raster;
    return v == DebugView::PathLength ? traced : !traced;
}

Quality qualityForDebugView(DebugView v, Quality q) {
    if (showsDebugView(q, v)) return q;
    for (const NamedValue<Quality>& n : kQualities)
        if (showsDebugView(n.value, v)) return n.value;
    return q; // every view shows at some quality
}

std::string explainDebugViewQuality(DebugView v, Quality q) {
    if (showsDebugView(q, v)) return "";
    std::vector<std::string_view> shown;
    for (const NamedValue<Quality>& n : kQualities)
        if (showsDebugView(n.value, v)) shown.push_back(n.name);
    const char* const needs = v == DebugView::PathLength ? " needs path tracing" : " shows the raster G-buffer";
    return "debug view " + std::string(toString(v)) + needs + ": quality " + englishList(shown) + ", not " +
           std::string(toString(q));
}

bool isValidEnvironmentCubeSize(uint32_t size) {
    return size == 0 || (size >= 16 && size <= 4096 && (size & (size - 1)) == 0);
}

bool isValidApertureBlades(uint32_t blades) {
    return blades == 0 || (blades >= 3 && blades <= 64);
}

// The enums number their values as the shaders' constants do.
static_assert(uint32_t(NormalStrategy::None) == gpu::kNormalStrategyNone &&
              uint32_t(NormalStrategy::Flip) == gpu::kNormalStrategyFlip &&
              uint32_t(NormalStrategy::Keller) == gpu::kNormalStrategyKeller &&
              uint32_t(NormalStrategy::Switch) == gpu::kNormalStrategySwitch &&
              uint32_t(NormalStrategy::Microfacet) == gpu::kNormalStrategyMicrofacet);
static_assert(uint32_t(BrdfModel::Ggx) == gpu::kBrdfGgx && uint32_t(BrdfModel::BlinnPhong) == gpu::kBrdfBlinnPhong &&
              uint32_t(BrdfModel::Beckmann) == gpu::kBrdfBeckmann &&
              uint32_t(BrdfModel::GgxCorrelated) == gpu::kBrdfGgxCorrelated &&
              uint32_t(BrdfModel::GgxCookTorrance) == gpu::kBrdfGgxCookTorrance &&
              uint32_t(BrdfModel::BeckmannCookTorrance) == gpu::kBrdfBeckmannCookTorrance &&
              uint32_t(BrdfModel::BeckmannCorrelated) == gpu::kBrdfBeckmannCorrelated &&
              std::size(kBrdfModels) == gpu::kBrdfModelCount);
static_assert(uint32_t(Tonemap::None) == gpu::kTonemapNone && uint32_t(Tonemap::Reinhard) == gpu::kTonemapReinhard &&
              uint32_t(Tonemap::Aces) == gpu::kTonemapAces &&
              uint32_t(Tonemap::PbrNeutral) == gpu::kTonemapPbrNeutral && uint32_t(Tonemap::Agx) == gpu::kTonemapAgx &&
              std::size(kTonemaps) == 5);
// The G-buffer views number their values as the deferred pass's kView* constants; PathLength,
// the one view the encode pass makes from the path counters, comes after them.
static_assert(uint32_t(DebugView::None) == gpu::kViewShaded && uint32_t(DebugView::Depth) == gpu::kViewDepth &&
              uint32_t(DebugView::ShadingNormal) == gpu::kViewShadingNormal &&
              uint32_t(DebugView::GeometricNormal) == gpu::kViewGeometricNormal &&
              uint32_t(DebugView::BaseColor) == gpu::kViewBaseColor &&
              uint32_t(DebugView::Metallic) == gpu::kViewMetallic &&
              uint32_t(DebugView::Roughness) == gpu::kViewRoughness &&
              uint32_t(DebugView::Specular) == gpu::kViewSpecular &&
              uint32_t(DebugView::Emission) == gpu::kViewEmission &&
              uint32_t(DebugView::MaterialId) == gpu::kViewMaterialId &&
              uint32_t(DebugView::TriangleId) == gpu::kViewTriangleId &&
              uint32_t(DebugView::Barycentrics) == gpu::kViewBarycentrics &&
              uint32_t(DebugView::PathLength) == gpu::kViewCount && std::size(kDebugViews) == gpu::kViewCount + 1);

Result<void> validateSettings(const RenderSettings& s) {
    if (s.width == 0 || s.height == 0 || s.width > RenderSettings::kMaxDimension ||
        s.height > RenderSettings::kMaxDimension)
        return badInput("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " is outside 1.." +
                        std::to_string(RenderSettings::kMaxDimension));
    if (s.spp == 0 || s.spp > RenderSettings::kMaxSpp)
        return badInput("spp " + std::to_string(s.spp) + " is outside 1.." + std::to_string(RenderSettings::kMaxSpp));
    if (!std::isfinite(s.exposure) || std::fabs(s.exposure) > 64.0f) return badInput("exposure must be within +-64 EV");
    if (s.maxDepth == 0 || s.maxDepth > RenderSettings::kMaxDepth)
        return badInput("max depth " + std::to_string(s.maxDepth) + " is outside 1.." +
                        std::to_string(RenderSettings::kMaxDepth));
    if (s.rouletteDepth == 0) return badInput("Russian roulette depth must be at least 1");
    if (s.environmentIntensity && !(*s.environmentIntensity >= 0.0f && std::isfinite(*s.environmentIntensity)))
        return badInput("environment intensity " + std::to_string(*s.environmentIntensity) +
                        " is not a finite number >= 0");
    if (s.environmentRotation && !std::isfinite(*s.environmentRotation))
        return badInput("environment rotation is not a finite number of degrees");
    if (!(s.radianceClamp >= 0.0f) || std::isinf(s.radianceClamp))
        return badInput("radiance clamp must be a finite number >= 0 (0: off)");
    if (s.apertureRadius && !(*s.apertureRadius >= 0.0f && *s.apertureRadius < 1e4f))
        return badInput("aperture radius must be a number of metres in 0..1e4");
    if (s.focusDistance && !(*s.focusDistance > 0.0f && *s.focusDistance < 1e7f))
        return badInput("focus distance must be a number of metres in (0, 1e7)");
    if (!isValidApertureBlades(s.apertureBlades))
        return badInput("aperture blades " + std::to_string(s.apertureBlades) + " is not " +
                        std::string(kApertureBladesRange));
    if (s.focusAt && (s.focusAt->x >= s.width || s.focusAt->y >= s.height))
        return badInput("focus-at pixel (" + std::to_string(s.focusAt->x) + ", " + std::to_string(s.focusAt->y) +
                        ") is outside the " + std::to_string(s.width) + "x" + std::to_string(s.height) + " image");
    for (uint32_t e = 0; e < 32; ++e) {
        if ((s.forcedEffects & (1u << e)) == 0) continue;
        if (e >= kEffectCount) return badInput("forced effect bit " + std::to_string(e) + " names no effect");
        if (!isForceable(Effect(e)))
            return badInput("effect " + std::string(toString(Effect(e))) + " cannot be forced on");
    }
    // A G-buffer view in hybrid or reference quality would show the path-traced image instead,
    // written as data when the view is a data view: refused, not shown as something it is not.
    if (!showsDebugView(s.quality, s.debugView)) return badInput(explainDebugViewQuality(s.debugView, s.quality));
    if (!isValidEnvironmentCubeSize(s.environmentCubeSize))
        return badInput("environment cube size " + std::to_string(s.environmentCubeSize) + " is not " +
                        std::string(kEnvironmentCubeSizeRange));
    return {};
}

} // namespace penumbra
