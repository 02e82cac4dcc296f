#include "engine/fit/fitted_scene.h"

#include "common/json_doc.h"
#include "engine/scene/strand_model_scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <json/value.h>

namespace vkh::fit {

namespace {

namespace fs = std::filesystem;

std::string relative(const std::string& path, const std::string& scene) {
    const fs::path dir = fs::absolute(fs::path(scene)).parent_path();
    return fs::absolute(fs::path(path))
        .lexically_normal()
        .lexically_relative(dir.lexically_normal())
        .generic_string();
}

} // namespace

std::string fittedSceneText(const HairFit& fit, const FittedSceneFiles& files,
                            FittedSceneContent content) {
    Json::Value j = framedSceneJson(fit.boundsMin, fit.boundsMax, fit.hairColor);
    Json::Value nodes(Json::arrayValue);
    if (!files.mesh.empty()) {
        Json::Value head(Json::objectValue);
        head["name"] = "head";
        head["mesh"]["file"] = relative(files.mesh, files.scene);
        nodes.append(head);
    }
    Json::Value hair(Json::objectValue);
    hair["name"] = "hair";
    if (content == FittedSceneContent::kStrands) {
        hair["strands"]["file"] = relative(files.model, files.scene);
        if (files.strandWidth > 0.0)
            hair["strands"]["width"] = roundedJson(files.strandWidth);
    } else {
        Json::Value textures(Json::objectValue);
        for (size_t t = 0; t < files.textures.size(); ++t)
            textures["fit" + std::to_string(t)]["file"] = relative(files.textures[t], files.scene);
        j["textures"] = textures;
        hair["attributes"]["tiling"] = "once";
        hair["attributes"]["rootFade"] = 0.02;
        // The textures hold where each strand ends (docs/fitting.md).
        hair["attributes"]["tipFade"] = 0.0;
        Json::Value clusters(Json::arrayValue);
        for (size_t c = 0; c < fit.clusters.size(); ++c) {
            const ClusterShape& s = fit.clusters[c].shape;
            Json::Value cl(Json::objectValue);
            Json::Value pts(Json::arrayValue);
            for (const glm::dvec3& p : s.trajectory)
                pts.append(roundedJson(p));
            cl["points"] = pts;
            Json::Value prof(Json::arrayValue);
            for (const glm::dvec2& e : s.radiusProfile) {
                Json::Value pair(Json::arrayValue);
                pair.append(roundedJson(e.x)), pair.append(roundedJson(e.y));
                prof.append(pair);
            }
            cl["profile"] = prof;
            cl["normal"] = roundedJson(s.startNormal);
            cl["aspect"] = roundedJson(s.aspect);
            if (s.bend != 0.0)
                cl["bend"] = roundedJson(s.bend);
            if (s.twist != 0.0) // the scene writes degrees
                cl["twist"] = roundedJson(s.twist * 180.0 / 3.14159265358979323846);
            cl["attributes"]["texture"] = "fit" + std::to_string(fit.clusterTexture[c]);
            clusters.append(cl);
        }
        hair["clusters"] = clusters;
    }
    nodes.append(hair);
    j["nodes"] = nodes;
    return "// " + files.source + "\n" + jsonToPrettyString(j) + "\n";
}

} // namespace vkh::fit
