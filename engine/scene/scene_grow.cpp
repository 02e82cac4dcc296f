#include "common/json_doc.h"
#include "engine/scene/scene_parse.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace vkh::scene_parse {

namespace {

// The node's transform, for points and directions given in its units.
struct Place {
    glm::mat4 xf;
    double scale; // lengths: the cube root of the determinant
    Status point(JsonFields& ff, const char* key, glm::vec3& out) const {
        VKH_TRY(vec3Field(ff, key, out));
        out = glm::vec3(xf * glm::vec4(out, 1.0f));
        return {};
    }
    Status direction(JsonFields& ff, const char* key, glm::vec3& out, bool unit) const {
        if (!ff.get(key))
            return {};
        glm::vec3 d(0.0f);
        VKH_TRY(vec3Field(ff, key, d));
        if (unit && glm::length(d) < 1e-9f)
            return ff.error(*ff.get(key),
                            "field '" + ff.fieldName(key) + "': the direction cannot be zero");
        out = glm::mat3(xf) * d;
        if (unit)
            out = glm::normalize(out);
        return {};
    }
};

// "from": a mesh region (mesh and material) or a sphere.
Status parseFrom(Ctx& c, JsonFields& f, const Json::Value& v, const std::string& path,
                 GrowRule& g) {
    if (const Json::Value* from = f.get("from")) {
        JsonFields ff(c.doc, *from, f.fieldName("from"));
        VKH_TRY(ff.isObject());
        VKH_TRY(ff.string("mesh", g.mesh));
        VKH_TRY(ff.string("material", g.material));
        if (const Json::Value* sp = ff.get("sphere")) {
            JsonFields sf(c.doc, *sp, ff.fieldName("sphere"));
            VKH_TRY(sf.isObject());
            VKH_TRY(vec3Field(sf, "center", g.sphereCenter));
            double r = 0.0;
            VKH_TRY(sf.number("radius", r, {0.0, 1e6, true}));
            g.sphereRadius = float(r);
            VKH_TRY(sf.rejectUnknown());
        }
        VKH_TRY(ff.rejectUnknown());
        if (g.mesh.empty() == (g.sphereRadius == 0.0f))
            return ff.error(*from, "field '" + f.fieldName("from") +
                                       "': give either a 'mesh' (and 'material') or a 'sphere'");
        return {};
    }
    return f.error(v, "field '" + path + "': missing 'from' (a mesh region or a sphere)");
}

// "parting": the plane hair parts at (and, with "roots", grows along).
Status parseParting(const Place& place, JsonFields pf, GrowRule& g) {
    VKH_TRY(pf.isObject());
    g.parting = true;
    VKH_TRY(place.point(pf, "point", g.partingPoint));
    VKH_TRY(place.direction(pf, "normal", g.partingNormal, true));
    VKH_TRY(pf.number("weight", g.partingWeight, {0.0, 100.0}));
    VKH_TRY(pf.boolean("roots", g.partingRoots));
    VKH_TRY(pf.rejectUnknown());
    return {};
}

// "within": only roots inside this box.
Status parseWithin(const Place& place, JsonFields wf, GrowRule& g) {
    VKH_TRY(wf.isObject());
    g.within = true;
    VKH_TRY(place.point(wf, "min", g.withinMin));
    VKH_TRY(place.point(wf, "max", g.withinMax));
    glm::vec3 lo = glm::min(g.withinMin, g.withinMax), hi = glm::max(g.withinMin, g.withinMax);
    g.withinMin = lo, g.withinMax = hi;
    VKH_TRY(wf.rejectUnknown());
    return {};
}

// "tie": clusters gathered at a point, hanging as a ponytail or a braid.
Status parseTie(const Place& place, const Json::Value& tv, const std::string& path, JsonFields tf,
                GrowRule& g) {
    VKH_TRY(tf.isObject());
    g.tie.enabled = true;
    if (!tf.get("point"))
        return tf.error(tv,
                        "field '" + path + "': missing 'point' (where the clusters are gathered)");
    VKH_TRY(place.point(tf, "point", g.tie.point));
    VKH_TRY(tf.number("radius", g.tie.radius, {0.0, 1e6, true}));
    g.tie.radius *= place.scale;
    VKH_TRY(tf.number("at", g.tie.at, {0.0, 0.95}));
    VKH_TRY(tf.number("spread", g.tie.spread, {0.1, 20.0}));
    std::string style = "ponytail";
    VKH_TRY(tf.string("style", style));
    if (style == "braid")
        g.tie.braid = true;
    else if (style != "ponytail")
        return tf.error(*tf.get("style"), "field '" + tf.fieldName("style") +
                                              "': expected \"ponytail\" or \"braid\", got \"" +
                                              style + "\"");
    VKH_TRY(tf.number("turns", g.tie.braidTurns, {0.0, 100.0}));
    VKH_TRY(tf.rejectUnknown());
    return {};
}

} // namespace

Status parseGrow(Ctx& c, const Json::Value& v, const std::string& path, const glm::mat4& xf,
                 const HairAttributes& inherited, const std::string& node) {
    JsonFields f(c.doc, v, path);
    VKH_TRY(f.isObject());
    GrowRule g;
    g.node = node;
    g.transform = xf;
    g.attributes = inherited;
    VKH_TRY(parseFrom(c, f, v, path, g));
    int64_t count = g.count, seed = 1;
    VKH_TRY(f.integer("count", count, 1, 4096));
    VKH_TRY(f.integer("seed", seed, 0, INT64_MAX));
    g.count = uint32_t(count);
    g.seed = uint64_t(seed);
    g.where = c.doc.where(v);
    // Lengths are in the node's units: scaled to world like cluster radii.
    const double scale = std::cbrt(std::fabs(glm::determinant(glm::mat3(xf))));
    g.sphereCenter = glm::vec3(xf * glm::vec4(g.sphereCenter, 1.0f));
    g.sphereRadius *= float(scale);
    const Place place{xf, scale};
    VKH_TRY(f.number("length", g.length, {0.0, 1e6, true}));
    g.length *= scale;
    VKH_TRY(f.number("gravity", g.gravity, {0.0, 1.0}));
    VKH_TRY(place.direction(f, "comb", g.comb, false));
    VKH_TRY(f.number("curl", g.curl, {0.0, 1.0}));
    VKH_TRY(f.number("curlWaves", g.curlWaves, {0.0, 100.0}));
    VKH_TRY(f.number("flatten", g.flatten, {1.0, 20.0}));
    VKH_TRY(f.number("wrap", g.wrap, {0.0, 1.0}));
    VKH_TRY(f.number("lift", g.lift, {0.0, 10.0}));
    VKH_TRY(f.number("gap", g.gap, {0.0, 1.0}));
    g.gap *= scale;
    VKH_TRY(f.number("clump", g.clump, {0.0, 1.0}));
    VKH_TRY(f.number("backstep", g.backstep, {0.0, 3.0}));
    VKH_TRY(f.number("tipScale", g.tipScale, {0.0, 10.0, true}));
    if (const Json::Value* r = f.get("radius")) {
        if (!r->isArray() || r->size() != 2)
            return f.error(*r, "field '" + f.fieldName("radius") + "': expected [root, tip]");
        auto a = jsonFiniteNumber(c.doc, (*r)[0], f.fieldName("radius"));
        auto b = jsonFiniteNumber(c.doc, (*r)[1], f.fieldName("radius"));
        if (!a)
            return a.error();
        if (!b)
            return b.error();
        if (!(*a > 0 && *b > 0))
            return f.error(*r, "field '" + f.fieldName("radius") + "': radii must be > 0");
        g.rootRadius = *a * scale, g.tipRadius = *b * scale;
    }
    if (const Json::Value* pv = f.get("parting"))
        VKH_TRY(parseParting(place, JsonFields(c.doc, *pv, f.fieldName("parting")), g));
    if (const Json::Value* wv = f.get("within"))
        VKH_TRY(parseWithin(place, JsonFields(c.doc, *wv, f.fieldName("within")), g));
    if (const Json::Value* tv = f.get("tie"))
        VKH_TRY(parseTie(place, *tv, f.fieldName("tie"), JsonFields(c.doc, *tv, f.fieldName("tie")),
                         g));
    if (const Json::Value* a = f.get("attributes"))
        VKH_TRY(parseAttributes(c, *a, f.fieldName("attributes"), g.attributes));
    VKH_TRY(f.rejectUnknown());
    if (g.attributes.texture.empty())
        return f.error(v, "field '" + path + "': no texture for the grown clusters");
    c.scene.growth.push_back(std::move(g));
    return {};
}

} // namespace vkh::scene_parse
