#include "engine/scene/strand_model_scene.h"

#include "common/json_doc.h"
#include "interchange/strand_files.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace vkh {

namespace {

// As the strand readers (and the scene's `strands` node) name them.
std::string extensionOf(const std::string& path) {
    return std::filesystem::path(path).extension().string();
}

// A width for strands whose file has none: 1/4000 of the model's extent.
constexpr double kDefaultWidthOfExtent = 1.0 / 4000.0;

} // namespace

Json::Value roundedJson(double x) {
    if (x == 0.0)
        return 0.0;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.7g", x);
    return std::strtod(buf, nullptr);
}

Json::Value roundedJson(glm::dvec3 v) {
    Json::Value a(Json::arrayValue);
    a.append(roundedJson(v.x)), a.append(roundedJson(v.y)), a.append(roundedJson(v.z));
    return a;
}

Json::Value framedSceneJson(glm::dvec3 lo, glm::dvec3 hi, glm::vec3 hairColor) {
    Json::Value j(Json::objectValue);
    j["format"] = "vkhair-scene";
    j["version"] = 1;
    j["image"]["width"] = 512;
    j["image"]["height"] = 512;
    Json::Value bg(Json::arrayValue);
    for (double c : {0.18, 0.18, 0.2, 1.0})
        bg.append(c);
    j["image"]["background"] = bg;
    // Framed from the front with 10% to spare.
    const glm::dvec3 centre = 0.5 * (lo + hi);
    const glm::dvec3 half = 0.5 * (hi - lo);
    constexpr double kFov = 35.0;
    const double d =
        1.1 * std::max(half.x, half.y) / std::tan(0.5 * kFov * 3.14159265358979323846 / 180.0) +
        half.z;
    j["camera"]["orbit"]["target"] = roundedJson(centre);
    j["camera"]["orbit"]["azimuth"] = 0;
    j["camera"]["orbit"]["elevation"] = 8;
    j["camera"]["orbit"]["distance"] = roundedJson(std::max(d, 1e-6));
    j["camera"]["fov"] = kFov;
    Json::Value lights(Json::arrayValue);
    auto light = [&](glm::dvec3 dir, glm::dvec3 color) {
        Json::Value l(Json::objectValue);
        l["type"] = "directional";
        l["direction"] = roundedJson(dir);
        l["color"] = roundedJson(color);
        lights.append(l);
    };
    light({0.4, 0.7, 0.8}, {1.0, 0.97, 0.92});
    light({-0.6, 0.3, -0.6}, {0.35, 0.38, 0.45});
    j["lights"] = lights;
    j["attributes"]["hairColor"] = roundedJson(glm::dvec3(hairColor));
    j["attributes"]["ks"] = 0.35;
    j["attributes"]["exponent"] = 30;
    return j;
}

bool isStrandModelPath(const std::string& path) {
    const std::string ext = extensionOf(path);
    return ext == ".hair" || ext == ".data";
}

Result<Scene> strandModelScene(const std::string& path, double width) {
    auto model = readStrandFile(path);
    if (!model)
        return model.error();
    if (model->points.empty())
        return makeError(path, ": the model has no points: nothing to draw");
    glm::dvec3 lo(model->points.front()), hi = lo;
    for (const glm::vec3& p : model->points)
        lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
    glm::dvec3 color(0.55, 0.36, 0.2); // the renderer's default albedo
    if (!model->color.empty()) {
        color = glm::dvec3(0.0);
        for (const glm::vec3& c : model->color)
            color += glm::dvec3(c);
        color /= double(model->color.size());
    }
    Json::Value j = framedSceneJson(lo, hi, glm::vec3(color));
    Json::Value hair(Json::objectValue);
    hair["name"] = "hair";
    hair["strands"]["file"] = std::filesystem::absolute(path).lexically_normal().generic_string();
    // A .hair file always has widths (per point, or its header's default);
    // a .data file never.
    double w = width;
    if (w <= 0.0 && extensionOf(path) == ".data")
        w = kDefaultWidthOfExtent * std::max(glm::length(hi - lo), 1e-30);
    if (w > 0.0)
        hair["strands"]["width"] = roundedJson(std::min(w, 1.0));
    Json::Value nodes(Json::arrayValue);
    nodes.append(hair);
    j["nodes"] = nodes;
    auto scene = parseScene(jsonToPrettyString(j), path);
    if (!scene)
        return makeError(path, ": ", scene.error().message);
    return scene;
}

Result<Scene> loadSceneOrModel(const std::string& path, double strandWidth) {
    if (isStrandModelPath(path))
        return strandModelScene(path, strandWidth);
    return loadScene(path);
}

} // namespace vkh
