#include "engine/hair/hair_textures.h"

#include <algorithm>
#include <glm/gtc/packing.hpp>

namespace vkh {

VolumeAtlas uploadVolumeAtlas(Device& dev,
                              const std::vector<const texelgen::FuzzyTexture*>& textures) {
    VolumeAtlas a;
    uint32_t nx = 0, ny = 0, nz = 0;
    for (const texelgen::FuzzyTexture* t : textures)
        nx = std::max(nx, t->nx), ny = std::max(ny, t->ny), nz += t->nz + 2;
    // snorm8 tangents decode exactly as the sampler would (k / 127); halves
    // keep them to 11 bits, below anything shading shows.
    std::vector<uint16_t> packed(size_t(nx) * ny * nz * 4, 0);
    uint32_t z0 = 0;
    for (const texelgen::FuzzyTexture* t : textures) {
        for (uint32_t z = 0; z < t->nz; ++z)
            for (uint32_t y = 0; y < t->ny; ++y)
                for (uint32_t x = 0; x < t->nx; ++x) {
                    size_t src = (size_t(z) * t->ny + y) * t->nx + x;
                    size_t dst = ((size_t(z0 + 1 + z) * ny + y) * nx + x) * 4;
                    // The tangent scaled by its coherence (w): filtered, its
                    // length still says how parallel the hair is there.
                    const float coherence = std::max(0.0f, float(t->tangent[src][3]) / 127.0f);
                    for (int c = 0; c < 3; ++c)
                        packed[dst + size_t(c)] = glm::packHalf1x16(
                            coherence *
                            std::max(-1.0f, float(t->tangent[src][size_t(c)]) / 127.0f));
                    packed[dst + 3] = t->density[src];
                }
        a.slots.push_back({float(t->nx) / float(nx), float(t->ny) / float(ny),
                           float(z0 + 1) / float(nz), float(t->nz) / float(nz)});
        z0 += t->nz + 2;
    }
    a.inverseSize = glm::vec4(1.0f / float(nx), 1.0f / float(ny), 1.0f / float(nz), 0.0f);
    a.image = Image::create(dev, VK_IMAGE_TYPE_3D, {nx, ny, nz}, VK_FORMAT_R16G16B16A16_SFLOAT,
                            VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    uploadImage(dev, a.image, packed.data(), packed.size() * 2);
    a.firstResolution = {textures[0]->nx, textures[0]->ny, textures[0]->nz};
    return a;
}

ShadowTexture uploadShadowTexture(Device& dev, const ShadowVolume* v,
                                  const std::vector<Light>& lights) {
    ShadowTexture s;
    s.present = v && !v->empty();
    std::vector<uint16_t> texels;
    VkExtent3D ext{1, 1, 1};
    if (s.present) {
        ext = {v->nx, v->ny, v->nz};
        texels.reserve(v->light.size() * 4);
        for (const glm::vec4& t : v->light)
            for (int c = 0; c < 4; ++c)
                texels.push_back(texelgen::floatToHalf(t[c]));
        s.worldToGrid = v->worldToGrid();
        s.lights = shadowedLights(lights);
    } else {
        texels.assign(4, texelgen::floatToHalf(1.0f));
    }
    s.image = Image::create(dev, VK_IMAGE_TYPE_3D, ext, VK_FORMAT_R16G16B16A16_SFLOAT,
                            VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    uploadImage(dev, s.image, texels.data(), texels.size() * 2);
    return s;
}

} // namespace vkh
