// The scene's "drape" rule: short hair by cloth drape (docs/scene-format.md).
#include "common/json_doc.h"
#include "engine/scene/scene_parse.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace vkh::scene_parse {

namespace {

// [a, b] of positive numbers, or one number for both.
Status pairField(JsonFields& f, const char* key, double& a, double& b, double lo, double hi) {
    const Json::Value* v = f.get(key);
    if (!v)
        return {};
    auto one = [&](const Json::Value& x) -> Result<double> {
        auto d = jsonFiniteNumber(f.doc(), x, f.fieldName(key));
        if (!d)
            return d.error();
        if (!(*d >= lo && *d <= hi))
            return f.error(x, "field '" + f.fieldName(key) + "': must be in [" +
                                  std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                                  std::to_string(*d));
        return *d;
    };
    if (v->isArray() && v->size() == 2) {
        auto x = one((*v)[0]), y = one((*v)[1]);
        if (!x)
            return x.error();
        if (!y)
            return y.error();
        a = *x, b = *y;
        return {};
    }
    if (v->isNumeric()) {
        auto x = one(*v);
        if (!x)
            return x.error();
        a = b = *x;
        return {};
    }
    return f.error(*v, "field '" + f.fieldName(key) + "': expected a number or [a, b]");
}

} // namespace

Status parseDrape(Ctx& c, const Json::Value& v, const std::string& path, const glm::mat4& xf,
                  const HairAttributes& inherited, const std::string& node) {
    JsonFields f(c.doc, v, path);
    VKH_TRY(f.isObject());
    DrapeRule r;
    r.where = c.doc.where(v);
    r.node = node;
    r.attributes = inherited;
    if (const Json::Value* from = f.get("from")) {
        JsonFields ff(c.doc, *from, f.fieldName("from"));
        VKH_TRY(ff.isObject());
        VKH_TRY(ff.string("mesh", r.mesh));
        VKH_TRY(ff.string("material", r.material));
        VKH_TRY(ff.rejectUnknown());
    }
    if (r.mesh.empty() || r.material.empty())
        return f.error(v, "field '" + path +
                              "': needs 'from' with a 'mesh' (that the grid falls on) and a "
                              "'material' (the hair region on it)");
    // Lengths in the node's units, scaled to world as cluster radii are.
    const double scale = std::cbrt(std::fabs(glm::determinant(glm::mat3(xf))));
    DrapeSettings& d = r.drape;
    glm::vec3 centre(d.centre);
    if (!f.get("centre"))
        return f.error(v,
                       "field '" + path + "': missing 'centre' (where the grid is dropped from)");
    VKH_TRY(vec3Field(f, "centre", centre));
    d.centre = glm::dvec3(xf * glm::vec4(centre, 1.0f));
    VKH_TRY(pairField(f, "size", d.size.x, d.size.y, 1e-6, 1e6));
    d.size *= scale;
    double gx = d.nx, gz = d.nz;
    VKH_TRY(pairField(f, "grid", gx, gz, 2, 256));
    if (gx != std::floor(gx) || gz != std::floor(gz))
        return f.error(*f.get("grid"),
                       "field '" + f.fieldName("grid") + "': expected whole numbers");
    d.nx = uint32_t(gx), d.nz = uint32_t(gz);
    int64_t steps = d.maxSteps;
    VKH_TRY(f.integer("steps", steps, 1, 1'000'000));
    d.maxSteps = uint32_t(steps);
    VKH_TRY(f.number("friction", d.friction, {0.0, 1.0}));
    VKH_TRY(f.number("damping", d.damping, {0.0, 100.0}));
    VKH_TRY(f.number("thickness", d.thickness, {0.0, 0.1}));
    VKH_TRY(f.number("snap", d.snap, {0.0, 4.0}));
    d.thickness *= scale;
    ShellSettings& s = r.shell;
    VKH_TRY(f.number("height", s.height, {0.0, 1e6, true}));
    s.height *= scale;
    VKH_TRY(f.number("heightJitter", s.heightJitter, {0.0, 1.0}));
    if (f.get("lean")) {
        glm::vec3 lean(0.0f);
        VKH_TRY(vec3Field(f, "lean", lean));
        s.lean = glm::dvec3(glm::mat3(xf) * lean) / scale;
    }
    int64_t seed = int64_t(s.seed), layers = s.layers;
    VKH_TRY(f.integer("seed", seed, 0, INT64_MAX));
    VKH_TRY(f.integer("layers", layers, 1, 64));
    s.seed = uint64_t(seed), s.layers = uint32_t(layers);
    VKH_TRY(f.number("tile", s.tileCells, {0.0, 1e4, true}));
    VKH_TRY(f.rejectUnknown());
    if (auto ok = validateDrape(d, r.where + ": field '" + path + "'"); !ok)
        return ok.error();
    c.scene.drapes.push_back(std::move(r));
    return {};
}

} // namespace vkh::scene_parse
