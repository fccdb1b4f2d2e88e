// Orientation of lat-long maps, on OpenEXR's OrientationLatLong.exr (tests/data/env). The
// file draws a labelled axis cross on each cube face ("+X", "-Y", ...) in OpenEXR's lat-long
// convention (ImfEnvmap.h: image centre toward +z, three quarters across toward -x).
// Penumbra's (the lecture's, docs/techniques.md section 3.1) convention is that one turned 180
// degrees about +y.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <ImfEnvmap.h>
#include <gtest/gtest.h>

#include "orientation_markers.h"
#include "penumbra/environment.h"

using namespace penumbra;
namespace om = orientation_markers;

namespace {

const char* const kOrientationMap = PENUMBRA_TEST_DATA_DIR "/env/OrientationLatLong.exr";

// A marker is read off a 90-degree pinhole view toward an axis: a window around the view's
// centre, kCols x kRows cells, each '#' where black ink covers a third of its kSub x kSub
// samples. Window in view coordinates: a to the right, b downward, -1..1 across the view.
constexpr int kCols = 40, kRows = 30, kSub = 3;
constexpr float kA0 = -0.24f, kA1 = 0.24f, kB0 = -0.136f, kB1 = 0.224f;

using Lookup = std::function<glm::vec3(glm::vec3 direction)>; // radiance toward a world direction
using Mask = std::vector<std::string>;                        // kRows strings of kCols chars

struct Face {
    glm::vec3 forward, up; // the view; right = forward x up
};
// OpenEXR's axes in marker order (+X, -X, +Y, -Y, +Z, -Z), each with the 'up' that shows
// its label upright in OpenEXR's convention.
const Face kExrFaces[om::kCount] = {{{1, 0, 0}, {0, 1, 0}},   {{-1, 0, 0}, {0, 1, 0}}, {{0, 1, 0}, {0, 0, 1}},
                                    {{0, -1, 0}, {0, 0, -1}}, {{0, 0, 1}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}}};

glm::vec3 turn180AboutY(glm::vec3 d) {
    return {-d.x, d.y, -d.z};
}

Mask readMarker(const Lookup& lookup, const Face& face) {
    const glm::vec3 right = glm::cross(face.forward, face.up);
    Mask mask(kRows, std::string(kCols, '.'));
    for (int r = 0; r < kRows; ++r)
        for (int c = 0; c < kCols; ++c) {
            int ink = 0;
            for (int j = 0; j < kSub; ++j)
                for (int i = 0; i < kSub; ++i) {
                    const float a = kA0 + (kA1 - kA0) * (float(c * kSub + i) + 0.5f) / float(kCols * kSub);
                    const float b = kB0 + (kB1 - kB0) * (float(r * kSub + j) + 0.5f) / float(kRows * kSub);
                    const glm::vec3 rgb = lookup(glm::normalize(face.forward + a * right - b * face.up));
                    ink += glm::max(rgb.r, glm::max(rgb.g, rgb.b)) < 0.6f; // black: not blue text, not red grid
                }
            if (ink * 3 >= kSub * kSub) mask[size_t(r)][size_t(c)] = '#';
        }
    return mask;
}

// Jaccard distance between the inked cells of a mask and marker k: 0 same, 1 disjoint.
double distance(const Mask& m, int k) {
    int both = 0, either = 0;
    for (size_t r = 0; r < size_t(kRows); ++r)
        for (size_t c = 0; c < size_t(kCols); ++c) {
            const bool a = m[r][c] == '#', b = om::kInk[k][r][c] == '#';
            both += a && b;
            either += a || b;
        }
    return either == 0 ? 1.0 : 1.0 - double(both) / double(either);
}

// The marker a view shows: the nearest one if it is near (< 0.15) and clearly nearer than
// the runner-up (by 0.1); otherwise "none" (e.g. a label seen upside down). Measured: the
// right marker lies within 0.07 (Penumbra's and OpenEXR's texel centres differ by up to
// half a texel), the others 0.22 or more away (+X and -Z share their arms' directions).
std::string identify(const Mask& m, std::string* detail = nullptr) {
    int best = -1;
    double d0 = 2, d1 = 2;
    for (int k = 0; k < om::kCount; ++k) {
        const double d = distance(m, k);
        if (d < d0) {
            d1 = d0;
            d0 = d;
            best = k;
        } else if (d < d1) {
            d1 = d;
        }
    }
    if (detail)
        *detail =
            "nearest " + std::string(om::kName[best]) + " at " + std::to_string(d0) + ", next at " + std::to_string(d1);
    return d0 < 0.15 && d1 - d0 > 0.1 ? om::kName[best] : "none";
}

std::string show(const Mask& m) {
    std::string s;
    for (const auto& row : m)
        s += "  " + row + "\n";
    return s;
}

std::string axisName(glm::vec3 d) {
    const char* axes[3] = {"X", "Y", "Z"};
    for (int i = 0; i < 3; ++i)
        if (std::abs(d[i]) > 0.5f) return std::string(d[i] > 0 ? "+" : "-") + axes[i];
    return "?";
}

class EnvironmentOrientation : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        auto loaded = loadLatLongMap(kOrientationMap);
        ASSERT_TRUE(loaded) << loaded.error().message;
        s_env = new Environment(loaded->environment);
    }
    static void TearDownTestSuite() {
        delete s_env;
        s_env = nullptr;
    }
    // Penumbra's lookup: the loader and environmentRadiance, the whole CPU path.
    static Lookup penumbra(float rotationDegrees) {
        return [rotationDegrees](glm::vec3 d) {
            Environment env = *s_env;
            env.rotationDegrees = rotationDegrees;
            return environmentRadiance(env, d);
        };
    }
    // OpenEXR's own mapping (ImfEnvmap.cpp), sampled bilinearly like Penumbra's; OpenEXR
    // puts pixel centres at integer positions.
    static Lookup openExr() {
        return [](glm::vec3 d) {
            const ImageF& map = *s_env->map;
            const Imath::Box2i dw(Imath::V2i(0, 0), Imath::V2i(int(map.width) - 1, int(map.height) - 1));
            const Imath::V2f p = Imf::LatLongMap::pixelPosition(dw, Imath::V3f(d.x, d.y, d.z));
            const float x0 = std::floor(p.x), y0 = std::floor(p.y), fx = p.x - x0, fy = p.y - y0;
            auto texel = [&](float x, float y) {
                const float* t = map.at(uint32_t(std::clamp(int(x), 0, int(map.width) - 1)),
                                        uint32_t(std::clamp(int(y), 0, int(map.height) - 1)));
                return glm::vec3(t[0], t[1], t[2]);
            };
            return glm::mix(glm::mix(texel(x0, y0), texel(x0 + 1, y0), fx),
                            glm::mix(texel(x0, y0 + 1), texel(x0 + 1, y0 + 1), fx), fy);
        };
    }
    static Environment* s_env;
};
Environment* EnvironmentOrientation::s_env = nullptr;

} // namespace

// The recorded markers are where OpenEXR's convention puts them: read through OpenEXR's
// own mapping, the view toward each axis shows that axis's marker.
TEST_F(EnvironmentOrientation, OpenExrMappingFindsEachMarkerOnItsAxis) {
    for (int k = 0; k < om::kCount; ++k) {
        const Mask m = readMarker(openExr(), kExrFaces[k]);
        std::string detail;
        EXPECT_EQ(identify(m, &detail), om::kName[k]) << detail << "\n" << show(m);
        std::printf("OpenEXR mapping toward %s: %s (%s)\n", om::kName[k], identify(m).c_str(), detail.c_str());
    }
}

// Penumbra's mapping, looking toward each axis p (the view turned with it), finds OpenEXR's
// marker for p turned 180 degrees about +y: +x shows "-X", +z shows "-Z", +y still "+Y".
TEST_F(EnvironmentOrientation, PenumbraFindsOpenExrMarkersTurned180AboutY) {
    for (int k = 0; k < om::kCount; ++k) {
        const Face exr = kExrFaces[k];
        const Face view{turn180AboutY(exr.forward), turn180AboutY(exr.up)};
        const Mask m = readMarker(penumbra(0.0f), view);
        std::string detail;
        const std::string found = identify(m, &detail);
        EXPECT_EQ(found, om::kName[k]) << "toward " << axisName(view.forward) << ": " << detail << "\n" << show(m);
        std::printf("Penumbra toward %s finds OpenEXR's %s (%s)\n", axisName(view.forward).c_str(), found.c_str(),
                    detail.c_str());
    }
}

// The test can fail: had Penumbra used OpenEXR's convention, the same views would find each
// axis's own marker. They do not: the side axes find the opposite marker, and the poles'
// labels read upside down, matching nothing.
TEST_F(EnvironmentOrientation, UnturnedConventionDoesNotMatch) {
    for (int k = 0; k < om::kCount; ++k) {
        const Mask m = readMarker(penumbra(0.0f), kExrFaces[k]);
        std::string detail;
        const std::string found = identify(m, &detail);
        EXPECT_NE(found, om::kName[k]) << "toward " << om::kName[k] << ": " << detail;
        std::printf("Penumbra toward %s, OpenEXR's up: %s (%s)\n", om::kName[k], found.c_str(), detail.c_str());
    }
}

// An OpenEXR-convention map shows as OpenEXR intends with rotationDegrees = 180.
TEST_F(EnvironmentOrientation, Rotation180ShowsOpenExrConvention) {
    for (int k = 0; k < om::kCount; ++k) {
        const Mask m = readMarker(penumbra(180.0f), kExrFaces[k]);
        std::string detail;
        EXPECT_EQ(identify(m, &detail), om::kName[k]) << detail << "\n" << show(m);
    }
}
