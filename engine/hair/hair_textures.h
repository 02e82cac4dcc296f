#pragma once
// The textures the hair passes sample, uploaded from the CPU:
//   the fuzzy-texture atlas — every texture of a scene stacked in height in
//   one RGBA16F 3D image (tangent × coherence in xyz, density in w), since
//   lavapipe has no non-uniform descriptor indexing;
//   the shadow volume — light through hair (engine/scene/shadow_volume.h).
//
//   VolumeAtlas atlas = uploadVolumeAtlas(device, {&curly, &straight});
//   u.volumeSlot[i] = atlas.slots[i];
#include "engine/scene/shadow_volume.h"
#include "engine/vk/gpu_resources.h"
#include "texelgen/fuzzy_texture.h"

#include <array>
#include <glm/mat4x4.hpp>
#include <vector>

namespace vkh {

struct VolumeAtlas {
    Image image;
    std::vector<glm::vec4> slots;                     // FrameUniforms::volumeSlot
    glm::vec4 inverseSize{0.0f};                      // FrameUniforms::volumeAtlas
    std::array<uint32_t, 3> firstResolution{0, 0, 0}; // the first texture's (the bare box)
};

// A texel of zeros around each texture; smaller textures sit in the low
// corner with zeros beyond, which is the sampler's transparent border for
// them too.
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
