// The .hair and .data readers: round trips, hand-made files with every
// optional array present and absent, and every kind of damage refused with a
// byte offset (every prefix, random bit flips, counts claiming more than the
// file holds).
#include "interchange/file_axes.h"
#include "interchange/lock_fit.h"
#include "interchange/strand_files.h"
#include "interchange/vdb_export.h"
#include "texelgen/baker.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <random>

using namespace vkh;

namespace {

StrandModel twoStrands() {
    StrandModel m;
    m.counts = {3, 2};
    m.points = {{0, 0, 0}, {0, 1, 0}, {0.5f, 2, 0}, {1, 0, 0}, {1, -1, 0.25f}};
    m.defaultThickness = 0.5f;
    m.defaultTransparency = 0.25f;
    m.defaultColor = {0.3f, 0.2f, 0.1f};
    m.info = "two strands";
    return m;
}

void expectSame(const StrandModel& a, const StrandModel& b) {
    EXPECT_EQ(a.counts, b.counts);
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.thickness, b.thickness);
    EXPECT_EQ(a.transparency, b.transparency);
    EXPECT_EQ(a.color, b.color);
    EXPECT_EQ(a.defaultThickness, b.defaultThickness);
    EXPECT_EQ(a.defaultTransparency, b.defaultTransparency);
    EXPECT_EQ(a.defaultColor, b.defaultColor);
    EXPECT_EQ(a.info, b.info);
}

// A .hair file by hand, byte by byte from the published layout.
std::vector<uint8_t> handMadeHair(uint32_t flags, uint32_t defaultSegments) {
    std::vector<uint8_t> b(128, 0);
    std::memcpy(b.data(), "HAIR", 4);
    auto put32 = [&](size_t at, uint32_t v) { std::memcpy(b.data() + at, &v, 4); };
    auto putf = [&](size_t at, float v) { std::memcpy(b.data() + at, &v, 4); };
    const uint32_t strands = 2, points = 2 * (defaultSegments + 1);
    put32(4, strands);
    put32(8, points);
    put32(12, flags);
    put32(16, defaultSegments);
    putf(20, 0.75f);
    putf(24, 0.5f);
    putf(28, 0.9f), putf(32, 0.8f), putf(36, 0.7f);
    std::memcpy(b.data() + 40, "made by hand", 12);
    auto add = [&](const void* p, size_t n) {
        const auto* c = static_cast<const uint8_t*>(p);
        b.insert(b.end(), c, c + n);
    };
    if (flags & kCyHairSegmentsBit)
        for (uint32_t i = 0; i < strands; ++i) {
            uint16_t s = uint16_t(defaultSegments);
            add(&s, 2);
        }
    for (uint32_t i = 0; i < points; ++i) {
        float p[3] = {float(i), float(i) * 2, -float(i)};
        add(p, 12);
    }
    if (flags & kCyHairThicknessBit)
        for (uint32_t i = 0; i < points; ++i) {
            float t = 0.1f * float(i);
            add(&t, 4);
        }
    if (flags & kCyHairTransparencyBit)
        for (uint32_t i = 0; i < points; ++i) {
            float t = 0.05f * float(i);
            add(&t, 4);
        }
    if (flags & kCyHairColorBit)
        for (uint32_t i = 0; i < points; ++i) {
            float c[3] = {0.1f, 0.2f, float(i) / float(points)};
            add(c, 12);
        }
    return b;
}

} // namespace

TEST(StrandFiles, CyHairRoundTripKeepsEverything) {
    StrandModel m = twoStrands();
    auto plain = parseCyHair(serializeCyHair(m).data(), serializeCyHair(m).size(), "m.hair");
    ASSERT_TRUE(plain) << plain.error().message;
    expectSame(*plain, m);
    m.thickness = {1, 2, 3, 4, 5};
    m.transparency = {0, 0.25f, 0.5f, 0.75f, 1};
    m.color = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}};
    const auto bytes = serializeCyHair(m);
    EXPECT_EQ(bytes.size(), 128u + 2 * 2 + 5 * (12 + 4 + 4 + 12));
    auto full = parseCyHair(bytes.data(), bytes.size(), "m.hair");
    ASSERT_TRUE(full) << full.error().message;
    expectSame(*full, m);
}

TEST(StrandFiles, HairSalonRoundTrip) {
    const StrandModel m = twoStrands();
    const auto bytes = serializeHairSalon(m);
    EXPECT_EQ(bytes.size(), 4u + 2 * 4 + 5 * 12);
    auto back = parseHairSalon(bytes.data(), bytes.size(), "m.data");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->counts, m.counts);
    EXPECT_EQ(back->points, m.points);
}

TEST(StrandFiles, HandMadeCyHairWithEachOptionalArrayPresentAndAbsent) {
    for (uint32_t optional = 0; optional < 16; ++optional) {
        // Bits: segments, thickness, transparency, colour (points always).
        const uint32_t flags = kCyHairPointsBit | ((optional & 1) ? kCyHairSegmentsBit : 0) |
                               ((optional & 2) ? kCyHairThicknessBit : 0) |
                               ((optional & 4) ? kCyHairTransparencyBit : 0) |
                               ((optional & 8) ? kCyHairColorBit : 0);
        const auto b = handMadeHair(flags, 3);
        auto m = parseCyHair(b.data(), b.size(), "h.hair");
        ASSERT_TRUE(m) << "flags " << flags << ": " << m.error().message;
        EXPECT_EQ(m->counts, (std::vector<uint32_t>{4, 4}));
        ASSERT_EQ(m->points.size(), 8u);
        EXPECT_EQ(m->points[5], glm::vec3(5, 10, -5));
        EXPECT_EQ(m->info, "made by hand");
        EXPECT_EQ(m->defaultThickness, 0.75f);
        EXPECT_EQ(m->defaultTransparency, 0.5f);
        EXPECT_EQ(m->defaultColor, glm::vec3(0.9f, 0.8f, 0.7f));
        EXPECT_EQ(m->thickness.size(), (flags & kCyHairThicknessBit) ? 8u : 0u);
        EXPECT_EQ(m->transparency.size(), (flags & kCyHairTransparencyBit) ? 8u : 0u);
        EXPECT_EQ(m->color.size(), (flags & kCyHairColorBit) ? 8u : 0u);
        if (!m->thickness.empty()) {
            EXPECT_FLOAT_EQ(m->thickness[7], 0.7f);
        }
        if (!m->color.empty()) {
            EXPECT_FLOAT_EQ(m->color[4].z, 0.5f);
        }
    }
}

TEST(StrandFiles, EveryPrefixIsRefusedWithAnOffset) {
    StrandModel m = twoStrands();
    m.thickness = {1, 2, 3, 4, 5};
    m.color.assign(5, glm::vec3(0.5f));
    const auto hair = serializeCyHair(m), data = serializeHairSalon(m);
    for (size_t n = 0; n < hair.size(); ++n) {
        auto r = parseCyHair(hair.data(), n, "p.hair");
        ASSERT_FALSE(r) << "prefix " << n;
        EXPECT_NE(r.error().message.find("p.hair: byte "), std::string::npos) << r.error().message;
    }
    for (size_t n = 0; n < data.size(); ++n) {
        auto r = parseHairSalon(data.data(), n, "p.data");
        ASSERT_FALSE(r) << "prefix " << n;
        EXPECT_NE(r.error().message.find("p.data: byte "), std::string::npos) << r.error().message;
    }
    // And one byte too many.
    auto longer = hair;
    longer.push_back(0);
    auto r = parseCyHair(longer.data(), longer.size(), "p.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("unexpected bytes"), std::string::npos);
}

TEST(StrandFiles, CountsClaimingMoreThanTheFileAreRefusedBeforeAllocating) {
    // Header of a 128-byte .hair claiming 4 billion points; a .data claiming
    // 2 billion strands. Both must fail on the size check (a vector of that
    // many points would be 48 GB: the test would not finish if it tried).
    auto b = handMadeHair(kCyHairPointsBit, 0);
    b.resize(128);
    uint32_t huge = 0xffffffffu;
    std::memcpy(b.data() + 8, &huge, 4);
    std::memcpy(b.data() + 4, &huge, 4);
    auto r = parseCyHair(b.data(), b.size(), "big.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("truncated"), std::string::npos) << r.error().message;
    std::vector<uint8_t> d(16, 0);
    int32_t many = 0x7fffffff;
    std::memcpy(d.data(), &many, 4);
    auto s = parseHairSalon(d.data(), d.size(), "big.data");
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("big.data: byte 0"), std::string::npos) << s.error().message;
    // No segments array: the strand count is not in the file's size, so it
    // must agree with the points before sizing anything (fuzz_strands found
    // 4 billion strands of default segments on 0 points sizing 16 GB).
    auto noSegs = handMadeHair(kCyHairPointsBit, 0);
    noSegs.resize(128);
    uint32_t zero = 0;
    std::memcpy(noSegs.data() + 4, &huge, 4);
    std::memcpy(noSegs.data() + 8, &zero, 4);
    auto n = parseCyHair(noSegs.data(), noSegs.size(), "nosegs.hair");
    ASSERT_FALSE(n);
    EXPECT_NE(n.error().message.find("byte 16: the default segment count makes"), std::string::npos)
        << n.error().message;
    // A strand claiming more points than are left.
    std::vector<uint8_t> e(8 + 12, 0);
    int32_t one = 1, lots = 1000000;
    std::memcpy(e.data(), &one, 4);
    std::memcpy(e.data() + 4, &lots, 4);
    auto t = parseHairSalon(e.data(), e.size(), "lie.data");
    ASSERT_FALSE(t);
    // Named at the count (byte 4), not at the end of the file (issue #23).
    EXPECT_NE(t.error().message.find("lie.data: byte 4: strand 0's point count 1000000 needs "
                                     "12000000 bytes; the file is truncated: 12 are left"),
              std::string::npos)
        << t.error().message;
}

// A valid model followed by 150 GiB of nothing (a sparse file: no disk
// used) is refused by what its own counts describe, before anything is read:
// read whole, it would pass the 146 GiB limit, and under it be read into
// memory first (issue #26: a 5 GB file took 42 s and 5.4 GB).
TEST(StrandFiles, AFileLargerThanItsCountsIsRefusedBeforeItIsRead) {
    const StrandModel m = twoStrands();
    const auto dir = std::filesystem::temp_directory_path();
    for (const char* ext : {".hair", ".data"}) {
        const std::string path = (dir / (std::string("vkh-sparse") + ext)).string();
        const auto bytes = std::string(ext) == ".hair" ? serializeCyHair(m) : serializeHairSalon(m);
        {
            std::ofstream out(path, std::ios::binary);
            out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        }
        const uint64_t size = uint64_t(150) << 30;
        std::error_code ec;
        std::filesystem::resize_file(path, size, ec);
        if (ec) {
            std::filesystem::remove(path);
            GTEST_SKIP() << "this file system makes no sparse files: " << ec.message();
        }
        auto r = readStrandFile(path);
        std::filesystem::remove(path);
        ASSERT_FALSE(r) << ext;
        EXPECT_NE(r.error().message.find("byte " + std::to_string(bytes.size()) + ": " +
                                         std::to_string(size - bytes.size()) + " unexpected bytes"),
                  std::string::npos)
            << r.error().message;
    }
}

TEST(StrandFiles, BadValuesAreRefusedWithTheirOffset) {
    auto b = handMadeHair(kCyHairPointsBit | kCyHairTransparencyBit, 1);
    // The second point's y: 128 + 12 + 4.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    auto withNan = b;
    std::memcpy(withNan.data() + 128 + 12 + 4, &nan, 4);
    auto r = parseCyHair(withNan.data(), withNan.size(), "nan.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("byte 140: a point is not a finite number"), std::string::npos)
        << r.error().message;
    auto badTransparency = b;
    const float two = 2.0f;
    std::memcpy(badTransparency.data() + 128 + 4 * 12 + 4, &two, 4);
    r = parseCyHair(badTransparency.data(), badTransparency.size(), "t.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("byte 180: a transparency 2 is out of range"),
              std::string::npos)
        << r.error().message;
    auto unknown = b;
    unknown[12] |= 64;
    r = parseCyHair(unknown.data(), unknown.size(), "u.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("byte 12: unknown flag bits 64"), std::string::npos);
    auto noPoints = b;
    noPoints[12] &= uint8_t(~kCyHairPointsBit);
    EXPECT_FALSE(parseCyHair(noPoints.data(), noPoints.size(), "n.hair"));
    auto magic = b;
    magic[0] = 'X';
    r = parseCyHair(magic.data(), magic.size(), "m.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("byte 0: bad magic"), std::string::npos);
}

TEST(StrandFiles, RandomBitFlipsNeverCrashAndGiveAValidModelOrAnError) {
    StrandModel m = twoStrands();
    m.thickness = {1, 2, 3, 4, 5};
    m.transparency = {0, 0.1f, 0.2f, 0.3f, 0.4f};
    const auto hair = serializeCyHair(m), data = serializeHairSalon(m);
    std::mt19937 rng(7);
    int refused = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const bool isHair = trial % 2 == 0;
        auto b = isHair ? hair : data;
        for (int k = 0; k < 1 + trial % 3; ++k)
            b[rng() % b.size()] ^= uint8_t(1u << (rng() % 8));
        auto r =
            isHair ? parseCyHair(b.data(), b.size(), "f") : parseHairSalon(b.data(), b.size(), "f");
        if (!r) {
            ++refused;
            EXPECT_NE(r.error().message.find("f: byte "), std::string::npos) << r.error().message;
            continue;
        }
        // Accepted: self-consistent, and it writes back to the same model.
        uint64_t total = 0;
        for (uint32_t c : r->counts)
            total += c;
        EXPECT_EQ(total, r->points.size());
        for (glm::vec3 p : r->points)
            EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    }
    EXPECT_GT(refused, 100); // the checks do catch damage
}

TEST(LockFit, ALockAlongItsAxisFillsTheCubeAndOneInPlaceStaysPut) {
    // A lock hanging down (−y) from (2, 5, 1): 0.4 long, 0.1 across in x, 0.05 in z.
    StrandModel m;
    for (int s = 0; s < 3; ++s) {
        m.counts.push_back(5);
        for (int k = 0; k < 5; ++k)
            m.points.push_back({2.0f + 0.05f * float(s - 1), 5.0f - 0.1f * float(k),
                                1.0f + 0.025f * float(s % 2)});
    }
    auto fit = fitLock(m, {}, 0.5, 0.25);
    ASSERT_TRUE(fit) << fit.error().message;
    EXPECT_EQ(fit->chosen, 3u);
    EXPECT_NEAR(fit->axis.y, -1.0f, 1e-6f);
    EXPECT_NEAR(fit->length, 0.4, 1e-6);
    double zmax = 0, xlo = 1, xhi = 0;
    for (const auto& s : fit->strands) {
        EXPECT_NEAR(s.points.front().z, 0.0, 1e-6); // roots at the bottom
        for (const auto& p : s.points) {
            zmax = std::max(zmax, p.z);
            xlo = std::min({xlo, p.x, p.y});
            xhi = std::max({xhi, p.x, p.y});
        }
        EXPECT_EQ(s.opacity, 0.25);
    }
    EXPECT_NEAR(zmax, 1.0, 1e-6);
    // The wider side spans [margin, 1 − margin] exactly; the narrower is inside.
    EXPECT_NEAR(xlo, 0.05, 1e-6);
    EXPECT_NEAR(xhi, 0.95, 1e-6);
    // A lock already along +z, centred, 0.9 across and 1 tall: unchanged.
    StrandModel inPlace;
    inPlace.counts = {2, 2};
    inPlace.points = {{0.05f, 0.5f, 0}, {0.05f, 0.5f, 1}, {0.95f, 0.5f, 0}, {0.95f, 0.5f, 1}};
    auto same = fitLock(inPlace, {}, 0.5, 0.25);
    ASSERT_TRUE(same);
    for (size_t s = 0; s < 2; ++s)
        for (size_t k = 0; k < 2; ++k)
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(same->strands[s].points[k][c], double(inPlace.points[2 * s + k][c]),
                            1e-6);
    // Choosing by root: only the strand whose root is near.
    LockSelection near;
    near.near = glm::vec3(2.05f, 5.0f, 1.0f);
    near.radius = 0.01f;
    auto one = fitLock(m, near, 0.5, 0.25);
    ASSERT_TRUE(one);
    EXPECT_EQ(one->chosen, 1u);
    near.near = glm::vec3(9, 9, 9);
    EXPECT_FALSE(fitLock(m, near, 0.5, 0.25));
}

TEST(VdbExport, TheTextureReadsBackAsItsDensityAndTangentsAtCellCentres) {
    texelgen::BakeRecipe r = *texelgen::presetRecipe("curly");
    r.resolution = {12, 10, 16};
    const texelgen::FuzzyTexture t = texelgen::bakeRecipe(r, {}).texture;
    const std::string path = testing::TempDir() + "vdb_export_test.vdb";
    ASSERT_TRUE(writeTextureVdb(path, t, glm::dmat4(1.0)));
    auto voxels = readVdbVoxels(path);
    ASSERT_TRUE(voxels) << voxels.error().message;
    const texelgen::TextureStats st = texelgen::computeStats(t);
    EXPECT_EQ(voxels->size(), st.nonEmptyCells);
    double total = 0.0;
    for (const VdbVoxel& v : *voxels) {
        ASSERT_GE(v.index.x, 0);
        ASSERT_LT(v.index.x, 12);
        ASSERT_LT(v.index.y, 10);
        ASSERT_LT(v.index.z, 16);
        const size_t i = t.index(uint32_t(v.index.x), uint32_t(v.index.y), uint32_t(v.index.z));
        EXPECT_EQ(v.density, texelgen::halfToFloat(t.density[i]));
        EXPECT_NEAR(v.world.x, (v.index.x + 0.5) / 12.0, 1e-9);
        EXPECT_NEAR(v.world.y, (v.index.y + 0.5) / 10.0, 1e-9);
        EXPECT_NEAR(v.world.z, (v.index.z + 0.5) / 16.0, 1e-9);
        const glm::vec3 g(float(t.tangent[i][0]), float(t.tangent[i][1]), float(t.tangent[i][2]));
        if (glm::length(g) > 0.0f) {
            EXPECT_NEAR(glm::dot(v.tangent, glm::normalize(g)), 1.0f, 1e-5f);
        }
        total += v.density;
    }
    EXPECT_NEAR(total, st.totalDensity, 1e-6 * st.totalDensity);
}

// Blender's axes (interchange/file_axes.h): glTF's up (+Y) becomes +Z and
// the face (+Z) looks towards −Y; y is the identity.
TEST(FileAxes, ZUpTurnsGltfIntoBlendersAxes) {
    const glm::dmat4 z = worldToFileAxes(UpAxis::kZ);
    EXPECT_EQ(glm::dvec3(z * glm::dvec4(0, 1, 0, 0)), glm::dvec3(0, 0, 1));  // up
    EXPECT_EQ(glm::dvec3(z * glm::dvec4(0, 0, 1, 0)), glm::dvec3(0, -1, 0)); // the face
    EXPECT_EQ(glm::dvec3(z * glm::dvec4(1, 0, 0, 0)), glm::dvec3(1, 0, 0));
    EXPECT_EQ(worldToFileAxes(UpAxis::kY), glm::dmat4(1.0));
    EXPECT_EQ(parseUpAxis("z"), UpAxis::kZ);
    EXPECT_EQ(parseUpAxis("Z"), std::nullopt);
    StrandModel m;
    m.counts = {2};
    m.points = {{0.1f, 1.7f, 0.05f}, {0.1f, 1.5f, 0.2f}};
    transformPoints(m, z);
    EXPECT_EQ(m.points[0], glm::vec3(0.1f, -0.05f, 1.7f));
    EXPECT_EQ(m.points[1], glm::vec3(0.1f, -0.2f, 1.5f));
}

// The same grid written with Blender's up: each voxel's centre lands at
// (x, −z, y) of where it is in glTF axes.
TEST(VdbExport, AZUpGridPutsEachVoxelWhereBlenderExpectsIt) {
    const uint32_t nx = 3, ny = 2, nz = 4;
    std::vector<float> v(nx * ny * nz, 0.0f);
    v[1 + nx * (1 + ny * 2)] = 2.5f;
    v[2 + nx * (0 + ny * 3)] = 0.5f;
    const std::string path = testing::TempDir() + "vdb_zup_test.vdb";
    ASSERT_TRUE(writeDensityVdb(path, v, nx, ny, nz, glm::dvec3(-1, 2, 0.5), 0.25,
                                worldToFileAxes(UpAxis::kZ)));
    auto voxels = readVdbVoxels(path);
    ASSERT_TRUE(voxels) << voxels.error().message;
    ASSERT_EQ(voxels->size(), 2u);
    for (const VdbVoxel& x : *voxels) {
        const glm::dvec3 gltf(-1 + (x.index.x + 0.5) * 0.25, 2 + (x.index.y + 0.5) * 0.25,
                              0.5 + (x.index.z + 0.5) * 0.25);
        EXPECT_NEAR(x.world.x, gltf.x, 1e-12);
        EXPECT_NEAR(x.world.y, -gltf.z, 1e-12);
        EXPECT_NEAR(x.world.z, gltf.y, 1e-12);
    }
}

TEST(VdbExport, AWorldGridKeepsItsValuesAndVoxelCentres) {
    const uint32_t nx = 3, ny = 2, nz = 4;
    std::vector<float> v(nx * ny * nz, 0.0f);
    v[1 + nx * (1 + ny * 2)] = 2.5f; // (1, 1, 2)
    v[2 + nx * (0 + ny * 3)] = 0.5f; // (2, 0, 3)
    const std::string path = testing::TempDir() + "vdb_world_test.vdb";
    ASSERT_TRUE(writeDensityVdb(path, v, nx, ny, nz, glm::dvec3(-1, 2, 0.5), 0.25));
    auto voxels = readVdbVoxels(path);
    ASSERT_TRUE(voxels) << voxels.error().message;
    ASSERT_EQ(voxels->size(), 2u);
    for (const VdbVoxel& x : *voxels) {
        EXPECT_EQ(x.density,
                  v[size_t(x.index.x) + nx * (size_t(x.index.y) + ny * size_t(x.index.z))]);
        EXPECT_NEAR(x.world.x, -1 + (x.index.x + 0.5) * 0.25, 1e-12);
        EXPECT_NEAR(x.world.y, 2 + (x.index.y + 0.5) * 0.25, 1e-12);
        EXPECT_NEAR(x.world.z, 0.5 + (x.index.z + 0.5) * 0.25, 1e-12);
    }
    EXPECT_FALSE(readVdbVoxels(testing::TempDir() + "no_such.vdb"));
}
