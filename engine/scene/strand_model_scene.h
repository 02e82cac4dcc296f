#pragma once
// A strand model (.hair, .data) shown on its own: `vkhair render MODEL.hair`
// and `vkhair view MODEL.hair` draw the scene made here, and `vkhair fit`
// writes its scenes on the same frame, so a model and its fit are seen alike.
//
// The frame (framedSceneJson): 512² on a grey background, an orbit camera
// from the front (+Z, glTF's forward), 8° above, that holds the box with 10%
// to spare at a 35° field of view; a warm key light and a cool fill (those
// of scenes/fig7_9.json) and the hair shading of the head scenes.
//
//   auto scene = loadSceneOrModel("groom.hair", 0.0);   // or a .json scene
//   auto ready = prepareScene(*scene);
#include "common/result.h"
#include "engine/scene/scene.h"

#include <glm/vec3.hpp>
#include <json/value.h>
#include <string>

namespace vkh {

// A number for a written scene, rounded to 7 significant digits: far below
// any visible change in model units, and short enough to read.
Json::Value roundedJson(double x);
Json::Value roundedJson(glm::dvec3 v); // [x, y, z]

// The document's format, image, camera, lights and hair attributes for a
// model whose points lie in [lo, hi], its hair `hairColor`; the caller adds
// its nodes (and textures).
Json::Value framedSceneJson(glm::dvec3 lo, glm::dvec3 hi, glm::vec3 hairColor);

// Whether `path` names a strand file (.hair, .data) rather than a scene.
bool isStrandModelPath(const std::string& path);

// The scene of one `strands` node drawing the model as it is (no transform)
// on framedSceneJson's frame, its colour the model's mean colour (.hair with
// colours) or the head scenes' brown. width > 0: every strand that wide
// (model units); 0: the file's thickness (.hair), or for a file without one
// (.data) 1/4000 of the model's extent, which is a 70 µm hair on a 28 cm
// hairstyle. Errors name the file: unreadable, malformed, no points.
Result<Scene> strandModelScene(const std::string& path, double width = 0.0);

// strandModelScene for a strand file, loadScene for anything else.
Result<Scene> loadSceneOrModel(const std::string& path, double strandWidth = 0.0);

} // namespace vkh
