// Lat-long maps in each file format loadLatLongMap reads: EXR with any subset of the
// channels R, G, B, A and Y (held to OpenEXR's own RGBA interface), and Radiance RGBE
// (.hdr) held to the same map written as float EXR, its header limits, the format chosen by
// magic bytes before extension, and damaged .hdr files refused as one clean line.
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

namespace {

// RGBE with the mantissas rounded to nearest. stb decodes mantissa m with exponent byte E as
// m 2^(E - 136); this puts the largest component's mantissa in [128, 255].
std::array<uint8_t, 4> toRgbe(const float* rgb) {
    const double m = std::max({rgb[0], rgb[1], rgb[2]});
    if (m < 1e-32) return {0, 0, 0, 0};
    int e = 0;
    std::frexp(m, &e); // m = f 2^e, f in [0.5, 1)
    double scale = std::ldexp(256.0, -e);
    if (std::lround(m * scale) > 255) ++e, scale *= 0.5;
    return {uint8_t(std::lround(rgb[0] * scale)), uint8_t(std::lround(rgb[1] * scale)),
            uint8_t(std::lround(rgb[2] * scale)), uint8_t(e + 128)};
}

// One component plane as Radiance's run-length code: runs of 4 to 127 equal bytes, the rest
// as literal dumps of up to 128 bytes.
void encodePlane(const std::vector<uint8_t>& plane, std::vector<uint8_t>& out) {
    const size_t n = plane.size();
    auto runAt = [&](size_t i) {
        size_t run = 1;
        while (i + run < n && run < 127 && plane[i + run] == plane[i])
            ++run;
        return run;
    };
    for (size_t i = 0; i < n;) {
        if (const size_t run = runAt(i); run >= 4) {
            out.push_back(uint8_t(128 + run));
            out.push_back(plane[i]);
            i += run;
            continue;
        }
        const size_t start = i;
        while (i < n && i - start < 128 && runAt(i) < 4)
            ++i;
        out.push_back(uint8_t(i - start));
        out.insert(out.end(), plane.begin() + std::ptrdiff_t(start), plane.begin() + std::ptrdiff_t(i));
    }
}

// A Radiance file of the map's RGB: run-length encoded scanlines for widths 8 to 32767,
// flat texels otherwise (as stb reads them).
void writeHdr(const fs::path& path, const ImageF& img, const char* magic = "#?RADIANCE") {
    std::string bytes = std::string(magic) + "\n# Penumbra test map\nFORMAT=32-bit_rle_rgbe\n\n-Y " +
                        std::to_string(img.height) + " +X " + std::to_string(img.width) + "\n";
    std::vector<uint8_t> data;
    for (uint32_t y = 0; y < img.height; ++y) {
        std::vector<std::array<uint8_t, 4>> row;
        for (uint32_t x = 0; x < img.width; ++x)
            row.push_back(toRgbe(img.at(x, y)));
        if (img.width < 8 || img.width >= 32768) {
            for (const auto& t : row)
                data.insert(data.end(), t.begin(), t.end());
            continue;
        }
        data.insert(data.end(), {2, 2, uint8_t(img.width >> 8), uint8_t(img.width & 255)});
        for (int k = 0; k < 4; ++k) {
            std::vector<uint8_t> plane;
            for (const auto& t : row)
                plane.push_back(t[size_t(k)]);
            encodePlane(plane, data);
        }
    }
    bytes.append(data.begin(), data.end());
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

// A map over 24 stops, with black texels and constant stretches (runs).
ImageF hdrTestMap(uint32_t w, uint32_t h) {
    ImageF img(w, h);
    penumbra::test::TestRng rng{0x4844521u + w};
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            float* p = img.at(x, y);
            const float scale = std::exp2(24.0f * rng.uniform() - 12.0f);
            for (int c = 0; c < 3; ++c)
                p[c] = y == 1 ? 0.75f : scale * rng.uniform(); // row 1: one colour, runs
            if (x == 3 && y == 2) p[0] = p[1] = p[2] = 0.0f;
            p[3] = 1.0f;
        }
    return img;
}

} // namespace

// The same map as .hdr and as float EXR: every channel within RGBE's quantisation. RGBE
// keeps 8-bit mantissas under one shared exponent, so rounded to nearest a channel is off by
// at most half a mantissa step; the largest mantissa is at least 128 steps, so that is at
// most 2^-8 of the texel's largest component (as decoded). Run-length encoded (40 wide),
// flat (5 wide) and with the "#?RGBE" magic.
TEST(EnvMapHdr, MatchesTheSameMapAsExrWithinRgbeQuantisation) {
    struct Case {
        uint32_t w, h;
        const char* magic;
    };
    for (const Case& c : {Case{40, 12, "#?RADIANCE"}, Case{5, 7, "#?RADIANCE"}, Case{16, 8, "#?RGBE"}}) {
        const ImageF src = hdrTestMap(c.w, c.h);
        const std::string name = std::to_string(c.w) + "x" + std::to_string(c.h) + "-" + (c.magic + 2);
        const auto hdrPath = scratch(name + ".hdr"), exrPath = scratch(name + ".exr");
        writeHdr(hdrPath, src, c.magic);
        ASSERT_TRUE(writeExr(exrPath, src, ExrPixelType::Float));
        auto hdr = loadLatLongMap(hdrPath);
        auto exr = loadLatLongMap(exrPath);
        ASSERT_TRUE(hdr) << hdr.error().message;
        ASSERT_TRUE(exr) << exr.error().message;
        const ImageF &a = *hdr->environment.map, &b = *exr->environment.map;
        ASSERT_TRUE(a.sameSize(b));
        ASSERT_EQ(a.width, c.w);
        double worst = 0; // error / largest component, over texels with light
        for (uint32_t y = 0; y < c.h; ++y)
            for (uint32_t x = 0; x < c.w; ++x) {
                const float *p = a.at(x, y), *q = b.at(x, y);
                const double largest = std::max({p[0], p[1], p[2]});
                for (int ch = 0; ch < 3; ++ch) {
                    const double err = std::abs(double(p[ch]) - double(q[ch]));
                    EXPECT_LE(err, std::ldexp(largest, -8)) << name << " texel " << x << "," << y << " channel " << ch;
                    if (largest > 0) worst = std::max(worst, err / largest);
                }
                EXPECT_EQ(p[3], 1.0f);
            }
        EXPECT_EQ(a.at(3, 2)[0], 0.0f) << "black stays black";
        EXPECT_EQ(hdr->nonFiniteTexels, 0u);
        EXPECT_EQ(hdr->summary(), hdrPath.string() + ": " + name.substr(0, name.find('-')) +
                                      " Radiance HDR lat-long map, channels R, G, B from RGBE (A = 1)");
        std::printf("%s: worst error %.3g of the largest component (bound 2^-8 = %.3g)\n", name.c_str(), worst,
                    std::ldexp(1.0, -8));
    }
}

// The file's first bytes choose the reader, then the extension: a Radiance file named .exr
// or .env, and an EXR named .hdr, each load as what they are.
TEST(EnvMapHdr, FormatByMagicBytesThenExtension) {
    const ImageF src = hdrTestMap(16, 8);
    const auto radianceAsExr = scratch("radiance-named.exr"), radianceAsEnv = scratch("radiance-named.env");
    const auto exrAsHdr = scratch("exr-named.hdr");
    writeHdr(radianceAsExr, src);
    writeHdr(radianceAsEnv, src);
    ASSERT_TRUE(writeExr(exrAsHdr, src));
    for (const auto& [path, format] : {std::pair{radianceAsExr, "Radiance HDR"},
                                       std::pair{radianceAsEnv, "Radiance HDR"}, std::pair{exrAsHdr, "EXR"}}) {
        auto load = loadLatLongMap(path);
        ASSERT_TRUE(load) << load.error().message;
        EXPECT_EQ(load->format, format) << path;
    }
    // Neither magic: the extension says which reader refuses it.
    const auto textHdr = scratch("text.hdr"), textExr = scratch("text.exr");
    std::ofstream(textHdr) << "hello\n";
    std::ofstream(textExr) << "hello\n";
    auto h = loadLatLongMap(textHdr);
    auto e = loadLatLongMap(textExr);
    ASSERT_FALSE(h);
    ASSERT_FALSE(e);
    EXPECT_NE(h.error().message.find("not a readable Radiance HDR (it does not start with #?RADIANCE or #?RGBE)"),
              std::string::npos)
        << h.error().message;
    EXPECT_NE(e.error().message.find("not a readable EXR"), std::string::npos) << e.error().message;
    auto missing = loadLatLongMap(scratch("missing.hdr"));
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("no such file"), std::string::npos) << missing.error().message;
}

// The env-side and env-texels limits, from the header, with the same words as for EXR.
TEST(EnvMapHdr, SizeLimitsNameFileSizeAndLimit) {
    const auto path = scratch("limits-64x32.hdr");
    writeHdr(path, hdrTestMap(64, 32));
    EXPECT_TRUE(loadLatLongMap(path));
    auto wide = loadLatLongMap(path, LatLongLimits{32, uint64_t(1) << 27});
    ASSERT_FALSE(wide);
    for (const std::string& part : {path.string(), std::string("64x32"), std::string("limit of 32 pixels per side"),
                                    std::string("--limit env-side=N")})
        EXPECT_NE(wide.error().message.find(part), std::string::npos) << wide.error().message;
    auto many = loadLatLongMap(path, LatLongLimits{16384, 1024});
    ASSERT_FALSE(many);
    for (const std::string& part : {path.string(), std::string("64x32 (2048 pixels)"), std::string("limit of 1024"),
                                    std::string("--limit env-texels=N")})
        EXPECT_NE(many.error().message.find(part), std::string::npos) << many.error().message;
    std::printf("%s\n%s\n", wide.error().message.c_str(), many.error().message.c_str());
}

// tests/data/damaged-hdr (scripts/make_hdr_test_files.py): each file is one clean error line
// naming it and its problem, quickly. (The fuzz inputs test loads them again in a child
// process, under 5 s and 1 GiB each.)
TEST(EnvMapHdr, DamagedFilesAreQuickCleanErrors) {
    const std::pair<const char*, const char*> cases[] = {
        {"truncated-header.hdr", "its header ends before the blank line that closes it"},
        {"truncated-resolution.hdr", "its header ends before its resolution line"},
        {"truncated-pixels.hdr", "truncated Radiance HDR: its pixel data ends in scanline"},
        {"truncated-last-scanline.hdr", "its pixel data ends in scanline 16 of 16"},
        {"absurd-size.hdr", "image is 100000000x100000000, over the limit of 16384 pixels per side"},
        {"negative-size.hdr", "empty or negative image size (32x-16)"},
        {"garbage-after-magic.hdr", "not a readable Radiance HDR (its header"},
        {"garbage-in-magic.hdr", "its first line is '#?RADIANCE???garbage', not #?RADIANCE or #?RGBE"},
        {"unclosed-header.hdr", "its header ends before the blank line that closes it"},
        {"xyze-format.hdr", "its header says 'FORMAT=32-bit_rle_xyze'; only FORMAT=32-bit_rle_rgbe is supported"},
        {"no-format.hdr", "its header has no FORMAT=32-bit_rle_rgbe line"},
        {"bottom-up.hdr", "its resolution line is '+Y 16 +X 32'; only -Y H +X W"},
        {"crlf-header.hdr", "its lines end in CR LF"},
        {"run-past-end.hdr", "scanline 1 of 4 has a run past its end"},
        {"wrong-scanline-width.hdr", "scanline 1 of 4 says it is 15 texels wide, not 16"},
        {"mixed-scanlines.hdr", "scanline 2 of 4 is flat where the ones before it are run-length encoded"},
        {"oversized.hdr", "more than a 16x4 Radiance HDR can take"},
    };
    const fs::path dir = PENUMBRA_TEST_DATA_DIR "/damaged-hdr";
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir))
        files += e.path().extension() == ".hdr";
    EXPECT_EQ(files, std::size(cases)) << "every file in " << dir << " has its expected message here";
    for (const auto& [name, expect] : cases) {
        const fs::path path = dir / name;
        const auto t0 = std::chrono::steady_clock::now();
        auto r = loadLatLongMap(path);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ASSERT_FALSE(r) << name << " was accepted";
        const std::string& m = r.error().message;
        std::printf("%.4f s  %s\n", s, m.c_str());
        EXPECT_EQ(r.error().kind, ErrorKind::BadInput) << m;
        EXPECT_EQ(m.find(path.string()), 0u) << m;
        EXPECT_NE(m.find(expect), std::string::npos) << name << ": " << m;
        EXPECT_EQ(m.find_first_of("\r\n"), std::string::npos) << "one line: " << m;
        EXPECT_LT(s, 1.0) << name;
    }
    // The good map beside them loads.
    auto good = loadLatLongMap(PENUMBRA_TEST_DATA_DIR "/env/gradient_32x16.hdr");
    ASSERT_TRUE(good) << good.error().message;
    EXPECT_EQ(good->environment.map->width, 32u);
    EXPECT_GT(good->environment.map->at(8, 4)[0], 30.0f) << "the hot spot";
}
