#include "texelgen/fzt_file.h"

#include "common/atomic_file.h"
#include "texelgen/recipe.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <zlib.h>

namespace vkh::texelgen {
namespace {

constexpr uint8_t kMagic[8] = {0x89, 'F', 'Z', 'T', '\r', '\n', 0x1a, '\n'};

// Header field offsets (docs/fzt-format.md).
enum : uint32_t {
    kOffVersion = 8,
    kOffHeaderBytes = 12,
    kOffNx = 16,
    kOffNy = 20,
    kOffNz = 24,
    kOffDensityFormat = 28,
    kOffTangentFormat = 32,
    kOffProvenanceBytes = 36,
    kOffDensityOffset = 40,
    kOffTangentOffset = 48,
    kOffPayloadCrc = 56,
    kOffHeaderCrc = 60,
};

void put32(uint8_t* p, uint32_t v) {
    for (int i = 0; i < 4; ++i)
        p[i] = uint8_t(v >> (8 * i));
}
void put64(uint8_t* p, uint64_t v) {
    for (int i = 0; i < 8; ++i)
        p[i] = uint8_t(v >> (8 * i));
}
uint32_t get32(const uint8_t* p) {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
        v |= uint32_t(p[i]) << (8 * i);
    return v;
}
uint64_t get64(const uint8_t* p) {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i)
        v |= uint64_t(p[i]) << (8 * i);
    return v;
}
uint64_t align16(uint64_t v) {
    return (v + 15) & ~uint64_t(15);
}

uint32_t crc(const uint8_t* p, uint64_t n) {
    uLong c = crc32(0L, Z_NULL, 0);
    while (n > 0) { // zlib takes uInt lengths
        uInt chunk = n > (1u << 30) ? (1u << 30) : uInt(n);
        c = crc32(c, p, chunk);
        p += chunk;
        n -= chunk;
    }
    return uint32_t(c);
}

std::string hex32(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%08x", v);
    return b;
}

} // namespace

FztLayout fztLayout(uint32_t nx, uint32_t ny, uint32_t nz, uint64_t provenanceBytes) {
    FztLayout l;
    uint64_t cells = uint64_t(nx) * ny * nz;
    l.densityOffset = align16(l.provenanceOffset + provenanceBytes);
    l.tangentOffset = align16(l.densityOffset + cells * 2);
    l.fileBytes = l.tangentOffset + cells * 4;
    return l;
}

std::vector<uint8_t> serializeFzt(const FuzzyTexture& t) {
    FztLayout l = fztLayout(t.nx, t.ny, t.nz, t.provenance.size());
    std::vector<uint8_t> out(l.fileBytes, 0);
    uint8_t* h = out.data();
    std::memcpy(h, kMagic, 8);
    put32(h + kOffVersion, kFztVersion);
    put32(h + kOffHeaderBytes, kFztHeaderBytes);
    put32(h + kOffNx, t.nx);
    put32(h + kOffNy, t.ny);
    put32(h + kOffNz, t.nz);
    put32(h + kOffDensityFormat, kVkFormatR16Sfloat);
    put32(h + kOffTangentFormat, kVkFormatR8G8B8A8Snorm);
    put32(h + kOffProvenanceBytes, uint32_t(t.provenance.size()));
    put64(h + kOffDensityOffset, l.densityOffset);
    put64(h + kOffTangentOffset, l.tangentOffset);
    std::memcpy(h + l.provenanceOffset, t.provenance.data(), t.provenance.size());
    uint8_t* d = h + l.densityOffset;
    for (size_t i = 0; i < t.density.size(); ++i) {
        d[2 * i] = uint8_t(t.density[i]);
        d[2 * i + 1] = uint8_t(t.density[i] >> 8);
    }
    std::memcpy(h + l.tangentOffset, t.tangent.data(), t.tangent.size() * 4);
    put32(h + kOffPayloadCrc, crc(h + kFztHeaderBytes, l.fileBytes - kFztHeaderBytes));
    put32(h + kOffHeaderCrc, crc(h, kOffHeaderCrc));
    return out;
}

Result<FuzzyTexture> parseFzt(const uint8_t* data, size_t size, const std::string& name) {
    auto fail = [&](uint64_t offset, const std::string& what) -> Error {
        return makeError(name, ": byte ", offset, ": ", what);
    };
    if (size < kFztHeaderBytes)
        return fail(size, "truncated: file has " + std::to_string(size) +
                              " bytes, the header alone needs 64");
    if (std::memcmp(data, kMagic, 8) != 0)
        return fail(0, "not a .fzt file (bad magic number)");
    uint32_t version = get32(data + kOffVersion);
    if (version != kFztVersion)
        return fail(kOffVersion, "unsupported version " + std::to_string(version) +
                                     " (this reader knows version 1)");
    uint32_t headerCrc = get32(data + kOffHeaderCrc);
    if (crc(data, kOffHeaderCrc) != headerCrc)
        return fail(kOffHeaderCrc, "header checksum mismatch: header is corrupt (stored " +
                                       hex32(headerCrc) + ", computed " +
                                       hex32(crc(data, kOffHeaderCrc)) + ")");
    if (uint32_t hb = get32(data + kOffHeaderBytes); hb != kFztHeaderBytes)
        return fail(kOffHeaderBytes, "header size " + std::to_string(hb) + ", expected 64");
    FuzzyTexture t;
    t.nx = get32(data + kOffNx), t.ny = get32(data + kOffNy), t.nz = get32(data + kOffNz);
    const uint32_t dims[3] = {t.nx, t.ny, t.nz};
    for (int a = 0; a < 3; ++a)
        if (dims[a] < 1 || dims[a] > kMaxResolution)
            return fail(kOffNx + 4u * uint32_t(a), std::string("resolution ") + "xyz"[a] + " = " +
                                                       std::to_string(dims[a]) +
                                                       " is outside [1, 512]");
    if (uint32_t f = get32(data + kOffDensityFormat); f != kVkFormatR16Sfloat)
        return fail(kOffDensityFormat, "density format " + std::to_string(f) +
                                           " unsupported (expected 76, R16_SFLOAT)");
    if (uint32_t f = get32(data + kOffTangentFormat); f != kVkFormatR8G8B8A8Snorm)
        return fail(kOffTangentFormat, "tangent format " + std::to_string(f) +
                                           " unsupported (expected 38, R8G8B8A8_SNORM)");
    uint32_t provBytes = get32(data + kOffProvenanceBytes);
    if (provBytes > kFztMaxProvenanceBytes)
        return fail(kOffProvenanceBytes,
                    "provenance size " + std::to_string(provBytes) + " exceeds the 16 MiB limit");
    FztLayout l = fztLayout(t.nx, t.ny, t.nz, provBytes);
    if (get64(data + kOffDensityOffset) != l.densityOffset)
        return fail(kOffDensityOffset, "density offset " +
                                           std::to_string(get64(data + kOffDensityOffset)) +
                                           ", expected " + std::to_string(l.densityOffset));
    if (get64(data + kOffTangentOffset) != l.tangentOffset)
        return fail(kOffTangentOffset, "tangent offset " +
                                           std::to_string(get64(data + kOffTangentOffset)) +
                                           ", expected " + std::to_string(l.tangentOffset));
    if (size < l.fileBytes) {
        const char* part = size < l.densityOffset   ? "provenance"
                           : size < l.tangentOffset ? "density block"
                                                    : "tangent block";
        return fail(size, "truncated in the " + std::string(part) + ": file has " +
                              std::to_string(size) + " bytes, header describes " +
                              std::to_string(l.fileBytes));
    }
    if (size > l.fileBytes)
        return fail(l.fileBytes, std::to_string(size - l.fileBytes) +
                                     " unexpected bytes after the tangent block");
    uint32_t payloadCrc = get32(data + kOffPayloadCrc);
    uint32_t actual = crc(data + kFztHeaderBytes, l.fileBytes - kFztHeaderBytes);
    if (actual != payloadCrc)
        return fail(kFztHeaderBytes, "payload checksum mismatch: data is corrupt (stored " +
                                         hex32(payloadCrc) + ", computed " + hex32(actual) + ")");
    // Everything checks out; allocation is now bounded by the real file size.
    t.provenance.assign(reinterpret_cast<const char*>(data + l.provenanceOffset), provBytes);
    const uint64_t cells = t.cells();
    t.density.resize(cells);
    const uint8_t* d = data + l.densityOffset;
    for (uint64_t i = 0; i < cells; ++i)
        t.density[i] = uint16_t(d[2 * i] | (d[2 * i + 1] << 8));
    t.tangent.resize(cells);
    std::memcpy(t.tangent.data(), data + l.tangentOffset, cells * 4);
    return t;
}

Status writeFzt(const std::string& path, const FuzzyTexture& t) {
    std::vector<uint8_t> bytes = serializeFzt(t);
    return writeFileAtomic(path, bytes);
}

Result<FuzzyTexture> readFzt(const std::string& path) {
    // The largest valid file: 512³ texels of 6 bytes plus the provenance limit.
    auto bytes = readFileBytes(path, fztLayout(512, 512, 512, kFztMaxProvenanceBytes).fileBytes,
                               ".fzt file");
    if (!bytes)
        return bytes.error();
    return parseFzt(bytes->data(), bytes->size(), path);
}

} // namespace vkh::texelgen
