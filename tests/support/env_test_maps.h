// Lat-long maps the environment-sampling tests share: constant, one bright texel (also in
// the top row), a random 3x2, and OpenEXR's OrientationLatLong.exr.
#pragma once

#include <vector>

#include <gtest/gtest.h>

#include "penumbra/environment.h"
#include "penumbra/image.h"
#include "test_util.h"

namespace penumbra::test {

inline ImageF constantMap(uint32_t w, uint32_t h, float value) {
    ImageF m(w, h);
    for (size_t i = 0; i < m.pixels.size(); ++i)
        m.pixels[i] = i % 4 == 3 ? 1.0f : value;
    return m;
}

// `background` everywhere, one texel at 1000.
inline ImageF oneBrightTexel(uint32_t w, uint32_t h, uint32_t x, uint32_t y, float background = 0.01f) {
    ImageF m = constantMap(w, h, background);
    for (int c = 0; c < 3; ++c)
        m.at(x, y)[c] = 1000.0f;
    return m;
}

inline ImageF randomMap(uint32_t w, uint32_t h, uint64_t seed) {
    ImageF m(w, h);
    TestRng rng{seed};
    for (size_t i = 0; i < m.pixels.size(); ++i)
        m.pixels[i] = i % 4 == 3 ? 1.0f : 5.0f * rng.uniform() * rng.uniform();
    return m;
}

struct NamedMap {
    const char* name;
    ImageF map;
};

// The maps above, then `extra`, then OrientationLatLong.exr.
inline std::vector<NamedMap> testMaps(std::vector<NamedMap> extra = {}) {
    std::vector<NamedMap> out = {{"constant 32x16", constantMap(32, 16, 1.0f)},
                                 {"one bright texel 16x8", oneBrightTexel(16, 8, 5, 3)},
                                 {"bright texel in the top row 16x8", oneBrightTexel(16, 8, 11, 0)},
                                 {"random 3x2", randomMap(3, 2, 9)}};
    for (NamedMap& m : extra)
        out.push_back(std::move(m));
    auto load = loadLatLongMap(PENUMBRA_TEST_DATA_DIR "/env/OrientationLatLong.exr");
    EXPECT_TRUE(load) << load.error().message;
    if (load) out.push_back({"OrientationLatLong.exr", *load->environment.map});
    return out;
}

} // namespace penumbra::test
