// Lat-long maps in each file format loadLatLongMap reads: EXR with any subset of the
// channels R, G, B, A and Y, held to OpenEXR's own RGBA interface.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <gtest/gtest.h>
#include <half.h>

#include "penumbra/environment.h"
#include "penumbra/image_io.h"
#include "test_util.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    return penumbra::test::scratchPath("env_map_formats", name);
}

constexpr int kW = 12, kH = 6;

// Channel `name` of texel (x, y): distinct per channel and texel, exact in half.
float channelValue(const std::string& name, int x, int y) {
    const float base = name == "R" ? 0.5f : name == "G" ? 1.5f : name == "B" ? 2.5f : name == "A" ? 0.25f : 4.0f;
    return base + float(x) / 16.0f + float(y) / 4.0f;
}

// A scanline EXR of half channels, named as given ("G", "Y", "Z", ...).
void writeChannels(const fs::path& path, const std::vector<std::string>& names) {
    Imf::Header header(kW, kH);
    for (const std::string& n : names)
        header.channels().insert(n, Imf::Channel(Imf::HALF));
    std::vector<std::vector<half>> store;
    Imf::FrameBuffer fb;
    for (const std::string& n : names) {
        std::vector<half>& buf = store.emplace_back(size_t(kW) * kH);
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x)
                buf[size_t(y) * kW + size_t(x)] = half(channelValue(n, x, y));
        fb.insert(n, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(buf.data()), sizeof(half), sizeof(half) * kW));
    }
    Imf::OutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(kH);
}

// The file as OpenEXR's RGBA interface reads it: the reference for readExr.
std::vector<Imf::Rgba> readThroughRgbaInterface(const fs::path& path) {
    Imf::RgbaInputFile in(path.c_str());
    std::vector<Imf::Rgba> px(size_t(kW) * kH);
    in.setFrameBuffer(px.data(), 1, kW);
    in.readPixels(0, kH - 1);
    return px;
}

std::string join(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names)
        s += n;
    return s;
}

} // namespace

// Every subset of R, G, B, A and Y that holds a colour channel reads as Imf::RgbaInputFile
// reads it, to the bit: missing colour 0, missing alpha 1, and with a Y channel grey (R = G
// = B = Y, any R, G and B of the file unused).
TEST(EnvMapExr, ChannelSubsetsReadAsOpenExrRgbaInterface) {
    const std::vector<std::string> all = {"A", "B", "G", "R", "Y"};
    size_t subsets = 0;
    for (unsigned mask = 1; mask < 32; ++mask) {
        std::vector<std::string> names;
        for (size_t i = 0; i < all.size(); ++i)
            if (mask & (1u << i)) names.push_back(all[i]);
        if (names == std::vector<std::string>{"A"}) continue; // no colour: refused (below)
        const auto path = scratch("subset-" + join(names) + ".exr");
        ASSERT_NO_THROW(writeChannels(path, names));
        ImageReadInfo info;
        auto img = readExr(path, {}, &info);
        ASSERT_TRUE(img) << join(names) << ": " << img.error().message;
        const std::vector<Imf::Rgba> want = readThroughRgbaInterface(path);
        size_t wrong = 0;
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) {
                const float* p = img->at(uint32_t(x), uint32_t(y));
                const Imf::Rgba& q = want[size_t(y) * kW + size_t(x)];
                wrong += p[0] != float(q.r) || p[1] != float(q.g) || p[2] != float(q.b) || p[3] != float(q.a);
            }
        EXPECT_EQ(wrong, 0u) << join(names) << ": texels differ from Imf::RgbaInputFile's";
        EXPECT_EQ(info.format, "EXR");
        std::printf("%-6s %s\n", join(names).c_str(), info.channels.c_str());
        ++subsets;
    }
    EXPECT_EQ(subsets, 30u);
}

// The three cases the environment loader reports: G only, Y only, RGBA; the log line names
// the channels used and what the others became.
TEST(EnvMapExr, GOnlyYOnlyAndRgbaLoadAsEnvironmentMaps) {
    struct Case {
        std::vector<std::string> channels;
        const char* summary; // the end of LatLongLoad::summary()
    };
    for (const Case& c : {Case{{"G"}, "12x6 EXR lat-long map, channels G (R, B = 0; A = 1)"},
                          Case{{"Y"}, "12x6 EXR lat-long map, channels Y (grey: R = G = B = Y; A = 1)"},
                          Case{{"R", "G", "B", "A"}, "12x6 EXR lat-long map, channels R, G, B, A"}}) {
        const auto path = scratch("env-" + join(c.channels) + ".exr");
        ASSERT_NO_THROW(writeChannels(path, c.channels));
        auto load = loadLatLongMap(path);
        ASSERT_TRUE(load) << load.error().message;
        const ImageF& map = *load->environment.map;
        const bool g = c.channels.size() == 1 && c.channels[0] == "G", y = c.channels[0] == "Y";
        size_t wrong = 0;
        for (int ty = 0; ty < kH; ++ty)
            for (int tx = 0; tx < kW; ++tx) {
                const float* p = map.at(uint32_t(tx), uint32_t(ty));
                const float want[4] = {g ? 0.0f : channelValue(y ? "Y" : "R", tx, ty),
                                       channelValue(y ? "Y" : "G", tx, ty),
                                       g ? 0.0f : channelValue(y ? "Y" : "B", tx, ty), 1.0f}; // maps keep alpha 1
                wrong += !std::equal(p, p + 4, want);
            }
        EXPECT_EQ(wrong, 0u) << join(c.channels);
        const std::string summary = load->summary();
        std::printf("%s\n", summary.c_str());
        EXPECT_EQ(summary, path.string() + ": " + c.summary);
    }
}

// Nothing to make colour from: the error names the file and the channels it does have.
TEST(EnvMapExr, NoColourChannelNamesThePresentOnes) {
    struct Case {
        std::vector<std::string> channels;
        const char* present;
    };
    for (const Case& c : {Case{{"A"}, "its channels are A"}, Case{{"Z", "depth.V"}, "its channels are Z, depth.V"}}) {
        const auto path = scratch("nocolour-" + join(c.channels) + ".exr");
        ASSERT_NO_THROW(writeChannels(path, c.channels));
        auto r = loadLatLongMap(path);
        ASSERT_FALSE(r);
        const std::string& m = r.error().message;
        std::printf("%s\n", m.c_str());
        EXPECT_EQ(r.error().kind, ErrorKind::BadInput);
        EXPECT_EQ(m.find(path.string()), 0u) << m;
        EXPECT_NE(m.find("none of the colour channels R, G, B and Y"), std::string::npos) << m;
        EXPECT_NE(m.find(c.present), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
    // Chroma is still refused, as before.
    const auto yca = scratch("yca.exr");
    {
        Imf::RgbaOutputFile out(yca.c_str(), kW, kH, Imf::WRITE_YCA);
        std::vector<Imf::Rgba> px(size_t(kW) * kH, Imf::Rgba(0.5f, 0.25f, 0.125f, 1.0f));
        out.setFrameBuffer(px.data(), 1, kW);
        out.writePixels(kH);
    }
    auto r = loadLatLongMap(yca);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("luminance/chroma"), std::string::npos) << r.error().message;
}
