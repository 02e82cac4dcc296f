#pragma once
// Explicit hair strands in and out: Cem Yuksel's `.hair` (cyHair) and
// USC-HairSalon's `.data`, written from their published descriptions.
//
// `.hair`, little-endian: a 128-byte header ("HAIR", strand count, point
// count, a bit field of the arrays present — 1 segments, 2 points,
// 4 thickness, 8 transparency, 16 colour — the default segment count,
// thickness, transparency and colour, 88 bytes of information text), then
// the arrays present in that order: uint16 segments a strand (points =
// segments + 1), float xyz a point, float thickness a point, float
// transparency a point, float rgb a point. An absent array takes the
// header's default.
// `.data`, little-endian: int32 strand count, then per strand an int32 point
// count and that many float xyz (a strand of no points, a root without
// hair, is skipped).
//
// The readers refuse anything malformed with `file: byte N: what`: every size
// is checked against the file's length before anything is allocated (a
// count claiming more than the file holds is an error, never an
// allocation), nothing is read past the end, trailing bytes, unknown flag
// bits and non-finite values are errors.
//
//   auto m = readStrandFile("model.hair");       // Result<StrandModel>, by extension
//   VKH_TRY(writeCyHair("out.hair", *m));         // atomic
#include "common/result.h"

#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace vkh {

struct StrandModel {
    std::vector<uint32_t> counts;  // points of each strand (≥ 1)
    std::vector<glm::vec3> points; // all strands' points, strand after strand
    // Per point; empty: every point takes the default.
    std::vector<float> thickness, transparency;
    std::vector<glm::vec3> color;
    float defaultThickness = 1.0f, defaultTransparency = 0.0f;
    glm::vec3 defaultColor{1.0f};
    std::string info; // the .hair information text (at most 88 bytes)

    size_t strands() const { return counts.size(); }
    // Index of strand i's first point (O(strands): use once per pass).
    std::vector<size_t> firstPoints() const;
};

constexpr uint32_t kCyHairHeaderBytes = 128;
constexpr uint32_t kCyHairSegmentsBit = 1, kCyHairPointsBit = 2, kCyHairThicknessBit = 4,
                   kCyHairTransparencyBit = 8, kCyHairColorBit = 16;

std::vector<uint8_t> serializeCyHair(const StrandModel& m);
Result<StrandModel> parseCyHair(const uint8_t* data, size_t size, const std::string& name);
std::vector<uint8_t> serializeHairSalon(const StrandModel& m);
Result<StrandModel> parseHairSalon(const uint8_t* data, size_t size, const std::string& name);

Status writeCyHair(const std::string& path, const StrandModel& m);
Status writeHairSalon(const std::string& path, const StrandModel& m);
// By extension: .hair or .data.
Result<StrandModel> readStrandFile(const std::string& path);

} // namespace vkh
