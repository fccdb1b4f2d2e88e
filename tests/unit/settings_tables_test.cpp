// The settings enums' name tables (penumbra/settings.h): every value once, in order, with a
// unique name that round-trips, that penumbra-render's option accepts and its --help lists; and
// the rules said once there: which quality shows which debug view, cube sizes, aperture blades.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <string_view>
#include <utility>

#include "cli_options.h"
#include "settings/settings.h"

namespace {

using namespace penumbra;

// Whether V is a named enumerator of its enum rather than a number cast to it: GCC and Clang
// write a named value in __PRETTY_FUNCTION__ by its name, any other as "(Enum)N". It counts an
// enum's values without a count written beside the enum (which a new value could miss).
template <auto V> bool isEnumerator() {
    const std::string_view f = __PRETTY_FUNCTION__;
    const size_t at = f.find("V = ");
    return at != std::string_view::npos && at + 4 < f.size() && f[at + 4] != '(';
}

// The enumerators among E's values 0..63 (every settings enum numbers its values from 0).
template <typename E, size_t... I> size_t enumeratorCount(std::index_sequence<I...>) {
    return (size_t(isEnumerator<E(I)>()) + ...);
}
template <typename E> size_t enumeratorCount() {
    return enumeratorCount<E>(std::make_index_sequence<64>());
}

// The text of `option`'s entry in --help: from its line to the next option's.
std::string_view helpOf(std::string_view usage, std::string_view option) {
    const size_t at = usage.find("\n  " + std::string(option) + " ");
    if (at == std::string_view::npos) return {};
    const size_t end = usage.find("\n  --", at + 1);
    return usage.substr(at, end == std::string_view::npos ? std::string_view::npos : end - at);
}

// Whether `word` appears in `text` as a whole name (not inside a longer one: "ggx" is not in
// "ggx-correlated", nor "brdf" in "--brdf").
bool mentions(std::string_view text, std::string_view word) {
    const auto nameChar = [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-'; };
    for (size_t at = text.find(word); at != std::string_view::npos; at = text.find(word, at + 1)) {
        const bool startsWord = at == 0 || !nameChar(text[at - 1]);
        const size_t end = at + word.size();
        const bool endsWord = end == text.size() || !nameChar(text[end]);
        if (startsWord && endsWord) return true;
    }
    return false;
}

// One settings enum against its table, toString, its parse function, its option and --help.
template <typename E>
void checkEnum(std::string_view option, E RenderSettings::*member, std::optional<E> (*parse)(std::string_view)) {
    SCOPED_TRACE(std::string(option));
    const std::span<const NamedValue<E>> table = namedValues<E>();
    EXPECT_EQ(table.size(), enumeratorCount<E>()) << "a value without a table row, or a row without a value";
    const std::string_view help = helpOf(cli::usage(), option);
    EXPECT_FALSE(help.empty()) << "--help has no entry for " << option;
    std::set<std::string_view> names;
    for (size_t i = 0; i < table.size(); ++i) {
        const NamedValue<E>& n = table[i];
        SCOPED_TRACE(std::string(n.name));
        EXPECT_EQ(n.value, E(i)) << "value " << i << " is not at index " << i;
        EXPECT_FALSE(n.name.empty());
        EXPECT_TRUE(names.insert(n.name).second) << "the name is taken twice";
        EXPECT_EQ(toString(n.value), n.name);
        EXPECT_EQ(parse(n.name), n.value);
        EXPECT_EQ(parseEnum<E>(n.name), n.value);
        EXPECT_TRUE(mentions(help, n.name)) << option << "'s --help entry does not name it";

        const std::string value(n.name);
        const char* const args[] = {"penumbra-render", option.data(), value.c_str()};
        auto o = cli::parse(3, args);
        ASSERT_TRUE(o) << o.error().message;
        EXPECT_EQ((*o).settings.*member, n.value);
    }
    EXPECT_FALSE(parseEnum<E>("no-such-name"));
    EXPECT_FALSE(parse(""));
    // The option's error lists every name, in the table's order.
    const char* const bad[] = {"penumbra-render", option.data(), "no-such-name"};
    auto o = cli::parse(3, bad);
    ASSERT_FALSE(o);
    EXPECT_EQ(o.error().message, std::string(option) + ": expected " + nameList<E>() + ", got 'no-such-name'");
}

TEST(SettingsTables, EveryEnumHasEveryValueOnceNamedUniquelyAndEveryNameParsesThroughItsOption) {
    checkEnum("--output-encoding", &RenderSettings::encoding, parseOutputEncoding);
    checkEnum("--tonemap", &RenderSettings::tonemap, parseTonemap);
    checkEnum("--brdf", &RenderSettings::brdf, parseBrdfModel);
    checkEnum("--normal-strategy", &RenderSettings::normalStrategy, parseNormalStrategy);
    checkEnum("--quality", &RenderSettings::quality, parseQuality);
    checkEnum("--sampling", &RenderSettings::sampling, parseLightSampling);
    checkEnum("--env-sampling", &RenderSettings::environmentSampling, parseEnvironmentSampling);
    checkEnum("--sampler", &RenderSettings::sampleSequence, parseSampleSequence);
    checkEnum("--path-kernel", &RenderSettings::pathKernel, parsePathKernel);
    checkEnum("--dof", &RenderSettings::depthOfField, parseDepthOfField);
    checkEnum("--bvh-quality", &RenderSettings::bvhQuality, parseBvhQuality);
    checkEnum("--debug-view", &RenderSettings::debugView, parseDebugView);
}

// ExposureMode has no option of its own: --exposure takes a number (manual) or auto; meter is
// for hosts that adapt over frames (the viewer). Its table holds the same rules.
TEST(SettingsTables, ExposureModesAreNamedOnceAndAutoParsesThroughExposure) {
    const std::span<const NamedValue<ExposureMode>> table = namedValues<ExposureMode>();
    EXPECT_EQ(table.size(), enumeratorCount<ExposureMode>());
    std::set<std::string_view> names;
    for (size_t i = 0; i < table.size(); ++i) {
        EXPECT_EQ(table[i].value, ExposureMode(i));
        EXPECT_TRUE(names.insert(table[i].name).second);
        EXPECT_EQ(toString(table[i].value), table[i].name);
        EXPECT_EQ(parseExposureMode(table[i].name), table[i].value);
    }
    EXPECT_EQ(nameList<ExposureMode>(), "manual, auto or meter");
    EXPECT_TRUE(mentions(helpOf(cli::usage(), "--exposure"), "auto"));
    const char* const args[] = {"penumbra-render", "--exposure", "auto"};
    auto o = cli::parse(3, args);
    ASSERT_TRUE(o) << o.error().message;
    EXPECT_EQ(o->settings.exposureMode, ExposureMode::Auto);
}

TEST(SettingsTables, TheEnumeratorCountSeesNamedValuesOnly) {
    EXPECT_TRUE(isEnumerator<Quality::Reference>());
    EXPECT_FALSE(isEnumerator<Quality(3)>());
    EXPECT_EQ(enumeratorCount<Quality>(), 3u);
    EXPECT_EQ(enumeratorCount<Effect>(), size_t(kEffectCount));
}

TEST(SettingsTables, EnglishLists) {
    EXPECT_EQ(englishList({}), "");
    const std::string_view one[] = {"a"}, two[] = {"a", "b"}, three[] = {"a", "b", "c"};
    EXPECT_EQ(englishList(one), "a");
    EXPECT_EQ(englishList(two), "a or b");
    EXPECT_EQ(englishList(three), "a, b or c");
    EXPECT_EQ(englishList(three, "and"), "a, b and c");
    EXPECT_EQ(nameList<Quality>(), "raster, hybrid or reference");
}

// --force-effect's --help entry names every effect that can be forced, and the option takes each.
TEST(SettingsTables, ForceEffectHelpNamesEveryForceableEffect) {
    const std::string_view help = helpOf(cli::usage(), "--force-effect");
    ASSERT_FALSE(help.empty());
    for (uint32_t i = 0; i < kEffectCount; ++i) {
        const Effect e = Effect(i);
        const std::string name(toString(e));
        const char* const args[] = {"penumbra-render", "--force-effect", name.c_str()};
        auto o = cli::parse(3, args);
        EXPECT_EQ(bool(o), isForceable(e)) << name;
        if (!isForceable(e)) continue;
        EXPECT_TRUE(mentions(help, name)) << "--force-effect's --help entry does not name " << name;
        EXPECT_EQ(o->settings.forcedEffects, effectBit(e)) << name;
    }
}

// Which quality shows which debug view, said once: validateSettings refuses the rest naming
// both, and qualityForDebugView gives what the viewer switches to.
TEST(SettingsRules, EachDebugViewShowsAtTheQualitiesThatDrawIt) {
    for (const NamedValue<DebugView>& v : namedValues<DebugView>()) {
        for (const NamedValue<Quality>& q : namedValues<Quality>()) {
            SCOPED_TRACE(std::string(v.name) + " at " + std::string(q.name));
            const bool traced = q.value != Quality::Raster;
            const bool shows = v.value == DebugView::None || (v.value == DebugView::PathLength) == traced;
            EXPECT_EQ(showsDebugView(q.value, v.value), shows);
            RenderSettings s;
            s.debugView = v.value, s.quality = q.value;
            const Result<void> valid = validateSettings(s);
            EXPECT_EQ(valid.ok(), shows);
            const std::string why = explainDebugViewQuality(v.value, q.value);
            EXPECT_EQ(why.empty(), shows);
            const Quality switched = qualityForDebugView(v.value, q.value);
            EXPECT_TRUE(showsDebugView(switched, v.value));
            if (shows) {
                EXPECT_EQ(switched, q.value);
                continue;
            }
            EXPECT_EQ(switched, v.value == DebugView::PathLength ? Quality::Hybrid : Quality::Raster);
            EXPECT_EQ(valid.error().kind, ErrorKind::BadInput);
            EXPECT_EQ(valid.error().message, why);
            EXPECT_TRUE(mentions(why, v.name) && mentions(why, q.name)) << why;
        }
    }
    EXPECT_EQ(explainDebugViewQuality(DebugView::PathLength, Quality::Raster),
              "debug view path-length needs path tracing: quality hybrid or reference, not raster");
    EXPECT_EQ(explainDebugViewQuality(DebugView::Depth, Quality::Hybrid),
              "debug view depth shows the raster G-buffer: quality raster, not hybrid");
}

TEST(SettingsRules, CubeSizesAndBladesAreCheckedOnceForTheEngineAndTheCommandLine) {
    for (uint32_t n : {0u, 16u, 32u, 1024u, 4096u})
        EXPECT_TRUE(isValidEnvironmentCubeSize(n)) << n;
    for (uint32_t n : {1u, 8u, 15u, 24u, 100u, 8192u, 0x80000000u})
        EXPECT_FALSE(isValidEnvironmentCubeSize(n)) << n;
    for (uint32_t n : {0u, 3u, 6u, 64u})
        EXPECT_TRUE(isValidApertureBlades(n)) << n;
    for (uint32_t n : {1u, 2u, 65u, 1000u})
        EXPECT_FALSE(isValidApertureBlades(n)) << n;

    RenderSettings s;
    s.environmentCubeSize = 100;
    auto cube = validateSettings(s);
    ASSERT_FALSE(cube);
    EXPECT_EQ(cube.error().message, "environment cube size 100 is not " + std::string(kEnvironmentCubeSizeRange));
    s = RenderSettings{};
    s.apertureBlades = 2;
    auto blades = validateSettings(s);
    ASSERT_FALSE(blades);
    EXPECT_EQ(blades.error().message, "aperture blades 2 is not " + std::string(kApertureBladesRange));

    const char* const cubeArgs[] = {"penumbra-render", "--env-cube-size", "100"};
    auto o = cli::parse(3, cubeArgs);
    ASSERT_FALSE(o);
    EXPECT_EQ(o.error().message, "--env-cube-size: expected " + std::string(kEnvironmentCubeSizeRange) + ", got '100'");
    const char* const bladeArgs[] = {"penumbra-render", "--aperture-blades", "65"};
    o = cli::parse(3, bladeArgs);
    ASSERT_FALSE(o);
    EXPECT_EQ(o.error().message, "--aperture-blades: expected " + std::string(kApertureBladesRange) + ", got '65'");
    const char* const good[] = {"penumbra-render", "--env-cube-size", "256", "--aperture-blades", "5"};
    o = cli::parse(5, good);
    ASSERT_TRUE(o) << o.error().message;
    EXPECT_EQ(o->settings.environmentCubeSize, 256u);
    EXPECT_EQ(o->settings.apertureBlades, 5u);
}

} // namespace
