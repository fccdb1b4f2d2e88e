// glTF loader on damaged and hostile files: each must fail with one line that names the
// file and the problem, without crashing, reading out of bounds or allocating gigabytes
// (the asan preset runs these too), and quickly.
#include <algorithm>
#include <chrono>

#include "penumbra/image_io.h"

#include "gltf_test_util.h"

using namespace gltftest;

namespace {

// Loads `content` as `name` and expects one error line naming the file and `problem`.
void expectError(const std::string& name, const std::string& content, const std::string& problem) {
    const auto start = std::chrono::steady_clock::now();
    auto s = load(name, content);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_FALSE(s) << name << " loaded";
    const std::string& msg = s.error().message;
    EXPECT_EQ(s.error().kind, penumbra::ErrorKind::BadInput);
    EXPECT_NE(msg.find(fs::path(name).filename().string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(problem), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_LT(seconds, 5.0) << msg;
}

// A triangle whose POSITION accessor is described by `accessor` over a 36-byte view.
std::string positionsDoc(const std::string& accessor, const std::string& view = "") {
    Doc d;
    d.view(triangle());
    if (!view.empty()) d.views[0] = view;
    d.accessors.push_back(accessor);
    return d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],") + kOneNode);
}

} // namespace

TEST(GltfBadInput, TruncatedJson) {
    const std::string doc = triangleDoc();
    expectError("truncated.gltf", doc.substr(0, doc.size() / 2), "truncated.gltf: ");
}

TEST(GltfBadInput, EmptyFile) {
    expectError("empty.gltf", "", "file is empty");
}

TEST(GltfBadInput, MissingMainFile) {
    auto s = penumbra::loadGltf(scratch("does-not-exist.gltf"));
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("does-not-exist.gltf: file not found"), std::string::npos);
}

TEST(GltfBadInput, GlbHeaderLiesAboutLength) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    std::string g =
        glb(d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],") + kOneNode, ""),
            d.bin);
    expectError("truncated.glb", g.substr(0, g.size() - 16), "truncated");
    // A BIN chunk whose length runs past the declared total.
    const uint32_t lie = 4096;
    const size_t binHeader = g.size() - d.bin.size() - 8;
    std::memcpy(&g[binHeader], &lie, 4);
    expectError("bin_chunk.glb", g, "BIN chunk of 4096 bytes exceeds");
    expectError("short.glb", "glTF\2\0\0\0", "shorter than its 20-byte header");
}

TEST(GltfBadInput, AccessorIndexOutOfRange) {
    expectError("accessor_index.gltf",
                triangleDoc().replace(triangleDoc().find("\"POSITION\":0"), 12, "\"POSITION\":99"),
                "accessor 99 does not exist");
}

TEST(GltfBadInput, AccessorCountOverflow) {
    expectError("count_overflow.gltf",
                positionsDoc("{\"bufferView\":0,\"componentType\":5126,\"count\":4294967295,\"type\":\"VEC3\"}"),
                "accessor 0 (POSITION): offset 0 + count 4294967295 x stride 12 exceeds buffer view 0 (36 bytes)");
}

TEST(GltfBadInput, HugeCountsDoNotAllocate) {
    // 2^62 elements would overflow 64-bit arithmetic if multiplied unchecked.
    expectError(
        "huge_count.gltf",
        positionsDoc("{\"bufferView\":0,\"componentType\":5126,\"count\":4611686018427387904,\"type\":\"VEC3\"}"),
        "exceeds buffer view 0");
    // An offset near 2^64 must not wrap around when added to the span.
    expectError("huge_offset.gltf",
                positionsDoc("{\"bufferView\":0,\"byteOffset\":18446744073709551600,\"componentType\":5126,"
                             "\"count\":3,\"type\":\"VEC3\"}"),
                "exceeds buffer view 0");
    expectError("huge_zero_count.gltf", positionsDoc("{\"componentType\":5126,\"count\":4000000000,\"type\":\"VEC3\"}"),
                "without a buffer view, over the limit zero-elements = 16777216");
    // A buffer declaring a terabyte but holding 36 bytes.
    std::string doc = triangleDoc();
    doc.replace(doc.find("\"byteLength\":36"), 15, "\"byteLength\":1000000000000");
    expectError("huge_buffer.gltf", doc, "huge_buffer.gltf: ");
}

TEST(GltfBadInput, StrideSmallerThanElement) {
    expectError("stride.gltf",
                positionsDoc("{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"}",
                             "{\"buffer\":0,\"byteLength\":36,\"byteStride\":8}"),
                "byteStride 8 of buffer view 0 is smaller than the element (12 bytes)");
}

TEST(GltfBadInput, AccessorExceedsBufferView) {
    expectError(
        "accessor_range.gltf",
        positionsDoc("{\"bufferView\":0,\"byteOffset\":4,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"}"),
        "offset 4 + count 3 x stride 12 exceeds buffer view 0 (36 bytes)");
    expectError("view_range.gltf",
                positionsDoc("{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"}",
                             "{\"buffer\":0,\"byteOffset\":8,\"byteLength\":36}"),
                "buffer view 0: offset 8 + length 36 exceeds buffer 0 (36 bytes)");
}

TEST(GltfBadInput, WrongAccessorType) {
    expectError("wrong_type.gltf",
                positionsDoc("{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"}"),
                "type VEC2 is not allowed for POSITION");
}

TEST(GltfBadInput, IndexOutOfVertexRange) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    d.add(std::vector<uint16_t>{0, 1, 7}, kU16, "SCALAR", 1);
    expectError("index_range.gltf",
                d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],") +
                       kOneNode),
                "index 7 at position 2 is out of range (3 vertices)");
}

TEST(GltfBadInput, MissingExternalFile) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    expectError("missing_bin.gltf",
                d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],") + kOneNode,
                       "nothing-here.bin"),
                "URI 'nothing-here.bin': file not found");
    // An image that cannot be read is an error too, not a silently blank texture.
    expectError("missing_png.gltf",
                triangleDoc(",\"material\":0", ",\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":"
                                               "{\"index\":0}}}],\"textures\":[{\"source\":0}],"
                                               "\"images\":[{\"uri\":\"gone.png\"}]"),
                "URI 'gone.png': file not found");
}

TEST(GltfBadInput, AbsoluteAndParentUrisRefused) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    writeFile("outside.bin", d.bin); // exists, one folder up from the files below
    const std::string rest =
        std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],") + kOneNode;
    expectError("sub/absolute.gltf", d.json(rest, scratch("outside.bin").c_str()), "is absolute");
    expectError("sub/parent.gltf", d.json(rest, "../outside.bin"), "contains '..'");
    expectError("sub/encoded_parent.gltf", d.json(rest, "%2e%2e/outside.bin"), "contains '..'");
    expectError("sub/scheme.gltf", d.json(rest, "file:///etc/passwd"), "scheme");
}

TEST(GltfBadInput, NodeCycleAndDepth) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    const std::string mesh = "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],";
    expectError(
        "cycle.gltf",
        d.json(mesh + "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"children\":[1]},{\"mesh\":0,\"children\":[0]}]"),
        "the hierarchy has a cycle");
    std::string nodes;
    for (int i = 0; i < 300; ++i)
        nodes += std::string(i ? "," : "") + "{\"children\":[" + std::to_string(i + 1) + "]}";
    expectError("deep.gltf", d.json(mesh + "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[" + nodes + ",{\"mesh\":0}]"),
                "hierarchy depth over the limit node-depth = 256");
}

TEST(GltfBadInput, NonTriangleModeNamesTheMesh) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    expectError("lines.gltf",
                d.json(std::string("\"meshes\":[{\"name\":\"wire\",\"primitives\":[{\"attributes\":{\"POSITION\":0},"
                                   "\"mode\":1}]}],") +
                       kOneNode),
                "mesh 0 'wire' primitive 0: LINES is not supported");
}

TEST(GltfBadInput, ImageBufferViewOutOfRange) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    d.views.push_back("{\"buffer\":0,\"byteOffset\":1000000,\"byteLength\":64}");
    expectError("image_view.gltf",
                d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],") + kOneNode +
                       ",\"images\":[{\"bufferView\":1,\"mimeType\":\"image/png\"}]"),
                "buffer view 1: offset 1000000 + length 64 exceeds buffer 0 (36 bytes)");
}

// A triangle whose POSITION accessor is sparse: `sparse` is the sparse object's members.
std::string sparseDoc(const std::string& sparse) {
    Doc d;
    d.view(triangle());                           // view 0: the base
    d.view(std::vector<uint32_t>{0, 2});          // view 1: two indices
    d.view(std::vector<float>{5, 5, 5, 7, 7, 7}); // view 2: two values
    d.view(std::vector<uint32_t>{2, 1});          // view 3: decreasing indices
    d.view(std::vector<uint32_t>{0, 3});          // view 4: an index past the count
    d.accessor(0, kF32, 3, "VEC3", ",\"sparse\":{" + sparse + "}");
    return d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],") + kOneNode);
}

TEST(GltfBadInput, BrokenSparseAccessors) {
    const std::string values = ",\"values\":{\"bufferView\":2}";
    expectError("sparse_count.gltf",
                sparseDoc("\"count\":4,\"indices\":{\"bufferView\":1,\"componentType\":5125}" + values),
                "accessor 0 (POSITION): sparse count 4 is not in 1..3");
    expectError("sparse_zero.gltf",
                sparseDoc("\"count\":0,\"indices\":{\"bufferView\":1,\"componentType\":5125}" + values),
                "sparse count 0 is not in 1..3");
    expectError("sparse_order.gltf",
                sparseDoc("\"count\":2,\"indices\":{\"bufferView\":3,\"componentType\":5125}" + values),
                "sparse indices do not increase strictly (2 then 1)");
    expectError("sparse_range.gltf",
                sparseDoc("\"count\":2,\"indices\":{\"bufferView\":4,\"componentType\":5125}" + values),
                "sparse index 3 is not below the count 3");
    expectError("sparse_type.gltf",
                sparseDoc("\"count\":2,\"indices\":{\"bufferView\":1,\"componentType\":5126}" + values),
                "sparse indices are FLOAT, not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    expectError("sparse_values.gltf",
                sparseDoc("\"count\":2,\"indices\":{\"bufferView\":1,\"componentType\":5125},"
                          "\"values\":{\"bufferView\":2,\"byteOffset\":12}"),
                "sparse values: offset 12 + 24 bytes exceeds buffer view 2 (24 bytes)");
    expectError("sparse_view.gltf",
                sparseDoc("\"count\":2,\"indices\":{\"bufferView\":9,\"componentType\":5125}" + values),
                "buffer view 9 does not exist");
}

TEST(GltfBadInput, NonFinitePositionsNameTheVertex) {
    Doc d;
    d.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, std::nanf(""), 0}, kF32, "VEC3", 3);
    expectError("nan_position.gltf",
                d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],") + kOneNode),
                "POSITION 2 is not finite");
}

TEST(GltfBadInput, GarbageImage) {
    expectError("garbage_image.gltf",
                triangleDoc("", ",\"images\":[{\"uri\":\"data:image/png;base64," + base64("not a png at all") + "\"}]"),
                "image 0: cannot decode");
}

TEST(GltfBadInput, InfiniteTransformIsRefused) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    const std::string mesh = "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],";
    // A number JSON cannot hold as a double, and two finite scales whose product is not a float.
    expectError("inf_number.gltf",
                d.json(mesh + "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0,\"translation\":[0,1e400,0]}]"),
                "number overflow");
    expectError("inf_product.gltf",
                d.json(mesh + "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"children\":[1],\"scale\":[1e30,1e30,1e30]},"
                              "{\"mesh\":0,\"scale\":[1e30,1e30,1e30]}]"),
                "not finite");
}

TEST(GltfBadInput, WrongMagicIsNotABinaryFile) {
    expectError("wrong_magic.glb", "glTX" + std::string(40, '\0'), "wrong_magic.glb");
}

// Every limit is named in the error that hits it, and raising it lets the file load.
TEST(GltfLimits, EachLimitNamesItselfAndCanBeRaised) {
    using penumbra::GltfLimits;
    const fs::path file = writeFile("limits.gltf", triangleDoc());
    struct Case {
        const char* name;
        uint64_t low;
    };
    for (const Case& c : {Case{"file-bytes", 64}, Case{"data-uri-bytes", 16}, Case{"triangles", 0}}) {
        GltfLimits limits;
        if (c.low)
            ASSERT_TRUE(limits.set(c.name, c.low).ok());
        else
            limits.triangles = 0; // a file with one triangle is over a limit of none
        auto s = penumbra::loadGltf(file, limits);
        ASSERT_FALSE(s.ok()) << c.name;
        EXPECT_NE(s.error().message.find(std::string("over the limit ") + c.name), std::string::npos)
            << s.error().message;
        EXPECT_NE(s.error().message.find(std::string("--limit ") + c.name + "=N"), std::string::npos);
    }
    EXPECT_TRUE(penumbra::loadGltf(file).ok());
    GltfLimits limits;
    EXPECT_FALSE(limits.set("no-such-limit", 1).ok());
    EXPECT_FALSE(limits.set("node-depth", GltfLimits::kMaxNodeDepth + 1).ok());
    EXPECT_FALSE(limits.set("file-bytes", 0).ok());
    EXPECT_EQ(GltfLimits::names().size(), 7u);

    // A 4x4 PNG over image-side 2 and image-pixels 8.
    penumbra::Image8 texels(4, 4);
    std::fill(texels.pixels.begin(), texels.pixels.end(), uint8_t(200));
    ASSERT_TRUE(penumbra::writePng(scratch("limits4.png"), texels).ok());
    const std::string png = gltftest::readFile(scratch("limits4.png"));
    {
        const fs::path textured =
            writeFile("limits_image.gltf",
                      triangleDoc("", ",\"images\":[{\"uri\":\"data:image/png;base64," + base64(png) + "\"}]"));
        GltfLimits side;
        ASSERT_TRUE(side.set("image-side", 2).ok());
        auto s = penumbra::loadGltf(textured, side);
        ASSERT_FALSE(s.ok());
        EXPECT_NE(s.error().message.find("over the limit image-side = 2"), std::string::npos) << s.error().message;
        EXPECT_TRUE(penumbra::loadGltf(textured).ok());
    }
}

TEST(GltfLimits, UrisOutsideTheFolderOnlyWhenAllowed) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    writeFile("outside_ok.bin", d.bin);
    const std::string rest =
        std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],") + kOneNode;
    const fs::path parent = writeFile("sub/parent_ok.gltf", d.json(rest, "../outside_ok.bin"));
    const fs::path absolute = writeFile("sub/absolute_ok.gltf", d.json(rest, scratch("outside_ok.bin").c_str()));
    const fs::path scheme = writeFile("sub/scheme_ok.gltf", d.json(rest, "file:///etc/passwd"));
    penumbra::GltfLimits allow;
    allow.urisOutsideFolder = true;
    EXPECT_FALSE(penumbra::loadGltf(parent).ok());
    auto p = penumbra::loadGltf(parent, allow);
    EXPECT_TRUE(p.ok()) << p.error().message;
    auto a = penumbra::loadGltf(absolute, allow);
    EXPECT_TRUE(a.ok()) << a.error().message;
    auto sc = penumbra::loadGltf(scheme, allow);
    ASSERT_FALSE(sc.ok());
    EXPECT_NE(sc.error().message.find("scheme"), std::string::npos) << sc.error().message;
}
