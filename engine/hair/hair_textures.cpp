#include "engine/hair/hair_textures.h"

#include "common/check.h"

#include <algorithm>
#include <glm/gtc/packing.hpp>

namespace vkh {

Result<AtlasLayout> planVolumeAtlas(const std::vector<const texelgen::FuzzyTexture*>& textures,
                                    uint32_t maxDimension, uint64_t maxBytes) {
    AtlasLayout l;
    uint32_t cx = 0, cy = 0;
    for (const texelgen::FuzzyTexture* t : textures)
        cx = std::max(cx, t->nx + 2), cy = std::max(cy, t->ny);
    // Columns of cx texels (a texture and a texel of zeros either side), as
    // few as the largest dimension allows and about equally tall: a column
    // filled to the limit before the next begins would make the image that
    // tall (mostly zeros) whatever the textures need.
    uint64_t total = 0;
    for (const texelgen::FuzzyTexture* t : textures) {
        if (t->nz + 2 > maxDimension)
            return makeError("a fuzzy texture ", t->nz,
                             " cells tall does not fit this device's "
                             "largest 3D image (",
                             maxDimension, " texels)");
        total += t->nz + 2;
    }
    uint32_t column = 0, tallest = 0;
    for (uint64_t columns = std::max<uint64_t>(1, (total + maxDimension - 1) / maxDimension);;
         ++columns) {
        const uint64_t target = std::min<uint64_t>(maxDimension, (total + columns - 1) / columns);
        l.origins.clear();
        column = 0, tallest = 0;
        uint32_t z = 0;
        for (const texelgen::FuzzyTexture* t : textures) {
            if (z > 0 && z + t->nz + 2 > target)
                ++column, z = 0;
            l.origins.push_back({column * cx + 1, 0, z + 1});
            z += t->nz + 2;
            tallest = std::max(tallest, z);
        }
        if (tallest <= maxDimension && column < columns)
            break;
    }
    l.nx = (column + 1) * cx, l.ny = cy, l.nz = tallest, l.columnWidth = cx;
    if (l.nx > maxDimension || l.ny > maxDimension)
        return makeError(textures.size(), " fuzzy textures need ", column + 1,
                         " columns of the atlas, wider than this device's largest 3D image (",
                         maxDimension, " texels): use fewer or smaller textures");
    if (l.bytes() > maxBytes)
        return makeError(textures.size(), " fuzzy textures need a ", l.nx, "×", l.ny, "×", l.nz,
                         " atlas of ", (l.bytes() + (1u << 20) - 1) >> 20, " MiB, more than ",
                         maxBytes >> 20, " MiB: use fewer or smaller textures");
    return l;
}

void packVolumeAtlas(const std::vector<const texelgen::FuzzyTexture*>& textures,
                     const AtlasLayout& l, void* out, TexelPitch pitch) {
    if (pitch.row == 0)
        pitch = {size_t(l.nx) * 8, size_t(l.nx) * l.ny * 8};
    const uint32_t nx = l.nx, ny = l.ny, nz = l.nz, width = l.columnWidth;
    // snorm8 tangents decode exactly as the sampler would (k / 127); halves
    // keep them to 11 bits, below anything shading shows. Every (component,
    // coherence) pair of snorm8s as a half, once: a conversion a texel
    // channel was most of the upload (64 textures of a fitted groom: a sixth
    // of a 256² render's whole process).
    std::vector<uint16_t> half(256 * 256);
    for (int w = 0; w < 256; ++w)
        for (int c = 0; c < 256; ++c) {
            const float coherence = std::max(0.0f, float(int8_t(uint8_t(w))) / 127.0f);
            half[size_t(w) * 256 + size_t(c)] =
                glm::packHalf1x16(coherence * std::max(-1.0f, float(int8_t(uint8_t(c))) / 127.0f));
        }
    // Which texture each column holds at each depth, -1 for the zeros
    // between: the atlas is written once, row by row, in place.
    const uint32_t columns = nx / width;
    std::vector<int> holder(size_t(columns) * nz, -1);
    for (size_t i = 0; i < textures.size(); ++i)
        for (uint32_t z = 0; z < textures[i]->nz; ++z)
            holder[size_t(l.origins[i].x / width) * nz + l.origins[i].z + z] = int(i);
    for (uint32_t z = 0; z < nz; ++z)
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t c = 0; c < columns; ++c) {
                uint16_t* row = reinterpret_cast<uint16_t*>(static_cast<uint8_t*>(out) +
                                                            z * pitch.slice + y * pitch.row) +
                                size_t(c) * width * 4;
                const int i = holder[size_t(c) * nz + z];
                const texelgen::FuzzyTexture* t = i < 0 ? nullptr : textures[size_t(i)];
                if (!t || y >= t->ny) {
                    std::fill_n(row, size_t(width) * 4, uint16_t(0));
                    continue;
                }
                std::fill_n(row, 4, uint16_t(0));
                uint16_t* texel = row + 4;
                const size_t src0 = (size_t(z - l.origins[size_t(i)].z) * t->ny + y) * t->nx;
                for (uint32_t x = 0; x < t->nx; ++x, texel += 4) {
                    const size_t src = src0 + x;
                    // The tangent scaled by its coherence (w): filtered, its
                    // length still says how parallel the hair is there.
                    const uint16_t* h = &half[size_t(uint8_t(t->tangent[src][3])) * 256];
                    for (int k = 0; k < 3; ++k)
                        texel[k] = h[uint8_t(t->tangent[src][size_t(k)])];
                    texel[3] = t->density[src];
                }
                std::fill_n(texel, size_t(width - 1 - t->nx) * 4, uint16_t(0));
            }
}

VolumeAtlas uploadVolumeAtlas(Device& dev,
                              const std::vector<const texelgen::FuzzyTexture*>& textures) {
    VolumeAtlas a;
    auto planned =
        planVolumeAtlas(textures, dev.properties().limits.maxImageDimension3D, dev.maxAllocation());
    VKH_ASSERT(bool(planned)); // HairRenderer::checkVolumes
    const AtlasLayout& l = *planned;
    const uint32_t nx = l.nx, ny = l.ny, nz = l.nz;
    for (size_t i = 0; i < textures.size(); ++i) {
        const glm::uvec3 o = l.origins[i];
        a.slots.push_back({float(textures[i]->nx) / float(nx), float(textures[i]->ny) / float(ny),
                           float(o.z) / float(nz), float(textures[i]->nz) / float(nz)});
        a.origins.push_back({float(o.x) / float(nx), 0.0f, 0.0f, 0.0f});
    }
    // Packed where the texels lie (the image itself on lavapipe, else the
    // staging memory): a packed copy first, zeroed, then copied, then copied
    // again into the image, touched the atlas's bytes three times, and on
    // this project's VM a first touch of memory is what costs.
    a.image = createFilledImage(
        dev, VK_IMAGE_TYPE_3D, {nx, ny, nz}, VK_FORMAT_R16G16B16A16_SFLOAT, 8,
        [&](void* texels, TexelPitch pitch) { packVolumeAtlas(textures, l, texels, pitch); });
    a.inverseSize = glm::vec4(1.0f / float(nx), 1.0f / float(ny), 1.0f / float(nz), 0.0f);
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
