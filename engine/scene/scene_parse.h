#pragma once
// The scene parser's shared pieces (internal to engine/scene): the context a
// node is parsed in and the field readers the parts use. scene.cpp parses
// nodes, clusters and meshes; scene_grow.cpp the grow rules, scene_drape.cpp
// the drapes, scene_motion.cpp a node's motion.
#include "common/json_doc.h"
#include "engine/scene/scene.h"

#include <filesystem>
#include <glm/mat4x4.hpp>

namespace vkh::scene_parse {

struct Ctx {
    const JsonDoc& doc;
    std::filesystem::path dir; // relative asset paths start here
    Scene& scene;
};

Result<glm::dvec3> vec3At(const JsonDoc& doc, const Json::Value& v, const std::string& field);
Status vec3Field(JsonFields& f, const char* key, glm::vec3& out);
Status pathField(Ctx& c, JsonFields& f, const char* key, std::string& out, const char* what);
Status parseAttributes(Ctx& c, const Json::Value& v, const std::string& path, HairAttributes& a);
// A node's "grow" rule (one of them, if it holds an array), in the node's
// transform `xf`, appended to c.scene.growth.
Status parseGrow(Ctx& c, const Json::Value& v, const std::string& path, const glm::mat4& xf,
                 const HairAttributes& inherited, const std::string& node);

// A node's "drape" (engine/grooming/cloth_drape.h), appended to c.scene.drapes.
Status parseDrape(Ctx& c, const Json::Value& v, const std::string& path, const glm::mat4& xf,
                  const HairAttributes& inherited, const std::string& node);

// A mesh node's "motion" (engine/motion/keyframes.h), into c.scene.motion:
// one node a scene; `f` is the node's fields.
Status parseMotion(Ctx& c, JsonFields& f, const Json::Value& v, const std::string& node,
                   const glm::mat4& xf);

} // namespace vkh::scene_parse
