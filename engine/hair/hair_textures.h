#pragma once
// The textures the hair passes sample, uploaded from the CPU:
//   the fuzzy-texture atlas — every texture of a scene in one RGBA16F 3D
//   image (tangent × coherence in xyz, density in w), since lavapipe has no
//   non-uniform descriptor indexing: stacked in height, in as many columns
//   side by side as the device's largest 3D image needs;
//   the shadow volume — light through hair (engine/light/shadow_volume.h).
//
//   VolumeAtlas atlas = uploadVolumeAtlas(device, {&curly, &straight});
//   u.volumeSlot[i] = atlas.slots[i];
#include "common/result.h"
#include "engine/light/shadow_volume.h"
#include "engine/vk/gpu_resources.h"
#include "texelgen/fuzzy_texture.h"

#include <array>
#include <glm/mat4x4.hpp>
#include <vector>

namespace vkh {

// Where each texture lies in the atlas, in texels: column (x) origins and
// height (z) origins inside a texel of zeros, and the atlas's size.
struct AtlasLayout {
    std::vector<glm::uvec3> origins;
    uint32_t nx = 0, ny = 0, nz = 0;
    uint32_t columnWidth = 0; // texels: the widest texture and a texel of zeros either side
    uint64_t bytes() const { return uint64_t(nx) * ny * nz * 8; } // RGBA16F
};

// The layout for `textures` within a 3D image of at most maxDimension texels
// a side and maxBytes in all; an error saying which limit and what to do.
Result<AtlasLayout> planVolumeAtlas(const std::vector<const texelgen::FuzzyTexture*>& textures,
                                    uint32_t maxDimension, uint64_t maxBytes);

// Writes the atlas `l` plans for `textures` into `out`: RGBA16F texels, x
// fastest, rows and slices `pitch` bytes apart (zero: tightly packed,
// l.bytes() in all); each texel's tangent scaled by its coherence and its
// density, zeros everywhere else. Every texel is written, no padding byte.
void packVolumeAtlas(const std::vector<const texelgen::FuzzyTexture*>& textures,
                     const AtlasLayout& l, void* out, TexelPitch pitch = {});

struct VolumeAtlas {
    Image image;
    std::vector<glm::vec4> slots;                     // FrameUniforms::volumeSlot
    std::vector<glm::vec4> origins;                   // FrameUniforms::volumeOrigin
    glm::vec4 inverseSize{0.0f};                      // FrameUniforms::volumeAtlas
    std::array<uint32_t, 3> firstResolution{0, 0, 0}; // the first texture's (the bare box)
};

// A texel of zeros around each texture; smaller textures sit in the low
// corner of their cell with zeros beyond, which is the sampler's transparent
// border for them too. The layout must fit (HairRenderer::checkVolumes).
VolumeAtlas uploadVolumeAtlas(Device& dev,
                              const std::vector<const texelgen::FuzzyTexture*>& textures);

struct ShadowTexture {
    Image image; // RGBA16F; one white voxel when there is no volume
    glm::mat4 worldToGrid{1.0f};
    bool present = false;
    std::array<int, 2> lights{-1, -1}; // the lights the x and y channels shadow
};

ShadowTexture uploadShadowTexture(Device& dev, const ShadowVolume* volume,
                                  const std::vector<Light>& lights);

} // namespace vkh
