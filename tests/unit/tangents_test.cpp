// Penumbra's MikkTSpace tangents against an independent implementation: the mikktspace crate
// (scripts/mikktspace-reference, run by scripts/make-tangent-reference.sh) wrote the test
// meshes and its per-corner tangents to tests/data/tangents/reference.bin. Per corner, the
// same w and a direction within kMaxAngle; per vertex, one copy per distinct tangent. Then
// non-finite and degenerate input, which must still give usable frames.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <ostream>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "scene/tangents.h"

namespace {

using penumbra::Mesh;

// Both sides run the same float operations in the same order, so the directions agree to
// the bit (measured: 0 rad, and 1e-8 where Penumbra replaces a tangent MikkTSpace leaves
// unusable). 1e-6 rad leaves room for another compiler or libm, not for another rule.
constexpr double kMaxAngle = 1e-6;
// Except at pole_fan_large's pole: there Penumbra sums the 320 triangles in double, as all
// minus the opposed ones (mikktspace.cpp, classSums), and agrees with a double sum over
// mikktspace.c's subgroups to 1e-7 rad; the crate's float sum, whose terms cancel to 1/160
// of their total, carries up to 3e-5 rad of rounding (measured 2.8e-5).
constexpr double kMaxAngleDoubleSum = 1e-4;

struct Case {
    const char* mesh;
    double maxAngle;
};
void PrintTo(const Case& c, std::ostream* os) {
    *os << c.mesh;
}

struct Reference {
    std::string name;
    Mesh mesh;                     // positions, normals, uv0 (glTF convention), indices
    std::vector<glm::vec4> corner; // the crate's tangent per corner
};

struct Reader {
    std::string bytes;
    size_t at = 0;
    template <typename T> T get() {
        T v{};
        if (at + sizeof(T) <= bytes.size()) std::memcpy(&v, bytes.data() + at, sizeof(T));
        at += sizeof(T);
        return v;
    }
};

// The file's layout is described in scripts/mikktspace-reference/src/main.rs.
std::vector<Reference> readReferences() {
    std::ifstream in(std::string(PENUMBRA_TEST_DATA_DIR) + "/tangents/reference.bin", std::ios::binary);
    Reader r{std::string(std::istreambuf_iterator<char>(in), {})};
    std::vector<Reference> refs;
    if (r.bytes.substr(0, 4) != "PTAN") return refs;
    r.at = 4;
    if (r.get<uint32_t>() != 1) return refs;
    const uint32_t count = r.get<uint32_t>();
    for (uint32_t m = 0; m < count && r.at < r.bytes.size(); ++m) {
        Reference ref;
        const uint32_t nameLength = r.get<uint32_t>();
        ref.name = r.bytes.substr(r.at, nameLength);
        r.at += nameLength;
        const uint32_t vertices = r.get<uint32_t>(), indices = r.get<uint32_t>();
        for (uint32_t v = 0; v < vertices; ++v) {
            ref.mesh.positions.push_back(r.get<glm::vec3>());
            ref.mesh.normals.push_back(r.get<glm::vec3>());
            ref.mesh.uv0.push_back(r.get<glm::vec2>());
        }
        for (uint32_t i = 0; i < indices; ++i)
            ref.mesh.indices.push_back(r.get<uint32_t>());
        for (uint32_t i = 0; i < indices; ++i)
            ref.corner.push_back(r.get<glm::vec4>());
        refs.push_back(std::move(ref));
    }
    return r.at == r.bytes.size() ? refs : std::vector<Reference>{};
}

double angleBetween(const glm::vec3& a, const glm::vec3& b) {
    const glm::dvec3 x(a), y(b);
    return std::atan2(glm::length(glm::cross(x, y)), glm::dot(x, y));
}

bool unitAndPerpendicular(const glm::vec3& t, const glm::vec3& n, double tolerance) {
    return std::abs(glm::length(t) - 1.0f) < tolerance && std::abs(glm::dot(t, n)) < tolerance;
}

// Every vertex: a finite unit tangent perpendicular to its normal, w = +-1.
void expectValidFrames(const Mesh& mesh) {
    ASSERT_EQ(mesh.tangents.size(), mesh.positions.size());
    for (size_t v = 0; v < mesh.tangents.size(); ++v) {
        const glm::vec4& t = mesh.tangents[v];
        EXPECT_TRUE(unitAndPerpendicular(glm::vec3(t), mesh.normals[v], 1e-5))
            << "vertex " << v << ": tangent " << t.x << " " << t.y << " " << t.z << ", normal " << mesh.normals[v].x
            << " " << mesh.normals[v].y << " " << mesh.normals[v].z;
        EXPECT_TRUE(t.w == 1.0f || t.w == -1.0f) << "vertex " << v << ": w " << t.w;
    }
}

class MatchesMikktspace : public testing::TestWithParam<Case> {};

TEST_P(MatchesMikktspace, PerCornerAndPerVertex) {
    const std::vector<Reference> refs = readReferences();
    ASSERT_FALSE(refs.empty()) << "tests/data/tangents/reference.bin is missing or damaged";
    const Reference* ref = nullptr;
    for (const Reference& r : refs)
        if (r.name == GetParam().mesh) ref = &r;
    ASSERT_NE(ref, nullptr) << "no mesh '" << GetParam().mesh << "' in reference.bin";
    const double maxAngle = GetParam().maxAngle;
    const Mesh& in = ref->mesh;
    Mesh mesh = in;
    penumbra::gltf::generateTangents(mesh, 0);
    ASSERT_EQ(mesh.indices.size(), in.indices.size());
    expectValidFrames(mesh);

    double worst = 0.0;
    std::set<std::tuple<uint32_t, float, float, float, float>> distinct; // (vertex, reference tangent)
    for (size_t c = 0; c < in.indices.size(); ++c) {
        const uint32_t from = in.indices[c], to = mesh.indices[c];
        ASSERT_LT(to, mesh.positions.size());
        // A split vertex is a copy of the one it came from.
        EXPECT_TRUE(mesh.positions[to] == in.positions[from] && mesh.normals[to] == in.normals[from] &&
                    mesh.uv0[to] == in.uv0[from])
            << "corner " << c << ": vertex " << to << " is not a copy of vertex " << from;
        const glm::vec4& expected = ref->corner[c];
        const glm::vec4& actual = mesh.tangents[to];
        EXPECT_EQ(actual.w, expected.w) << "corner " << c << " (vertex " << from << ")";
        // MikkTSpace leaves some corners without a unit tangent perpendicular to the normal
        // (its default (1, 0, 0) where no triangle gives a direction): Penumbra keeps the
        // part perpendicular to the normal.
        glm::vec3 want(expected);
        const glm::vec3& n = in.normals[from];
        if (!unitAndPerpendicular(want, n, 1e-3)) want = glm::normalize(want - n * glm::dot(n, want));
        const double angle = angleBetween(glm::vec3(actual), want);
        worst = std::max(worst, angle);
        EXPECT_LE(angle, maxAngle) << "corner " << c << " (vertex " << from << "): Penumbra " << actual.x << " "
                                   << actual.y << " " << actual.z << ", mikktspace " << want.x << " " << want.y << " "
                                   << want.z;
        const auto zero = [](float x) { return x == 0.0f ? 0.0f : x; }; // -0 is 0
        distinct.insert({from, zero(expected.x), zero(expected.y), zero(expected.z), expected.w});
    }
    std::set<uint32_t> used(in.indices.begin(), in.indices.end());
    const size_t expectedVertices = distinct.size() + (in.positions.size() - used.size());
    EXPECT_EQ(mesh.positions.size(), expectedVertices) << "one vertex per distinct (vertex, tangent) pair";
    std::printf("[ %s ] %zu corners, max angle %.3g rad (limit %.0e), vertices %zu -> %zu (reference: %zu)\n",
                GetParam().mesh, in.indices.size(), worst, maxAngle, in.positions.size(), mesh.positions.size(),
                expectedVertices);
}

INSTANTIATE_TEST_SUITE_P(Reference, MatchesMikktspace,
                         testing::Values(Case{"uv_sphere", kMaxAngle}, Case{"pole_fan", kMaxAngle},
                                         Case{"pole_fan_large", kMaxAngleDoubleSum}, Case{"mirror_u_grid", kMaxAngle},
                                         Case{"mirror_v_grid", kMaxAngle}, Case{"cylinder", kMaxAngle},
                                         Case{"degenerate", kMaxAngle}, Case{"folded_grid", kMaxAngle},
                                         Case{"perturbed_grid", kMaxAngle}, Case{"unindexed_grid", kMaxAngle}),
                         [](const testing::TestParamInfo<Case>& p) { return std::string(p.param.mesh); });

// A quad and a triangle: the building block of the robustness tests below.
Mesh quad() {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.normals.assign(4, {0, 0, 1});
    m.uv0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

TEST(Tangents, NonFiniteInputGivesValidFrames) {
    const float nan = std::nanf(""), inf = INFINITY;
    for (int c = 0; c < 6; ++c) {
        Mesh m = quad();
        m.positions.push_back({2, 0, 0});
        m.normals.push_back({0, 0, 1});
        m.uv0.push_back({2, 1});
        m.indices.insert(m.indices.end(), {1, 4, 2});
        switch (c) { // one bad value in the mesh
        case 0: m.positions[2].x = nan; break;
        case 1: m.positions[2].y = inf; break;
        case 2: m.uv0[1].x = nan; break;
        case 3: m.uv0[2].y = -inf; break;
        case 4: m.positions[4] = {3e38f, -3e38f, 3e38f}; break;
        default: m.uv0[4] = {1e-30f, 1e30f}; break;
        }
        SCOPED_TRACE("case " + std::to_string(c));
        penumbra::gltf::generateTangents(m, 0);
        expectValidFrames(m);
    }
}

TEST(Tangents, DegenerateTrianglesGiveValidFrames) {
    Mesh m = quad();
    m.positions.insert(m.positions.end(), {{5, 5, 5}, {5, 5, 5}, {5, 5, 5}, {7, 0, 0}, {8, 0, 0}, {9, 0, 0}});
    m.normals.insert(m.normals.end(), {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}});
    m.uv0.insert(m.uv0.end(), {{0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 0}});
    // A point, a line, a triangle reusing one vertex twice, and an unused vertex (9, 0, 0).
    m.indices.insert(m.indices.end(), {4, 5, 6, 7, 8, 0, 1, 1, 2});
    penumbra::gltf::generateTangents(m, 0);
    expectValidFrames(m);
}

// The grouping of many triangles at one vertex is not pair by pair (mikktspace.cpp's
// averageMany), and a flat fan's tangents must still come out exactly as a small fan's.
TEST(Tangents, LargeFanMatchesSmallFan) {
    for (int segments : {12, 300}) {
        Mesh m;
        m.positions.push_back({0, 0, 0});
        m.uv0.push_back({0.5f, 0.5f});
        for (int s = 0; s < segments; ++s) {
            const float phi = 6.2831853f * float(s) / float(segments);
            m.positions.push_back({std::cos(phi), std::sin(phi), 0});
            m.uv0.push_back({0.5f + 0.5f * std::cos(phi), 0.5f - 0.5f * std::sin(phi)});
            m.indices.insert(m.indices.end(), {0, uint32_t(1 + s), uint32_t(1 + (s + 1) % segments)});
        }
        m.normals.assign(m.positions.size(), {0, 0, 1});
        penumbra::gltf::generateTangents(m, 0);
        SCOPED_TRACE(std::to_string(segments) + " segments");
        expectValidFrames(m);
        EXPECT_EQ(m.positions.size(), size_t(segments + 1)) << "a planar mapping splits nothing";
        for (const glm::vec4& t : m.tangents)
            EXPECT_LT(angleBetween(glm::vec3(t), {1, 0, 0}), 1e-5);
    }
}

// Thousands of triangles around one pole whose tangents crowd about two opposite
// directions: past mikktspace.cpp's budget of direction tests the pole is averaged as one
// group, which must still give valid frames (and take linear time).
TEST(Tangents, CrowdedPoleGivesValidFrames) {
    Mesh m;
    m.positions.push_back({0, 1, 0});
    m.uv0.push_back({0.5f, 0.0f});
    const int n = 2000;
    for (int s = 0; s < n; ++s) { // half the ring within 10 degrees of 90, half of 270
        const float phi = (s < n / 2 ? 80.0f : 260.0f) + 20.0f * float(s % (n / 2)) / float(n / 2);
        const float r = phi * 3.14159265f / 180.0f;
        m.positions.push_back({0.3f * std::cos(r), 0.95f, -0.3f * std::sin(r)});
        m.uv0.push_back({float(s) / float(n), 0.1f});
        m.indices.insert(m.indices.end(), {0, uint32_t(1 + s), uint32_t(1 + (s + 1) % n)});
    }
    for (const glm::vec3& p : m.positions)
        m.normals.push_back(glm::normalize(p));
    penumbra::gltf::generateTangents(m, 0);
    expectValidFrames(m);
}

} // namespace
