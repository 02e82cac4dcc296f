#pragma once
// Light through hair, from a coarse world-space density grid (no Vulkan).
//
// The clusters' volumes are splatted into a grid over the hair's bounds as
// an extinction coefficient σ (optical depth per unit length): each
// cluster's fuzzy texture's mean density, as the append pass turns density
// into opacity (densityScale · ρ per texture cell crossed), spread over its
// generalized cylinder. Meshes (the head) are opaque voxels, from the signed
// distance. For every voxel the transmittance towards each of the first two
// directional lights is marched through the grid, T = exp(−∫σ ds), and an
// ambient visibility is averaged over eight directions of the upper sphere
// within a short distance (the inside of a thick lock is darker than its
// surface under the fill light too). The renderer samples the result, one
// trilinear RGBA fetch per shaded node: x light 0 and y light 1 (through
// hair and meshes), z ambient visibility (hair only), w light 0 through hair
// only (what meshes receive: their own shading already faces away).
//
// Why a grid and not opacity/deep opacity maps from the light: on lavapipe
// every slice rasterized again from the light costs as much as the camera's
// (triangle set-up dominates), and a map needs a fetch per node anyway; the
// grid is built on the CPU in tens of milliseconds, is one fetch, bounded
// (resolution³ × 8 bytes: 2 MiB at 64³) and gives the ambient term for free.
// What it misses: shadow detail finer than a voxel (within one lock).
//
//   ShadowVolume v = buildShadowVolume(clusters, textures, materials, obstacles, lights, {});
//   glm::vec4 t = v.at(i, j, k);   // transmittances, ambient visibility
#include "engine/frame/render_settings.h"
#include "engine/geometry/mesh_distance.h"
#include "engine/grooming/groom.h"
#include "texelgen/fuzzy_texture.h"

#include <array>
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <vector>

namespace vkh {

struct ShadowOptions {
    uint32_t resolution = 64; // voxels along the longest side
    // What else must lie inside the grid to receive the hair's shadow (the
    // meshes' bounds); the grid always covers the hair.
    glm::dvec3 receiversMin{1e30}, receiversMax{-1e30};
    double ambientReach = 0.05; // world length the ambient visibility looks along
    // Per cluster, σ times this (empty: 1 each): proxies whose texture cells
    // are not 2r/nx across (short hair's cells, ShellCell) say so here.
    std::vector<float> sigmaScale;
    // Clusters from this index on are proxies for what is drawn otherwise
    // (short hair's shells): their density is splatted without the tip,
    // root and edge fades that the append pass gives a cluster.
    size_t proxiesFrom = SIZE_MAX;
    int threads = 0; // 0: all cores
};

struct ShadowVolume {
    uint32_t nx = 0, ny = 0, nz = 0;
    glm::dvec3 origin{0.0};       // world position of the grid's corner
    double voxel = 1.0;           // world size of a voxel (cubic)
    std::vector<float> sigma;     // extinction per voxel (world units⁻¹), hair only
    std::vector<uint8_t> solid;   // 1 where a mesh fills the voxel centre
    std::vector<glm::vec4> light; // per voxel: see the header comment
    bool empty() const { return nx == 0; }
    size_t index(uint32_t i, uint32_t j, uint32_t k) const {
        return i + size_t(nx) * (j + size_t(ny) * k);
    }
    const glm::vec4& at(uint32_t i, uint32_t j, uint32_t k) const { return light[index(i, j, k)]; }
    // World to [0, 1]³ texture coordinates of the grid (voxel centres at (i + ½)/n).
    glm::mat4 worldToGrid() const;
    // Trilinear σ at a world point (0 outside), for marching.
    double sigmaAt(glm::dvec3 p) const;
    // ∫σ dV over the grid: the hair it holds (a cluster's clusterHairVolume,
    // strands' Σ width × length), in world units².
    double hairVolume() const;
    // Trilinear light factors at a world point (1 outside), as the GPU samples them.
    glm::vec4 lightAt(glm::dvec3 p) const;
};

// A texture's mean density per cell (what a cluster's σ is made from).
double meanTextureDensity(const texelgen::FuzzyTexture& t);
// A cluster's optical depth per length across it, σ (world units⁻¹), at a
// contour of radius r: densityScale · ρ per texture cell, a cell 2r·√aspect
// / nx across (nx its cells across). The grid splats it with the texture's
// density where each point reads it; the texture's mean density ρ̄ gives
// the cluster's mean σ.
double clusterSigma(const SceneCluster& c, double r, double meanDensity, double nxTex,
                    double densityScale = 1.0);
// A texture's mean density per cell as a cluster draws it: each cell's
// density times the edge fade at its Chebyshev radius across the square
// (shared/cluster_fades.h). Not the mean times the fade's mean: a texture
// whose strands keep off its sides holds more hair inside the fade than
// that (fig7_9's: 8.5% more).
double fadedTextureDensity(const texelgen::FuzzyTexture& t);
// ∫σ dV over a cluster as the grid splats it, with the tip, root and edge
// fades the append pass draws (`fadedDensity` from fadedTextureDensity):
// the Σ width × length that strands standing for it hold (strand_export.h).
double clusterHairVolume(const SceneCluster& c, double fadedDensity, double nxTex);

// Which lights the grid's x and y channels stand for: the first two
// directional lights with Light::shadow (−1: none). The renderer and the CPU
// reference both use it.
std::array<int, 2> shadowedLights(const std::vector<Light>& lights);

// The same for a bare fuzzy texture's box (texToWorld: the unit cube to
// world), from its own density.
ShadowVolume buildTextureShadowVolume(const texelgen::FuzzyTexture& texture,
                                      const glm::mat4& texToWorld, float densityScale,
                                      const std::vector<Light>& lights,
                                      const ShadowOptions& options);

// clusters with their texture index and material index (materials[m - 1] is
// a cluster's shading, as RenderSettings::materials); obstacles are the
// meshes light cannot pass. Directional lights only: the first two with Light::shadow.
// A cluster's σ follows its texture's density where each splat point maps
// into the texture (box-filtered to the points' spacing, density_pyramid.h).
// Explicit strands (shared/strand_points.h, world space) add their own σ: a
// strand is an opaque fibre as the append pass draws it, so a voxel holding
// strands of width w and length L in all has σ = Σ w·L / voxel volume (their
// projected area per volume, seen across): a layer of them covering a
// fraction c of the light's view lets exp(−c) through (1 − c exactly).
ShadowVolume buildShadowVolume(const std::vector<SceneCluster>& clusters,
                               const std::vector<uint32_t>& clusterTextures,
                               const std::vector<uint32_t>& clusterMaterials,
                               const std::vector<texelgen::FuzzyTexture>& textures,
                               const std::vector<Shading>& materials,
                               const std::vector<const Obstacle*>& obstacles,
                               const std::vector<Light>& lights, const ShadowOptions& options,
                               const std::vector<glm::uvec4>& strandPoints = {});

} // namespace vkh
