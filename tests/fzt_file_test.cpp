#include "texelgen/baker.h"
#include "texelgen/fzt_file.h"

#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>
#include <zlib.h>

using namespace vkh;
using namespace vkh::texelgen;

namespace {
FuzzyTexture smallTexture() {
    auto r = presetRecipe("wavy");
    r->resolution = {12, 10, 8};
    r->roots.minDistance = 0.1;
    BakeOptions o;
    o.threads = 1;
    return bakeRecipe(*r, o).texture;
}
void put32(std::vector<uint8_t>& b, size_t off, uint32_t v) {
    for (int i = 0; i < 4; ++i)
        b[off + size_t(i)] = uint8_t(v >> (8 * i));
}
// Re-signs the header so a deliberately wrong field reaches its own check.
void resign(std::vector<uint8_t>& b) {
    put32(b, 60, uint32_t(crc32(0, b.data(), 60)));
}
std::string parseError(const std::vector<uint8_t>& b) {
    auto r = parseFzt(b.data(), b.size(), "t.fzt");
    return r ? std::string("(accepted)") : r.error().message;
}
} // namespace

TEST(FztFile, RoundTrip) {
    FuzzyTexture t = smallTexture();
    auto bytes = serializeFzt(t);
    auto back = parseFzt(bytes.data(), bytes.size(), "mem");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->nx, 12u);
    EXPECT_EQ(back->ny, 10u);
    EXPECT_EQ(back->nz, 8u);
    EXPECT_EQ(back->density, t.density);
    EXPECT_EQ(back->tangent, t.tangent);
    EXPECT_EQ(back->provenance, t.provenance);
    EXPECT_EQ(serializeFzt(*back), bytes);
    // Through the file system, atomically.
    auto path = (std::filesystem::temp_directory_path() / "vkhair_roundtrip.fzt").string();
    ASSERT_TRUE(writeFzt(path, t));
    auto f = readFzt(path);
    ASSERT_TRUE(f) << f.error().message;
    EXPECT_EQ(f->density, t.density);
    std::filesystem::remove(path);
}

TEST(FztFile, LayoutIsAlignedAndDocumented) {
    FuzzyTexture t = smallTexture();
    auto bytes = serializeFzt(t);
    FztLayout l = fztLayout(t.nx, t.ny, t.nz, t.provenance.size());
    EXPECT_EQ(l.densityOffset % 16, 0u);
    EXPECT_EQ(l.tangentOffset % 16, 0u);
    EXPECT_EQ(bytes.size(), l.fileBytes);
    // The density block holds the half floats little-endian, x fastest.
    uint16_t first = uint16_t(bytes[l.densityOffset] | bytes[l.densityOffset + 1] << 8);
    EXPECT_EQ(first, t.density[0]);
    EXPECT_EQ(0, std::memcmp(bytes.data() + 64, t.provenance.data(), t.provenance.size()));
}

TEST(FztFile, EveryClassOfCorruptionIsCaught) {
    const auto good = serializeFzt(smallTexture());
    auto expectError = [&](std::vector<uint8_t> b, const std::string& needle) {
        std::string e = parseError(b);
        EXPECT_NE(e.find(needle), std::string::npos) << "wanted '" << needle << "', got: " << e;
        EXPECT_EQ(e.rfind("t.fzt: byte ", 0), 0u) << e;
    };
    // Truncation anywhere: empty, inside the header, provenance, blocks.
    for (size_t cut :
         {size_t(0), size_t(10), size_t(63), size_t(70), good.size() / 2, good.size() - 1}) {
        std::vector<uint8_t> b(good.begin(), good.begin() + long(cut));
        std::string e = parseError(b);
        EXPECT_NE(e.find("truncated"), std::string::npos) << cut << ": " << e;
    }
    auto b = good;
    b[1] = 'X';
    expectError(b, "bad magic");
    b = good;
    put32(b, 8, 2);
    expectError(b, "unsupported version 2");
    b = good;
    b[20] ^= 1; // a header field without re-signing
    expectError(b, "header checksum mismatch");
    b = good;
    put32(b, 16, 0);
    resign(b);
    expectError(b, "resolution x = 0");
    b = good;
    put32(b, 24, 513);
    resign(b);
    expectError(b, "resolution z = 513");
    b = good;
    put32(b, 28, 97);
    resign(b);
    expectError(b, "density format 97");
    b = good;
    put32(b, 36, 1u << 30);
    resign(b);
    expectError(b, "16 MiB");
    b = good;
    put32(b, 40, 128);
    resign(b);
    expectError(b, "density offset");
    b = good;
    // A huge (but valid) resolution that the file cannot hold: rejected as
    // truncated before anything is allocated.
    put32(b, 16, 512), put32(b, 20, 512), put32(b, 24, 512);
    {
        FztLayout l = fztLayout(512, 512, 512, b[36] | b[37] << 8);
        for (int i = 0; i < 8; ++i) {
            b[40 + size_t(i)] = uint8_t(l.densityOffset >> (8 * i));
            b[48 + size_t(i)] = uint8_t(l.tangentOffset >> (8 * i));
        }
    }
    resign(b);
    expectError(b, "truncated");
    b = good;
    b[good.size() / 2] ^= 0x40; // payload bit flip
    expectError(b, "payload checksum mismatch");
    b = good;
    b.push_back(0);
    expectError(b, "unexpected bytes");
}

TEST(FztFile, MissingFileAndDirectory) {
    auto r = readFzt("/nonexistent/x.fzt");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("no such file"), std::string::npos);
    auto d = readFzt(std::filesystem::temp_directory_path().string());
    ASSERT_FALSE(d);
}
