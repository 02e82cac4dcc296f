#pragma once
// The scene `vkhair fit` writes (docs/scene-format.md): the fitted clusters
// on one node "hair" in the model's own space (no transform: a `strands`
// node of the same file lies exactly over them), each with its trajectory,
// radius profile, root normal and aspect and its texture once along it; the
// head mesh when one was given; a camera that frames the hair; fig7_9's
// lights and shading. Paths are relative to the scene's folder. The same
// fit gives the same text.
//
//   FittedSceneFiles f{.scene = "out/groom.json", .textures = {...}};
//   std::string text = fittedSceneText(fit, f, FittedSceneContent::kClusters);
#include "engine/fit/hair_fit.h"

#include <string>
#include <vector>

namespace vkh::fit {

struct FittedSceneFiles {
    std::string scene;                 // where the scene goes: paths are relative to its folder
    std::vector<std::string> textures; // one .fzt a texture of the fit
    std::string mesh;                  // the head (.glb/.gltf), or ""
    std::string model;                 // the strand file fitted
    double strandWidth = 0.0;          // the strands node's width (0: the file's thickness)
    std::string source;                // what the header comment says made it
};

enum class FittedSceneContent {
    kClusters, // the hybrid
    kStrands,  // the same scene with the model's strands instead (for comparing)
};

std::string fittedSceneText(const HairFit& fit, const FittedSceneFiles& files,
                            FittedSceneContent content);

} // namespace vkh::fit
