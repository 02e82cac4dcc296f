#include "engine/scene/scene.h"

#include "common/atomic_file.h"
#include "common/json_doc.h"

#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>

namespace vkh {
namespace fs = std::filesystem;

namespace {

struct Ctx {
    const JsonDoc& doc;
    fs::path dir;
    Scene& scene;
};

Result<glm::dvec3> vec3At(const JsonDoc& doc, const Json::Value& v, const std::string& field) {
    if (!v.isArray() || v.size() != 3)
        return makeError(doc.where(v), ": field '", field, "': expected [x, y, z]");
    glm::dvec3 out(0.0);
    for (Json::ArrayIndex i = 0; i < 3; ++i) {
        auto c = jsonFiniteNumber(doc, v[i], field);
        if (!c)
            return c.error();
        out[int(i)] = *c;
    }
    return out;
}

Status vec3Field(JsonFields& f, const char* key, glm::vec3& out) {
    const Json::Value* v = f.get(key);
    if (!v)
        return {};
    auto r = vec3At(f.doc(), *v, f.fieldName(key));
    if (!r)
        return r.error();
    out = glm::vec3(*r);
    return {};
}

Status pathField(Ctx& c, JsonFields& f, const char* key, std::string& out, const char* what) {
    std::string rel;
    VKH_TRY(f.string(key, rel));
    if (rel.empty())
        return {};
    fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : c.dir / rel;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
        return f.error(*f.get(key), "field '" + f.fieldName(key) + "': " + what + " '" + rel +
                                        "' not found (looked for " + p.string() + ")");
    out = p.lexically_normal().string();
    return {};
}

Status parseAttributes(Ctx& c, const Json::Value& v, const std::string& path, HairAttributes& a) {
    JsonFields f(c.doc, v, path);
    VKH_TRY(f.isObject());
    VKH_TRY(vec3Field(f, "hairColor", a.shading.hairColor));
    auto num = [&](const char* key, float& out, NumberRange r) -> Status {
        double d = out;
        VKH_TRY(f.number(key, d, r));
        out = float(d);
        return {};
    };
    VKH_TRY(num("ambient", a.shading.ambient, {0.0, 10.0}));
    VKH_TRY(num("kd", a.shading.kd, {0.0, 10.0}));
    VKH_TRY(num("ks", a.shading.ks, {0.0, 10.0}));
    VKH_TRY(num("exponent", a.shading.exponent, {0.0, 10000.0}));
    VKH_TRY(num("densityScale", a.shading.densityScale, {0.0, 1000.0}));
    VKH_TRY(num("lobeShift", a.shading.lobeShiftDegrees, {-45.0, 45.0}));
    VKH_TRY(num("lobeWidth", a.shading.lobeWidthDegrees, {0.5, 60.0}));
    VKH_TRY(num("transmission", a.shading.transmission, {0.0, 10.0}));
    if (f.get("model")) {
        std::string model;
        VKH_TRY(f.string("model", model));
        if (model == "lobes")
            a.shading.model = Shading::Model::kLobes;
        else if (model == "kajiya-kay")
            a.shading.model = Shading::Model::kKajiyaKay;
        else
            return f.error(*f.get("model"), "field '" + f.fieldName("model") +
                                                "': expected \"kajiya-kay\" or \"lobes\", got \"" +
                                                model + "\"");
    }
    VKH_TRY(f.number("repeatLength", a.repeatLength, {0.0, 1e6, true}));
    if (f.get("tiling")) {
        std::string tiling;
        VKH_TRY(f.string("tiling", tiling));
        if (tiling == "mirror")
            a.tiling = HairAttributes::Tiling::kMirror;
        else if (tiling == "repeat")
            a.tiling = HairAttributes::Tiling::kRepeat;
        else if (tiling == "once")
            a.tiling = HairAttributes::Tiling::kOnce;
        else
            return f.error(*f.get("tiling"),
                           "field '" + f.fieldName("tiling") +
                               "': expected \"mirror\", \"repeat\" or \"once\", got \"" + tiling +
                               "\"");
    }
    VKH_TRY(f.string("texture", a.texture));
    if (!a.texture.empty() && !c.scene.textures.count(a.texture))
        return f.error(*f.get("texture"), "field '" + f.fieldName("texture") +
                                              "': no texture named '" + a.texture + "'");
    return f.rejectUnknown();
}

Result<glm::mat4> parseTransform(Ctx& c, const Json::Value& v, const std::string& path) {
    JsonFields f(c.doc, v, path);
    VKH_TRY(f.isObject());
    glm::vec3 t(0.0f), s(1.0f);
    glm::mat4 m(1.0f);
    if (const Json::Value* mv = f.get("matrix")) {
        // 16 numbers, column-major (as glTF), applied before translate/rotate/scale.
        if (!mv->isArray() || mv->size() != 16)
            return f.error(*mv, "field '" + f.fieldName("matrix") + "': expected 16 numbers");
        for (Json::ArrayIndex i = 0; i < 16; ++i) {
            auto x = jsonFiniteNumber(c.doc, (*mv)[i], f.fieldName("matrix"));
            if (!x)
                return x.error();
            m[int(i / 4)][int(i % 4)] = float(*x);
        }
    }
    VKH_TRY(vec3Field(f, "translate", t));
    m = glm::translate(m, t);
    if (const Json::Value* r = f.get("rotate")) {
        if (!r->isArray() || r->size() != 4)
            return f.error(*r,
                           "field '" + f.fieldName("rotate") + "': expected [degrees, x, y, z]");
        double ang[4];
        for (Json::ArrayIndex i = 0; i < 4; ++i) {
            auto x = jsonFiniteNumber(c.doc, (*r)[i], f.fieldName("rotate"));
            if (!x)
                return x.error();
            ang[i] = *x;
        }
        glm::vec3 axis{float(ang[1]), float(ang[2]), float(ang[3])};
        if (glm::length(axis) < 1e-9f)
            return f.error(*r, "field '" + f.fieldName("rotate") + "': the axis cannot be zero");
        m = glm::rotate(m, glm::radians(float(ang[0])), glm::normalize(axis));
    }
    if (const Json::Value* sv = f.get("scale")) {
        if (sv->isNumeric()) {
            auto x = jsonFiniteNumber(c.doc, *sv, f.fieldName("scale"));
            if (!x)
                return x.error();
            s = glm::vec3(float(*x));
        } else {
            auto x = vec3At(c.doc, *sv, f.fieldName("scale"));
            if (!x)
                return x.error();
            s = glm::vec3(*x);
        }
        if (s.x == 0.0f || s.y == 0.0f || s.z == 0.0f)
            return f.error(*sv, "field '" + f.fieldName("scale") + "': scale cannot be zero");
        m = glm::scale(m, s);
    }
    VKH_TRY(f.rejectUnknown());
    return m;
}

Status parseCluster(Ctx& c, const Json::Value& v, const std::string& path, const glm::mat4& xf,
                    const HairAttributes& inherited, const std::string& node) {
    JsonFields f(c.doc, v, path);
    VKH_TRY(f.isObject());
    SceneCluster out;
    out.node = node;
    out.attributes = inherited;
    const Json::Value* pts = f.get("points");
    if (!pts)
        return f.error(v, "field '" + path + "': missing 'points' (the trajectory)");
    if (!pts->isArray() || pts->size() < 2)
        return f.error(*pts, "field '" + f.fieldName("points") +
                                 "': a trajectory needs at least two control points");
    for (Json::ArrayIndex i = 0; i < pts->size(); ++i) {
        auto p = vec3At(c.doc, (*pts)[i], f.fieldName("points") + "[" + std::to_string(i) + "]");
        if (!p)
            return p.error();
        out.shape.trajectory.push_back(glm::dvec3(xf * glm::vec4(glm::vec3(*p), 1.0f)));
    }
    VKH_TRY(f.number("tension", out.shape.tension, {texelgen::kMinTension, texelgen::kMaxTension}));
    if (const Json::Value* r = f.get("radius")) {
        const double scale = std::cbrt(std::fabs(glm::determinant(glm::mat3(xf))));
        if (r->isNumeric()) {
            auto x = jsonFiniteNumber(c.doc, *r, f.fieldName("radius"));
            if (!x)
                return x.error();
            out.shape.rootRadius = out.shape.tipRadius = *x;
        } else if (r->isArray() && r->size() == 2) {
            for (Json::ArrayIndex i = 0; i < 2; ++i) {
                auto x = jsonFiniteNumber(c.doc, (*r)[i], f.fieldName("radius"));
                if (!x)
                    return x.error();
                (i ? out.shape.tipRadius : out.shape.rootRadius) = *x;
            }
        } else {
            return f.error(*r, "field '" + f.fieldName("radius") + "': expected R or [root, tip]");
        }
        if (!(out.shape.rootRadius > 0.0 && out.shape.tipRadius > 0.0))
            return f.error(*r, "field '" + f.fieldName("radius") + "': radii must be > 0");
        out.shape.rootRadius *= scale;
        out.shape.tipRadius *= scale;
    }
    VKH_TRY(f.number("aspect", out.shape.aspect, {0.0, 100.0, true}));
    VKH_TRY(f.number("bend", out.shape.bend, {-1e6, 1e6}));
    out.shape.bend /= std::cbrt(std::fabs(glm::determinant(glm::mat3(xf)))); // a curvature: 1/length
    double twistDeg = 0.0;
    VKH_TRY(f.number("twist", twistDeg, {-36000.0, 36000.0}));
    out.shape.twist = twistDeg * 3.14159265358979323846 / 180.0;
    std::string frames = "rmf";
    VKH_TRY(f.string("frames", frames));
    if (frames == "rmf")
        out.shape.frames = FrameMethod::kRotationMinimizing;
    else if (frames == "frenet")
        out.shape.frames = FrameMethod::kFrenet;
    else
        return f.error(*f.get("frames"), "field '" + f.fieldName("frames") +
                                             "': expected \"rmf\" or \"frenet\", got \"" + frames +
                                             "\"");
    if (const Json::Value* a = f.get("attributes"))
        VKH_TRY(parseAttributes(c, *a, f.fieldName("attributes"), out.attributes));
    VKH_TRY(f.rejectUnknown());
    if (out.attributes.texture.empty())
        return f.error(v, "field '" + path +
                              "': no texture for this cluster (set "
                              "'attributes.texture' here or on a parent node)");
    c.scene.clusters.push_back(std::move(out));
    return {};
}

Status parseGrow(Ctx& c, const Json::Value& v, const std::string& path, const glm::mat4& xf,
                 const HairAttributes& inherited, const std::string& node) {
    JsonFields f(c.doc, v, path);
    VKH_TRY(f.isObject());
    GrowRule g;
    g.node = node;
    g.transform = xf;
    g.attributes = inherited;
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
    } else {
        return f.error(v, "field '" + path + "': missing 'from' (a mesh region or a sphere)");
    }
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
    auto point = [&](JsonFields& ff, const char* key, glm::vec3& out) -> Status {
        VKH_TRY(vec3Field(ff, key, out));
        out = glm::vec3(xf * glm::vec4(out, 1.0f));
        return {};
    };
    auto direction = [&](JsonFields& ff, const char* key, glm::vec3& out, bool unit) -> Status {
        if (!ff.get(key))
            return {};
        glm::vec3 d(0.0f);
        VKH_TRY(vec3Field(ff, key, d));
        if (unit && glm::length(d) < 1e-9f)
            return ff.error(*ff.get(key), "field '" + ff.fieldName(key) + "': the direction cannot be zero");
        out = glm::mat3(xf) * d;
        if (unit)
            out = glm::normalize(out);
        return {};
    };
    VKH_TRY(f.number("length", g.length, {0.0, 1e6, true}));
    g.length *= scale;
    VKH_TRY(f.number("gravity", g.gravity, {0.0, 1.0}));
    VKH_TRY(direction(f, "comb", g.comb, false));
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
    if (const Json::Value* pv = f.get("parting")) {
        JsonFields pf(c.doc, *pv, f.fieldName("parting"));
        VKH_TRY(pf.isObject());
        g.parting = true;
        VKH_TRY(point(pf, "point", g.partingPoint));
        VKH_TRY(direction(pf, "normal", g.partingNormal, true));
        VKH_TRY(pf.number("weight", g.partingWeight, {0.0, 100.0}));
        VKH_TRY(pf.boolean("roots", g.partingRoots));
        VKH_TRY(pf.rejectUnknown());
    }
    if (const Json::Value* wv = f.get("within")) {
        JsonFields wf(c.doc, *wv, f.fieldName("within"));
        VKH_TRY(wf.isObject());
        g.within = true;
        VKH_TRY(point(wf, "min", g.withinMin));
        VKH_TRY(point(wf, "max", g.withinMax));
        glm::vec3 lo = glm::min(g.withinMin, g.withinMax), hi = glm::max(g.withinMin, g.withinMax);
        g.withinMin = lo, g.withinMax = hi;
        VKH_TRY(wf.rejectUnknown());
    }
    if (const Json::Value* tv = f.get("tie")) {
        JsonFields tf(c.doc, *tv, f.fieldName("tie"));
        VKH_TRY(tf.isObject());
        g.tie.enabled = true;
        if (!tf.get("point"))
            return tf.error(*tv, "field '" + f.fieldName("tie") + "': missing 'point' (where the clusters are gathered)");
        VKH_TRY(point(tf, "point", g.tie.point));
        VKH_TRY(tf.number("radius", g.tie.radius, {0.0, 1e6, true}));
        g.tie.radius *= scale;
        VKH_TRY(tf.number("at", g.tie.at, {0.0, 0.95}));
        VKH_TRY(tf.number("spread", g.tie.spread, {0.1, 20.0}));
        std::string style = "ponytail";
        VKH_TRY(tf.string("style", style));
        if (style == "braid")
            g.tie.braid = true;
        else if (style != "ponytail")
            return tf.error(*tf.get("style"), "field '" + tf.fieldName("style") +
                                                   "': expected \"ponytail\" or \"braid\", got \"" + style + "\"");
        VKH_TRY(tf.number("turns", g.tie.braidTurns, {0.0, 100.0}));
        VKH_TRY(tf.rejectUnknown());
    }
    if (const Json::Value* a = f.get("attributes"))
        VKH_TRY(parseAttributes(c, *a, f.fieldName("attributes"), g.attributes));
    VKH_TRY(f.rejectUnknown());
    if (g.attributes.texture.empty())
        return f.error(v, "field '" + path + "': no texture for the grown clusters");
    c.scene.growth.push_back(std::move(g));
    return {};
}

Status parseNode(Ctx& c, const Json::Value& v, const std::string& path, const glm::mat4& parent,
                 const HairAttributes& inherited, int depth) {
    if (depth > 64)
        return makeError(c.doc.where(v), ": nodes nested deeper than 64 levels");
    JsonFields f(c.doc, v, path);
    VKH_TRY(f.isObject());
    std::string name = path;
    VKH_TRY(f.string("name", name));
    glm::mat4 xf = parent;
    if (const Json::Value* t = f.get("transform")) {
        auto m = parseTransform(c, *t, f.fieldName("transform"));
        if (!m)
            return m.error();
        xf = parent * *m;
    }
    HairAttributes attrs = inherited;
    if (const Json::Value* a = f.get("attributes"))
        VKH_TRY(parseAttributes(c, *a, f.fieldName("attributes"), attrs));
    if (const Json::Value* m = f.get("mesh")) {
        JsonFields mf(c.doc, *m, f.fieldName("mesh"));
        VKH_TRY(mf.isObject());
        SceneMesh mesh;
        mesh.node = name;
        mesh.transform = xf;
        VKH_TRY(pathField(c, mf, "file", mesh.file, "mesh file"));
        double radius = 0.0;
        VKH_TRY(mf.number("sphere", radius, {0.0, 1e6, true}));
        mesh.sphereRadius = float(radius);
        if (const Json::Value* col = mf.get("color")) {
            auto rgb = vec3At(c.doc, *col, mf.fieldName("color"));
            if (!rgb)
                return rgb.error();
            mesh.color = glm::vec4(glm::vec3(*rgb), 1.0f);
        }
        if (mesh.file.empty() == (mesh.sphereRadius == 0.0f))
            return mf.error(*m, "field '" + f.fieldName("mesh") +
                                    "': give either a glTF 'file' or a 'sphere' radius");
        std::string ext = fs::path(mesh.file).extension().string();
        if (!mesh.file.empty() && ext != ".gltf" && ext != ".glb")
            return mf.error(*mf.get("file"),
                            "field '" + mf.fieldName("file") + "': expected a .gltf or .glb file");
        VKH_TRY(mf.rejectUnknown());
        c.scene.meshes.push_back(mesh);
    }
    if (const Json::Value* cl = f.get("clusters")) {
        if (!cl->isArray())
            return f.error(*cl, "field '" + f.fieldName("clusters") + "': expected an array");
        for (Json::ArrayIndex i = 0; i < cl->size(); ++i)
            VKH_TRY(parseCluster(c, (*cl)[i],
                                 f.fieldName("clusters") + "[" + std::to_string(i) + "]", xf, attrs,
                                 name));
    }
    if (const Json::Value* g = f.get("grow")) {
        if (g->isArray()) {
            for (Json::ArrayIndex i = 0; i < g->size(); ++i)
                VKH_TRY(parseGrow(c, (*g)[i], f.fieldName("grow") + "[" + std::to_string(i) + "]",
                                  xf, attrs, name));
        } else {
            VKH_TRY(parseGrow(c, *g, f.fieldName("grow"), xf, attrs, name));
        }
    }
    if (const Json::Value* ch = f.get("children")) {
        if (!ch->isArray())
            return f.error(*ch, "field '" + f.fieldName("children") + "': expected an array");
        for (Json::ArrayIndex i = 0; i < ch->size(); ++i)
            VKH_TRY(parseNode(c, (*ch)[i], f.fieldName("children") + "[" + std::to_string(i) + "]",
                              xf, attrs, depth + 1));
    }
    return f.rejectUnknown();
}

} // namespace

namespace {
Result<Scene> parseSceneValues(const JsonDoc* doc);
}

Result<Scene> parseScene(const std::string& text, const std::string& fileName) {
    auto doc = JsonDoc::parse(text, fileName);
    if (!doc)
        return doc.error();
    return guardJson(fileName, [&] { return parseSceneValues(&*doc); });
}

namespace {
Result<Scene> parseSceneValues(const JsonDoc* doc) {
    Scene scene;
    scene.file = doc->fileName();
    scene.source = doc->root();
    Ctx c{*doc, fs::path(doc->fileName()).parent_path(), scene};
    JsonFields f(*doc, doc->root(), "");
    VKH_TRY(f.isObject());
    std::string format;
    VKH_TRY(f.string("format", format));
    if (format != "vkhair-scene")
        return makeError(doc->where(f.has("format") ? *f.get("format") : doc->root()),
                         ": field 'format': expected \"vkhair-scene\"");
    int64_t version = 1;
    VKH_TRY(f.integer("version", version, 1, 1));
    if (const Json::Value* im = f.get("image")) {
        JsonFields imf(*doc, *im, "image");
        VKH_TRY(imf.isObject());
        int64_t w = scene.width, h = scene.height;
        VKH_TRY(imf.integer("width", w, 1, 16384));
        VKH_TRY(imf.integer("height", h, 1, 16384));
        scene.width = uint32_t(w), scene.height = uint32_t(h);
        if (const Json::Value* bg = imf.get("background")) {
            if (!bg->isArray() || bg->size() != 4)
                return imf.error(*bg, "field 'image.background': expected [r, g, b, a]");
            for (Json::ArrayIndex i = 0; i < 4; ++i) {
                auto x = jsonFiniteNumber(*doc, (*bg)[i], "image.background");
                if (!x)
                    return x.error();
                scene.background[int(i)] = float(*x);
            }
        }
        VKH_TRY(imf.rejectUnknown());
    }
    if (const Json::Value* cam = f.get("camera")) {
        JsonFields cf(*doc, *cam, "camera");
        VKH_TRY(cf.isObject());
        if (const Json::Value* orbit = cf.get("orbit")) {
            JsonFields of(*doc, *orbit, "camera.orbit");
            VKH_TRY(of.isObject());
            glm::vec3 target(0.0f);
            double az = 30, el = 20, dist = 2.2;
            VKH_TRY(vec3Field(of, "target", target));
            VKH_TRY(of.number("azimuth", az, {-3600, 3600}));
            VKH_TRY(of.number("elevation", el, {-89.9, 89.9}));
            VKH_TRY(of.number("distance", dist, {0.0, 1e6, true}));
            VKH_TRY(of.rejectUnknown());
            scene.camera = Camera::orbit(target, float(az), float(el), float(dist));
        }
        VKH_TRY(vec3Field(cf, "eye", scene.camera.eye));
        VKH_TRY(vec3Field(cf, "target", scene.camera.target));
        VKH_TRY(vec3Field(cf, "up", scene.camera.up));
        double fov = scene.camera.fovYDegrees;
        VKH_TRY(cf.number("fov", fov, {1.0, 179.0}));
        scene.camera.fovYDegrees = float(fov);
        VKH_TRY(cf.rejectUnknown());
        if (glm::length(scene.camera.eye - scene.camera.target) < 1e-6f)
            return cf.error(*cam, "field 'camera': the eye must differ from the target");
    }
    if (const Json::Value* ls = f.get("lights")) {
        if (!ls->isArray() || ls->size() > VKH_MAX_LIGHTS)
            return f.error(*ls, "field 'lights': expected an array of at most " +
                                    std::to_string(VKH_MAX_LIGHTS) + " lights");
        for (Json::ArrayIndex i = 0; i < ls->size(); ++i) {
            std::string lp = "lights[" + std::to_string(i) + "]";
            JsonFields lf(*doc, (*ls)[i], lp);
            VKH_TRY(lf.isObject());
            std::string type = "directional";
            VKH_TRY(lf.string("type", type));
            Light l;
            l.point = type == "point";
            if (type != "point" && type != "directional")
                return lf.error(*lf.get("type"),
                                "field '" + lp + ".type': expected \"directional\" or \"point\"");
            VKH_TRY(vec3Field(lf, l.point ? "position" : "direction", l.vector));
            VKH_TRY(vec3Field(lf, "color", l.color));
            VKH_TRY(lf.boolean("shadow", l.shadow));
            VKH_TRY(lf.rejectUnknown());
            scene.lights.push_back(l);
        }
    } else {
        scene.lights = RenderSettings{}.lights;
    }
    if (const Json::Value* sv = f.get("shadows")) {
        JsonFields sf(*doc, *sv, "shadows");
        VKH_TRY(sf.isObject());
        VKH_TRY(sf.boolean("enabled", scene.shadows));
        int64_t res = scene.shadowResolution;
        VKH_TRY(sf.integer("resolution", res, 8, 256));
        scene.shadowResolution = uint32_t(res);
        VKH_TRY(sf.rejectUnknown());
    }
    if (const Json::Value* tx = f.get("textures")) {
        if (!tx->isObject())
            return f.error(*tx, "field 'textures': expected an object of named textures");
        for (auto it = tx->begin(); it != tx->end(); ++it) {
            std::string name = it.name();
            JsonFields tf(*doc, *it, "textures." + name);
            VKH_TRY(tf.isObject());
            TextureSource src;
            VKH_TRY(pathField(c, tf, "file", src.file, "texture file"));
            if (const Json::Value* rec = tf.get("recipe")) {
                auto r = texelgen::parseRecipeValue(*doc, *rec, "textures." + name + ".recipe");
                if (!r)
                    return r.error();
                src.recipe = *r;
            }
            VKH_TRY(tf.rejectUnknown());
            if (src.file.empty() == !src.recipe.has_value())
                return tf.error(*it, "field 'textures." + name +
                                         "': give either a 'file' or a 'recipe'");
            scene.textures[name] = src;
        }
    }
    HairAttributes root;
    if (const Json::Value* a = f.get("attributes"))
        VKH_TRY(parseAttributes(c, *a, "attributes", root));
    if (const Json::Value* nodes = f.get("nodes")) {
        if (!nodes->isArray())
            return f.error(*nodes, "field 'nodes': expected an array");
        for (Json::ArrayIndex i = 0; i < nodes->size(); ++i)
            VKH_TRY(parseNode(c, (*nodes)[i], "nodes[" + std::to_string(i) + "]", glm::mat4(1.0f),
                              root, 0));
    }
    VKH_TRY(f.rejectUnknown());
    return scene;
}
} // namespace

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
    Json::Value bg(Json::arrayValue);
    for (int i = 0; i < 4; ++i)
        bg.append(s.background[i]);
    j["image"]["background"] = bg;
    j["camera"]["eye"] = vec(glm::dvec3(s.camera.eye));
    j["camera"]["target"] = vec(glm::dvec3(s.camera.target));
    j["camera"]["up"] = vec(glm::dvec3(s.camera.up));
    j["camera"]["fov"] = s.camera.fovYDegrees;
    Json::Value lights(Json::arrayValue);
    for (const Light& l : s.lights) {
        Json::Value lj(Json::objectValue);
        lj["type"] = l.point ? "point" : "directional";
        lj[l.point ? "position" : "direction"] = vec(glm::dvec3(l.vector));
        lj["color"] = vec(glm::dvec3(l.color));
        lj["shadow"] = l.shadow;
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

Result<Scene> loadScene(const std::string& path) {
    auto text = readFileText(path);
    if (!text)
        return text.error();
    return parseScene(*text, path);
}

} // namespace vkh
