#include "engine/fit/fitted_scene.h"

#include "common/json_doc.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <json/value.h>

namespace vkh::fit {

namespace {

namespace fs = std::filesystem;

// Rounded to 7 significant digits: model units, far below any visible
// change, and short enough to read.
Json::Value num(double x) {
    if (x == 0.0)
        return 0.0;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.7g", x);
    return std::strtod(buf, nullptr);
}
Json::Value vec(glm::dvec3 v) {
    Json::Value a(Json::arrayValue);
    a.append(num(v.x)), a.append(num(v.y)), a.append(num(v.z));
    return a;
}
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
    Json::Value j(Json::objectValue);
    j["format"] = "vkhair-scene";
    j["version"] = 1;
    j["image"]["width"] = 512;
    j["image"]["height"] = 512;
    Json::Value bg(Json::arrayValue);
    for (double c : {0.18, 0.18, 0.2, 1.0})
        bg.append(c);
    j["image"]["background"] = bg;
    // Framed from the front (+Z, glTF's forward) with 10% to spare.
    const glm::dvec3 centre = 0.5 * (fit.boundsMin + fit.boundsMax);
    const glm::dvec3 half = 0.5 * (fit.boundsMax - fit.boundsMin);
    constexpr double kFov = 35.0;
    const double d =
        1.1 * std::max(half.x, half.y) / std::tan(0.5 * kFov * 3.14159265358979323846 / 180.0) +
        half.z;
    j["camera"]["orbit"]["target"] = vec(centre);
    j["camera"]["orbit"]["azimuth"] = 0;
    j["camera"]["orbit"]["elevation"] = 8;
    j["camera"]["orbit"]["distance"] = num(std::max(d, 1e-6));
    j["camera"]["fov"] = kFov;
    Json::Value lights(Json::arrayValue);
    auto light = [&](glm::dvec3 dir, glm::dvec3 color) {
        Json::Value l(Json::objectValue);
        l["type"] = "directional";
        l["direction"] = vec(dir);
        l["color"] = vec(color);
        lights.append(l);
    };
    light({0.4, 0.7, 0.8}, {1.0, 0.97, 0.92});
    light({-0.6, 0.3, -0.6}, {0.35, 0.38, 0.45});
    j["lights"] = lights;
    j["attributes"]["hairColor"] = vec(glm::dvec3(fit.hairColor));
    j["attributes"]["ks"] = 0.35;
    j["attributes"]["exponent"] = 30;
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
            hair["strands"]["width"] = num(files.strandWidth);
    } else {
        Json::Value textures(Json::objectValue);
        for (size_t t = 0; t < files.textures.size(); ++t)
            textures["fit" + std::to_string(t)]["file"] = relative(files.textures[t], files.scene);
        j["textures"] = textures;
        hair["attributes"]["tiling"] = "once";
        hair["attributes"]["rootFade"] = 0.02;
        Json::Value clusters(Json::arrayValue);
        for (size_t c = 0; c < fit.clusters.size(); ++c) {
            const ClusterShape& s = fit.clusters[c].shape;
            Json::Value cl(Json::objectValue);
            Json::Value pts(Json::arrayValue);
            for (const glm::dvec3& p : s.trajectory)
                pts.append(vec(p));
            cl["points"] = pts;
            Json::Value prof(Json::arrayValue);
            for (const glm::dvec2& e : s.radiusProfile) {
                Json::Value pair(Json::arrayValue);
                pair.append(num(e.x)), pair.append(num(e.y));
                prof.append(pair);
            }
            cl["profile"] = prof;
            cl["normal"] = vec(s.startNormal);
            cl["aspect"] = num(s.aspect);
            if (s.bend != 0.0)
                cl["bend"] = num(s.bend);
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
