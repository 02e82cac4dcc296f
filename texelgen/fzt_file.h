#pragma once
// The .fzt file format (docs/fzt-format.md): a 64-byte little-endian header,
// the provenance JSON, then the density and tangent blocks exactly as the GPU
// uploads them, each 16-byte aligned, and CRC-32 checksums over header and
// payload.
//
// The reader rejects anything malformed, truncated or corrupt with an error
// naming the file, the byte offset and what is wrong; it checks the header
// against the file's real size before allocating, so it never allocates more
// than the file's size justifies.
//
//   VKH_TRY(writeFzt("out.fzt", tex));       // atomic
//   auto t = readFzt("out.fzt");             // Result<FuzzyTexture>
#include "common/result.h"
#include "texelgen/fuzzy_texture.h"

#include <cstdint>
#include <string>
#include <vector>

namespace vkh::texelgen {

constexpr uint32_t kFztVersion = 1;
constexpr uint32_t kFztHeaderBytes = 64;
constexpr uint32_t kFztMaxProvenanceBytes = 16u << 20;

struct FztLayout {
    uint64_t provenanceOffset = kFztHeaderBytes;
    uint64_t densityOffset = 0;
    uint64_t tangentOffset = 0;
    uint64_t fileBytes = 0;
};
FztLayout fztLayout(uint32_t nx, uint32_t ny, uint32_t nz, uint64_t provenanceBytes);

std::vector<uint8_t> serializeFzt(const FuzzyTexture& t);
Result<FuzzyTexture> parseFzt(const uint8_t* data, size_t size, const std::string& name);
Status writeFzt(const std::string& path, const FuzzyTexture& t);
Result<FuzzyTexture> readFzt(const std::string& path);

} // namespace vkh::texelgen
