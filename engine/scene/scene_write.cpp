#include "common/json_doc.h"
#include "engine/scene/scene.h"

#include <glm/matrix.hpp>

namespace vkh {

namespace {
Json::Value vec(glm::dvec3 v) {
    Json::Value a(Json::arrayValue);
    a.append(v.x), a.append(v.y), a.append(v.z);
    return a;
}
Json::Value attributesJson(const HairAttributes& a) {
    Json::Value j(Json::objectValue);
    j["hairColor"] = vec(glm::dvec3(a.shading.hairColor));
    j["ambient"] = a.shading.ambient;
    j["kd"] = a.shading.kd;
    j["ks"] = a.shading.ks;
    j["exponent"] = a.shading.exponent;
    j["densityScale"] = a.shading.densityScale;
    j["model"] = a.shading.model == Shading::Model::kLobes ? "lobes" : "kajiya-kay";
    j["lobeShift"] = a.shading.lobeShiftDegrees;
    j["lobeWidth"] = a.shading.lobeWidthDegrees;
    j["transmission"] = a.shading.transmission;
    j["repeatLength"] = a.repeatLength;
    j["textureOffset"] = a.textureOffset;
    j["tilesAcross"] = a.tilesAcross;
    if (a.rootFade)
        j["rootFade"] = *a.rootFade;
    if (a.tipFade)
        j["tipFade"] = *a.tipFade;
    j["tiling"] = a.tiling == HairAttributes::Tiling::kMirror   ? "mirror"
                  : a.tiling == HairAttributes::Tiling::kRepeat ? "repeat"
                                                                : "once";
    if (!a.texture.empty())
        j["texture"] = a.texture;
    return j;
}
} // namespace

Json::Value sceneToJson(const Scene& s) {
    Json::Value j(Json::objectValue);
    j["format"] = "vkhair-scene";
    j["version"] = 1;
    j["image"]["width"] = s.width;
    j["image"]["height"] = s.height;
    j["image"]["antialias"] = s.antialias;
    if (s.clusterStrandPixels >= 0.0)
        j["image"]["clusterStrandPixels"] = s.clusterStrandPixels;
    Json::Value bg(Json::arrayValue);
    for (int i = 0; i < 4; ++i)
        bg.append(s.background[i]);
    j["image"]["background"] = bg;
    j["camera"]["eye"] = vec(glm::dvec3(s.camera.eye));
    j["camera"]["target"] = vec(glm::dvec3(s.camera.target));
    j["camera"]["up"] = vec(glm::dvec3(s.camera.up));
    j["camera"]["fov"] = s.camera.fovYDegrees;
    if (s.camera.fixedClip) {
        j["camera"]["near"] = s.camera.nearPlane;
        j["camera"]["far"] = s.camera.farPlane;
    }
    Json::Value lights(Json::arrayValue);
    for (const Light& l : s.lights) {
        Json::Value lj(Json::objectValue);
        lj["type"] = l.point ? "point" : "directional";
        lj[l.point ? "position" : "direction"] = vec(glm::dvec3(l.vector));
        lj["color"] = vec(glm::dvec3(l.color));
        lj["shadow"] = l.shadow;
        if (l.specular != 1.0f)
            lj["specular"] = double(l.specular);
        lights.append(lj);
    }
    j["lights"] = lights;
    Json::Value tex(Json::objectValue);
    for (const auto& [name, src] : s.textures) {
        if (src.recipe)
            tex[name]["recipe"] = texelgen::recipeToJson(*src.recipe);
        else
            tex[name]["file"] = src.file;
    }
    j["textures"] = tex;
    Json::Value nodes(Json::arrayValue);
    for (const SceneMesh& m : s.meshes) {
        Json::Value n(Json::objectValue);
        n["name"] = m.node;
        if (m.file.empty()) {
            n["mesh"]["sphere"] = m.sphereRadius;
            n["mesh"]["color"] = vec(glm::dvec3(glm::vec3(m.color)));
        } else {
            n["mesh"]["file"] = m.file;
        }
        Json::Value mat(Json::arrayValue);
        for (int col = 0; col < 4; ++col)
            for (int row = 0; row < 4; ++row)
                mat.append(m.transform[col][row]);
        n["transform"]["matrix"] = mat;
        if (s.motion && s.motion->node == m.node && !n.isMember("motion")) {
            const NodeMotion& mo = *s.motion;
            Json::Value jm(Json::objectValue);
            // The pivot in the node's units, as it is read.
            jm["pivot"] =
                vec(glm::dvec3(glm::inverse(m.transform) * glm::vec4(glm::vec3(mo.pivot), 1.0f)));
            jm["interpolation"] = mo.interpolation == Interpolation::Linear ? "linear" : "smooth";
            jm["fps"] = mo.fps;
            jm["wind"] = vec(mo.wind);
            jm["damping"] = mo.damping;
            jm["stiffness"] = mo.stiffness;
            if (!mo.animation.empty())
                jm["animation"] = mo.animation;
            for (const MotionKey& k : mo.keys) {
                Json::Value jk(Json::objectValue);
                jk["time"] = k.time;
                jk["translate"] = vec(k.translate);
                jk["rotate"] = vec(k.rotate);
                jm["keys"].append(jk);
            }
            n["motion"] = jm;
        }
        nodes.append(n);
    }
    for (const SceneCluster& c : s.clusters) {
        Json::Value n(Json::objectValue);
        n["name"] = c.node;
        Json::Value cl(Json::objectValue);
        Json::Value pts(Json::arrayValue);
        for (const auto& p : c.shape.trajectory)
            pts.append(vec(p));
        cl["points"] = pts;
        cl["tension"] = c.shape.tension;
        Json::Value r(Json::arrayValue);
        r.append(c.shape.rootRadius), r.append(c.shape.tipRadius);
        cl["radius"] = r;
        if (!c.shape.radiusProfile.empty()) {
            Json::Value prof(Json::arrayValue);
            for (const glm::dvec2& e : c.shape.radiusProfile) {
                Json::Value pair(Json::arrayValue);
                pair.append(e.x), pair.append(e.y);
                prof.append(pair);
            }
            cl["profile"] = prof;
        }
        if (c.shape.startNormal != glm::dvec3(0.0))
            cl["normal"] = vec(c.shape.startNormal);
        cl["aspect"] = c.shape.aspect;
        cl["bend"] = c.shape.bend;
        cl["twist"] = c.shape.twist * 180.0 / 3.14159265358979323846;
        cl["frames"] = c.shape.frames == FrameMethod::kFrenet ? "frenet" : "rmf";
        cl["attributes"] = attributesJson(c.attributes);
        n["clusters"].append(cl);
        nodes.append(n);
    }
    j["nodes"] = nodes;
    return j;
}

} // namespace vkh
