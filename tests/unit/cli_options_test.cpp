// penumbra-render option parsing: values, ranges and the error lines users see.
#include <gtest/gtest.h>

#include "cli_options.h"

using penumbra::cli::parse;

namespace {
template <size_t N> auto run(const char* const (&args)[N]) {
    return parse(int(N), args);
}
} // namespace

TEST(CliOptions, ParsesValuesInBothForms) {
    const char* const args[] = {"penumbra-render",
                                "--width",
                                "64",
                                "--height=32",
                                "--spp",
                                "8",
                                "--seed=7",
                                "--out",
                                "x.exr",
                                "--stats",
                                "--output-encoding",
                                "pow22",
                                "--exposure=-1.5",
                                "--brdf",
                                "blinn-phong",
                                "--normal-strategy",
                                "flip",
                                "--tonemap",
                                "aces"};
    auto o = run(args);
    ASSERT_TRUE(o) << o.error().message;
    EXPECT_EQ(o->settings.width, 64u);
    EXPECT_EQ(o->settings.height, 32u);
    EXPECT_EQ(o->settings.spp, 8u);
    EXPECT_EQ(o->settings.seed, 7u);
    EXPECT_EQ(o->out, "x.exr");
    EXPECT_TRUE(o->stats);
    EXPECT_EQ(o->settings.encoding, penumbra::OutputEncoding::Pow22);
    EXPECT_FLOAT_EQ(o->settings.exposure, -1.5f);
    EXPECT_EQ(o->settings.brdf, penumbra::BrdfModel::BlinnPhong);
    EXPECT_EQ(o->settings.normalStrategy, penumbra::NormalStrategy::Flip);
    EXPECT_EQ(o->settings.tonemap, penumbra::Tonemap::Aces);
}

TEST(CliOptions, ExposureTakesANumberOrAuto) {
    const char* const automatic[] = {"r", "--exposure", "auto"};
    auto a = parse(3, automatic);
    ASSERT_TRUE(a) << a.error().message;
    EXPECT_EQ(a->settings.exposureMode, penumbra::ExposureMode::Auto);
    const char* const later[] = {"r", "--exposure", "auto", "--exposure=2"}; // the last one given
    auto m = parse(4, later);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->settings.exposureMode, penumbra::ExposureMode::Manual);
    EXPECT_FLOAT_EQ(m->settings.exposure, 2.0f);
    const char* const plain[] = {"r"};
    auto d = parse(1, plain);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->settings.exposureMode, penumbra::ExposureMode::Manual) << "the default: goldens unchanged";
    EXPECT_EQ(d->settings.exposure, 0.0f);
    EXPECT_EQ(d->settings.tonemap, penumbra::Tonemap::None);
}

TEST(CliOptions, EveryBrdfModelAndDepthOfFieldOptionParses) {
    for (const char* name : {"ggx", "ggx-correlated", "beckmann", "blinn-phong"}) {
        auto m = penumbra::parseBrdfModel(name);
        ASSERT_TRUE(m) << name;
        EXPECT_EQ(penumbra::toString(*m), name);
    }
    EXPECT_FALSE(penumbra::parseBrdfModel("cook-torrance"));
    for (const char* name : {"thin-lens", "gather"})
        EXPECT_EQ(penumbra::toString(*penumbra::parseDepthOfField(name)), name);
    for (const char* name : {"table", "sphere"})
        EXPECT_EQ(penumbra::toString(*penumbra::parseEnvironmentSampling(name)), name);
}

TEST(CliOptions, BadValuesGiveOneClearLine) {
    struct Case {
        std::vector<const char*> args;
        const char* expected;
    };
    const Case cases[] = {
        {{"r", "--width", "-5"}, "--width: expected an integer in 1..16384, got '-5'"},
        {{"r", "--width", "12abc"}, "--width: expected an integer in 1..16384, got '12abc'"},
        {{"r", "--height", "0"}, "--height: expected an integer in 1..16384, got '0'"},
        {{"r", "--spp"}, "--spp: needs a value"},
        {{"r", "--frobnicate"}, "unknown option '--frobnicate' (see --help)"},
        {{"r", "stray"}, "unexpected argument 'stray' (see --help)"},
        {{"r", "--stats=yes"}, "--stats: takes no value"},
        {{"r", "--output-encoding", "srgb"},
         "--output-encoding: expected srgb-framebuffer, srgb-exact, pow22 or "
         "linear, got 'srgb'"},
        {{"r", "--exposure", "nan"}, "--exposure: expected a number in -64..64 (EV) or auto, got 'nan'"},
        {{"r", "--exposure", "automatic"}, "--exposure: expected a number in -64..64 (EV) or auto, got 'automatic'"},
        {{"r", "--brdf", "phong"},
         "--brdf: expected ggx, blinn-phong, beckmann, ggx-correlated, ggx-cook-torrance, beckmann-cook-torrance "
         "or beckmann-correlated, got 'phong'"},
        {{"r", "--tonemap", "filmic"}, "--tonemap: expected none, reinhard, aces, pbr-neutral or agx, got 'filmic'"},
        {{"r", "--normal-strategy", "bend"},
         "--normal-strategy: expected none, flip, keller, switch or microfacet, got 'bend'"},
        {{"r", "--seed", "99999999999999999999999"}, "--seed: expected an integer"},
        {{"r", "--aperture-blades", "2"}, "--aperture-blades: expected 0 (a disc) or 3..64, got '2'"},
        {{"r", "--env-cube-size", "100"},
         "--env-cube-size: expected 0 (automatic) or a power of two in 16..4096, got '100'"},
        {{"r", "--debug-view", "normals"},
         "--debug-view: expected none, depth, shading-normal, geometric-normal, base-color, metallic, roughness, "
         "specular, emission, material-id, triangle-id, barycentrics or path-length, got 'normals'"},
        {{"r", "--force-effect", "skybox,bvh"},
         "--force-effect: 'bvh' is not an effect that can be forced (normal-mapping, alpha-mask, procedural-patterns, "
         "environment-sampling, skybox, punctual-lights, emitter-sampling or thin-lens)"},
    };
    for (const Case& c : cases) {
        auto o = parse(int(c.args.size()), c.args.data());
        ASSERT_FALSE(o) << c.args[1];
        EXPECT_EQ(o.error().kind, penumbra::ErrorKind::BadInput);
        EXPECT_EQ(o.error().message.rfind(c.expected, 0), 0u) << o.error().message;
        EXPECT_EQ(o.error().message.find('\n'), std::string::npos);
    }
}
