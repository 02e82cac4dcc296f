#include "common/json_doc.h"
#include "engine/scene/scene_parse.h"

#include <cmath>

namespace vkh::scene_parse {

namespace {

// The largest angle a key may turn, degrees: many turns, finite.
constexpr double kMaxKeyDegrees = 36000.0;

Status parseKey(Ctx& c, const Json::Value& v, const std::string& path, MotionKey& key) {
    JsonFields kf(c.doc, v, path);
    VKH_TRY(kf.isObject());
    if (!kf.get("time"))
        return kf.error(v, "field '" + path + "': a key needs its 'time' (seconds)");
    VKH_TRY(kf.number("time", key.time, {0.0, kMaxMotionSeconds}));
    for (const char* name : {"translate", "rotate"}) {
        const Json::Value* x = kf.get(name);
        if (!x)
            continue;
        auto v3 = vec3At(c.doc, *x, kf.fieldName(name));
        if (!v3)
            return v3.error();
        const double limit = std::string(name) == "rotate" ? kMaxKeyDegrees : kMaxSceneCoordinate;
        for (int i = 0; i < 3; ++i)
            if (std::fabs((*v3)[i]) > limit)
                return kf.error(*x, "field '" + kf.fieldName(name) +
                                        "': " + std::to_string((*v3)[i]) + " is beyond ±" +
                                        std::to_string(int64_t(limit)));
        (std::string(name) == "rotate" ? key.rotate : key.translate) = *v3;
    }
    return kf.rejectUnknown();
}

} // namespace

Status parseMotion(Ctx& c, JsonFields& f, const Json::Value& v, const std::string& node,
                   const glm::mat4& xf) {
    const std::string path = f.fieldName("motion");
    if (!f.has("mesh"))
        return f.error(v, "field '" + path +
                              "': only a mesh node moves (give this node a 'mesh', "
                              "or move 'motion' to the node of the head)");
    if (c.scene.motion)
        return f.error(v, "field '" + path + "': only one node may move, and '" +
                              c.scene.motion->node + "' already does");
    JsonFields mf(c.doc, v, path);
    VKH_TRY(mf.isObject());
    NodeMotion m;
    m.node = node;
    glm::vec3 pivot(0.0f);
    VKH_TRY(vec3Field(mf, "pivot", pivot));
    m.pivot = glm::dvec3(xf * glm::vec4(pivot, 1.0f)); // given in the node's units
    std::string interp = "smooth";
    VKH_TRY(mf.string("interpolation", interp));
    if (interp == "linear")
        m.interpolation = Interpolation::Linear;
    else if (interp != "smooth")
        return mf.error(*mf.get("interpolation"),
                        "field '" + mf.fieldName("interpolation") +
                            "': expected \"linear\" or \"smooth\", got \"" + interp + "\"");
    VKH_TRY(mf.number("fps", m.fps, {kMinFps, kMaxFps}));
    if (const Json::Value* w = mf.get("wind")) {
        auto v3 = vec3At(c.doc, *w, mf.fieldName("wind"));
        if (!v3)
            return v3.error();
        if (glm::length(*v3) > 100.0)
            return mf.error(*w, "field '" + mf.fieldName("wind") +
                                    "': more than 100 m/s² (ten times gravity)");
        m.wind = *v3;
    }
    VKH_TRY(mf.number("damping", m.damping, {0.0, 100.0}));
    VKH_TRY(mf.number("stiffness", m.stiffness, {0.0, 1.0}));
    VKH_TRY(mf.string("animation", m.animation));
    const Json::Value* keys = mf.get("keys");
    if (!m.animation.empty()) {
        if (keys)
            return mf.error(*keys, "field '" + mf.fieldName("keys") +
                                       "': give either 'keys' or the mesh file's 'animation', "
                                       "not both");
        VKH_TRY(mf.rejectUnknown());
        c.scene.motion = std::move(m);
        return {};
    }
    if (!keys || !keys->isArray() || keys->empty())
        return mf.error(keys ? *keys : v, "field '" + mf.fieldName("keys") +
                                              "': give the motion's keys, a list of { \"time\": "
                                              "seconds, \"rotate\": [x, y, z] degrees, "
                                              "\"translate\": [x, y, z] }, or the mesh "
                                              "file's \"animation\" by name");
    for (Json::ArrayIndex i = 0; i < keys->size(); ++i) {
        const std::string kp = mf.fieldName("keys") + "[" + std::to_string(i) + "]";
        MotionKey key;
        VKH_TRY(parseKey(c, (*keys)[i], kp, key));
        if (!m.keys.empty() && !(key.time > m.keys.back().time))
            return makeError(c.doc.where((*keys)[i]), ": field '", kp, ".time': ", key.time,
                             " s is not after the key before it (", m.keys.back().time,
                             " s): keys go in time order");
        m.keys.push_back(key);
    }
    VKH_TRY(mf.rejectUnknown());
    c.scene.motion = std::move(m);
    return {};
}

} // namespace vkh::scene_parse
