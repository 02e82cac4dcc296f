#pragma once
// Growing hair strands in the unit cube from seed strands (thesis §3.3).
//
// 1. Roots: Poisson-disk samples on the base square z = 0 (poisson_disk.h).
// 2. Clusters (§3.3.1.2): `clusters` centres spread over the base by dart
//    throwing; cluster k copies seed (k mod seeds) and deforms it by rotating
//    its control points about the up axis (+z) by a random angle θk.
// 3. Each root joins its nearest centre; roots farther than `clusterRadius`
//    from every centre grow nothing, and a `strandDensity` fraction of the rest
//    is kept. A strand is its cluster's rotated seed translated to the root,
//    its horizontal offset from the centre shrunk by `clump`·(height) so that
//    strands of one cluster gather towards their tips and follow the seed.
//    With `clusters` = 0 there is no clustering: every strand is the unrotated
//    seed (Fig. 7.2).
//
//   std::vector<Strand> s = growStrands(recipe);
#include "common/result.h"
#include "texelgen/recipe.h"

#include <string>
#include <vector>

namespace vkh::texelgen {

struct Strand {
    std::vector<glm::dvec3> points;
    double tension = 0.5;
    double opacity = 0.25;
    // false (the thesis's count): every cell the strand visits gets the
    // opacity. true (vkhair fit): each visit adds the opacity times the
    // strand's path through the cell, in cell widths, so a cell's density is
    // the hair's length in it times its opacity — the optical depth of real
    // strands, whose share of a ray is their projected area. A strand that
    // waves across the narrow cells of a long texture visits two or three
    // cells a step along it; counted by visits it weighed as much more.
    bool opacityByLength = false;
};

struct GrowthStats {
    size_t roots = 0;
    size_t strands = 0;
};

std::vector<Strand> growStrands(const BakeRecipe& r, GrowthStats* stats = nullptr);

// Strand files (docs/recipe-format.md, "Strand files"): what --dump-strands
// writes and --strands reads. Missing tension/opacity take the defaults given.
Result<std::vector<Strand>> loadStrands(const std::string& path, double defaultTension,
                                        double defaultOpacity);
// The same from text (`name` for messages).
Result<std::vector<Strand>> parseStrands(const std::string& text, const std::string& name,
                                         double defaultTension, double defaultOpacity);
Status saveStrands(const std::string& path, const std::vector<Strand>& strands);

} // namespace vkh::texelgen
