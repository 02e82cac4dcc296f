// The glTF reader refuses broken files with a clear error instead of reading
// out of bounds, recursing without end or aborting: each class of broken file
// the robustness issue named, built in memory as a .glb.
#include "engine/geometry/gltf_mesh.h"

#include <cstring>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <vector>

using namespace vkh;

namespace {

// A tetrahedron: positions (48 bytes), normals (48), 12 ushort indices (24).
std::vector<uint8_t> tetraBinary() {
    const float pos[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const float nrm[12] = {-1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const uint16_t idx[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    std::vector<uint8_t> b(120);
    std::memcpy(b.data(), pos, 48);
    std::memcpy(b.data() + 48, nrm, 48);
    std::memcpy(b.data() + 96, idx, 24);
    return b;
}

struct Parts {
    std::string nodes = R"([{"mesh": 0}])";
    std::string sceneNodes = "[0]";
    std::string views = R"([{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                            {"buffer": 0, "byteOffset": 48, "byteLength": 48},
                            {"buffer": 0, "byteOffset": 96, "byteLength": 24}])";
    std::string accessors = R"([
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5123, "count": 12, "type": "SCALAR"}])";
    std::vector<uint8_t> binary = tetraBinary();
};

std::vector<uint8_t> glb(const Parts& p) {
    // (A stream, not operator+: GCC 12 warns falsely about chained string sums.)
    std::ostringstream js;
    js << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": )" << p.sceneNodes
       << R"(}], "nodes": )" << p.nodes
       << R"(, "meshes": [{"name": "tet", "primitives": [{"attributes": {"POSITION": 0,
          "NORMAL": 1}, "indices": 2}]}], "buffers": [{"byteLength": )"
       << p.binary.size() << R"(}], "bufferViews": )" << p.views << R"(, "accessors": )"
       << p.accessors << "}";
    std::string json = js.str();
    while (json.size() % 4)
        json += ' ';
    std::vector<uint8_t> bin = p.binary;
    while (bin.size() % 4)
        bin.push_back(0);
    std::vector<uint8_t> out;
    auto u32 = [&](uint32_t v) {
        for (int i = 0; i < 4; ++i)
            out.push_back(uint8_t(v >> (8 * i)));
    };
    u32(0x46546C67), u32(2), u32(uint32_t(12 + 8 + json.size() + 8 + bin.size()));
    u32(uint32_t(json.size())), u32(0x4E4F534A);
    out.insert(out.end(), json.begin(), json.end());
    u32(uint32_t(bin.size())), u32(0x004E4942);
    out.insert(out.end(), bin.begin(), bin.end());
    return out;
}

std::string errorOf(const Parts& p) {
    auto bytes = glb(p);
    auto m = parseGlb(bytes.data(), bytes.size(), "t.glb");
    return m ? std::string() : m.error().message;
}

} // namespace

TEST(GltfReader, ReadsTheValidTetrahedron) {
    auto bytes = glb(Parts{});
    auto m = parseGlb(bytes.data(), bytes.size(), "t.glb");
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_EQ(m->primitives.size(), 1u);
    EXPECT_EQ(m->primitives[0].positions.size(), 4u);
    EXPECT_EQ(m->primitives[0].triangles(), 4u);
}

TEST(GltfReader, BufferViewPastItsBuffer) {
    Parts p;
    p.views = R"([{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 100, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 96, "byteLength": 24}])";
    EXPECT_NE(errorOf(p).find("lies outside its buffer"), std::string::npos) << errorOf(p);
}

TEST(GltfReader, AccessorPastItsView) {
    Parts p;
    p.accessors = R"([
        {"bufferView": 0, "componentType": 5126, "count": 5, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5123, "count": 12, "type": "SCALAR"}])";
    EXPECT_NE(errorOf(p).find("runs past the end"), std::string::npos) << errorOf(p);
}

TEST(GltfReader, CountThatWouldWrap) {
    Parts p;
    p.accessors = R"([
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5123, "count": 9223372036854775807, "type": "SCALAR"}])";
    EXPECT_FALSE(errorOf(p).empty());
}

TEST(GltfReader, MissingAccessorAndView) {
    Parts p;
    p.accessors = R"([
        {"bufferView": 7, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"}])";
    const std::string e = errorOf(p);
    EXPECT_FALSE(e.empty());
    EXPECT_EQ(e.find("t.glb"), 0u) << e; // names the file
}

TEST(GltfReader, IndicesNotAWholeNumberOfTriangles) {
    Parts p;
    p.accessors = R"([
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5123, "count": 11, "type": "SCALAR"}])";
    EXPECT_NE(errorOf(p).find("not a whole number of triangles"), std::string::npos) << errorOf(p);
}

TEST(GltfReader, IndexOutOfRange) {
    Parts p;
    uint16_t bad = 9;
    std::memcpy(p.binary.data() + 96, &bad, 2);
    EXPECT_NE(errorOf(p).find("out of range"), std::string::npos) << errorOf(p);
}

TEST(GltfReader, NodeCycleAndSharedChild) {
    Parts p;
    p.nodes = R"([{"children": [1]}, {"children": [0], "mesh": 0}])";
    EXPECT_NE(errorOf(p).find("cycle"), std::string::npos) << errorOf(p);
    p.nodes = R"([{"children": [2, 2]}, {"mesh": 0}, {"mesh": 0}])";
    EXPECT_NE(errorOf(p).find("reached twice"), std::string::npos) << errorOf(p);
}

TEST(GltfReader, LongValidChainDoesNotRecurse) {
    Parts p;
    std::ostringstream nodes;
    const int n = 100000;
    nodes << "[";
    for (int i = 0; i + 1 < n; ++i)
        nodes << R"({"children": [)" << i + 1 << "]},";
    nodes << R"({"mesh": 0}])";
    p.nodes = nodes.str();
    const std::string e = errorOf(p);
    EXPECT_TRUE(e.empty()) << e;
}

TEST(GltfReader, DegenerateTransform) {
    Parts p;
    p.nodes = R"([{"mesh": 0, "matrix": [0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,1]}])";
    EXPECT_NE(errorOf(p).find("degenerate"), std::string::npos) << errorOf(p);
}

TEST(GltfReader, GarbageIsRefused) {
    std::vector<uint8_t> junk(64, 0xab);
    auto m = parseGlb(junk.data(), junk.size(), "junk.glb");
    ASSERT_FALSE(m);
    EXPECT_NE(m.error().message.find("junk.glb"), std::string::npos);
}
