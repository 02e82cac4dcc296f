#include "engine/scene/scene.h"

#include "common/atomic_file.h"
#include "common/json_doc.h"
#include "engine/scene/scene_parse.h"

#include <cmath>
#include <filesystem>
#include <glm/common.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/vector_relational.hpp>

namespace vkh {
namespace fs = std::filesystem;

namespace scene_parse {

namespace {

// A finite number within ±kMaxSceneCoordinate: past it the float geometry
// overflows (a point at 1e300 became inf, and its spline NaN); no position,
// colour, direction, scale or matrix entry needs it.
Result<double> sceneNumber(const JsonDoc& doc, const Json::Value& v, const std::string& field) {
    auto x = jsonFiniteNumber(doc, v, field);
    if (x && !(std::fabs(*x) <= kMaxSceneCoordinate))
        return makeError(doc.where(v), ": field '", field, "': ", *x, " is beyond the ±",
                         kMaxSceneCoordinate, " a scene's numbers may hold (metres)");
    return x;
}

} // namespace

Result<glm::dvec3> vec3At(const JsonDoc& doc, const Json::Value& v, const std::string& field) {
    if (!v.isArray() || v.size() != 3)
        return makeError(doc.where(v), ": field '", field, "': expected [x, y, z]");
    glm::dvec3 out(0.0);
    for (Json::ArrayIndex i = 0; i < 3; ++i) {
        auto c = sceneNumber(doc, v[i], field);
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
    VKH_TRY(f.number("textureOffset", a.textureOffset, {-1e6, 1e6}));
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
    if (f.get("tilesAcross")) {
        double n = a.tilesAcross;
        VKH_TRY(f.number("tilesAcross", n, {1.0, double(HairAttributes::kMaxTilesAcross)}));
        if (n != std::floor(n))
            return f.error(*f.get("tilesAcross"), "field '" + f.fieldName("tilesAcross") +
                                                      "': expected a whole number of tiles, got " +
                                                      std::to_string(n));
        a.tilesAcross = int(n);
    }
    if (f.get("rootFade")) {
        double fade = 0.0;
        VKH_TRY(f.number("rootFade", fade, {0.0, kMaxRootFade}));
        a.rootFade = fade;
    }
    if (f.get("tipFade")) {
        double fade = 0.0;
        VKH_TRY(f.number("tipFade", fade, {0.0, kMaxTipFade}));
        a.tipFade = fade;
    }
    VKH_TRY(f.string("texture", a.texture));
    if (!a.texture.empty() && !c.scene.textures.count(a.texture))
        return f.error(*f.get("texture"), "field '" + f.fieldName("texture") +
                                              "': no texture named '" + a.texture + "'");
    return f.rejectUnknown();
}

} // namespace scene_parse

namespace {
using namespace scene_parse;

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
            auto x = sceneNumber(c.doc, (*mv)[i], f.fieldName("matrix"));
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
            auto x = sceneNumber(c.doc, *sv, f.fieldName("scale"));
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
    const float det = glm::determinant(glm::mat3(m));
    if (!std::isfinite(det) || std::fabs(det) < 1e-12f)
        return f.error(v, "field '" + path + "': the transform is degenerate (it flattens space)");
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
        const glm::dvec3 w(xf * glm::vec4(glm::vec3(*p), 1.0f));
        // Nested transforms multiply: the world point is bounded too.
        if (!(glm::all(glm::lessThanEqual(glm::abs(w), glm::dvec3(kMaxWorldCoordinate)))))
            return makeError(c.doc.where((*pts)[i]), ": field '", f.fieldName("points"), "[", i,
                             "]': the node transforms put this point at (", w.x, ", ", w.y, ", ",
                             w.z, "), beyond the ±", kMaxWorldCoordinate,
                             " the renderer holds (metres)");
        out.shape.trajectory.push_back(w);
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
    if (const Json::Value* prof = f.get("profile")) {
        // [[u, radius], ...]: u ascending in [0, 1], radii > 0 (scaled as `radius`).
        const std::string name = f.fieldName("profile");
        if (!prof->isArray() || prof->size() < 2 || prof->size() > kMaxRadiusProfile)
            return f.error(*prof, "field '" + name + "': expected 2 … " +
                                      std::to_string(kMaxRadiusProfile) + " [u, radius] pairs");
        const double scale = std::cbrt(std::fabs(glm::determinant(glm::mat3(xf))));
        for (Json::ArrayIndex i = 0; i < prof->size(); ++i) {
            const Json::Value& e = (*prof)[i];
            const std::string at = name + "[" + std::to_string(i) + "]";
            if (!e.isArray() || e.size() != 2)
                return f.error(e, "field '" + at + "': expected [u, radius]");
            auto u = jsonFiniteNumber(c.doc, e[0], at);
            if (!u)
                return u.error();
            auto r = jsonFiniteNumber(c.doc, e[1], at);
            if (!r)
                return r.error();
            const double lastU =
                out.shape.radiusProfile.empty() ? 0.0 : out.shape.radiusProfile.back().x;
            if (!(*u >= lastU && *u <= 1.0))
                return f.error(e, "field '" + at + "': u must ascend within [0, 1], got " +
                                      std::to_string(*u));
            if (!(*r > 0.0))
                return f.error(e, "field '" + at + "': the radius must be > 0");
            out.shape.radiusProfile.push_back({*u, *r * scale});
        }
    }
    if (f.has("normal")) {
        glm::vec3 n;
        VKH_TRY(vec3Field(f, "normal", n));
        const glm::vec3 w = glm::mat3(xf) * n;
        if (!(glm::length(w) > 1e-12f))
            return f.error(*f.get("normal"), "field '" + f.fieldName("normal") +
                                                 "': the root normal must not be zero");
        out.shape.startNormal = glm::dvec3(glm::normalize(w));
    }
    VKH_TRY(f.number("aspect", out.shape.aspect, {0.0, 100.0, true}));
    VKH_TRY(f.number("bend", out.shape.bend, {-1e6, 1e6}));
    out.shape.bend /=
        std::cbrt(std::fabs(glm::determinant(glm::mat3(xf)))); // a curvature: 1/length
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

// A node's "mesh": a glTF file or a procedural sphere, in the node's transform.
Status parseMesh(Ctx& c, JsonFields& f, const Json::Value& m, const std::string& name,
                 const glm::mat4& xf) {
    JsonFields mf(c.doc, m, f.fieldName("mesh"));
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
        return mf.error(m, "field '" + f.fieldName("mesh") +
                               "': give either a glTF 'file' or a 'sphere' radius");
    std::string ext = fs::path(mesh.file).extension().string();
    if (!mesh.file.empty() && ext != ".gltf" && ext != ".glb")
        return mf.error(*mf.get("file"),
                        "field '" + mf.fieldName("file") + "': expected a .gltf or .glb file");
    VKH_TRY(mf.rejectUnknown());
    c.scene.meshes.push_back(mesh);
    return {};
}

// A node's "strands": a .hair or .data file drawn as it is.
Status parseStrands(Ctx& c, JsonFields& f, const Json::Value& st, const std::string& name,
                    const glm::mat4& xf, const HairAttributes& attrs) {
    JsonFields sf(c.doc, st, f.fieldName("strands"));
    VKH_TRY(sf.isObject());
    SceneStrands s;
    s.node = name;
    s.transform = xf;
    s.attributes = attrs;
    VKH_TRY(pathField(c, sf, "file", s.file, "strand file"));
    if (s.file.empty())
        return sf.error(st, "field '" + f.fieldName("strands") +
                                "': give the strand 'file' (.hair or .data)");
    const std::string ext = fs::path(s.file).extension().string();
    if (ext != ".hair" && ext != ".data")
        return sf.error(*sf.get("file"),
                        "field '" + sf.fieldName("file") + "': expected a .hair or .data file");
    VKH_TRY(sf.number("width", s.width, {0.0, 1.0, true}));
    VKH_TRY(sf.rejectUnknown());
    c.scene.strands.push_back(s);
    return {};
}

// Field `key` of a node as a list of items (or, with `single`, one item
// outside a list too), each parsed by `parse(item, its field name)`; an
// empty list is an error that says it `doesWhat` nothing.
template <typename Parse>
Status eachItem(JsonFields& f, const Json::Value& list, const char* key, bool single,
                const char* doesWhat, const char* give, Parse parse) {
    if (!list.isArray()) {
        if (single)
            return parse(list, f.fieldName(key));
        return f.error(list, "field '" + f.fieldName(key) + "': expected an array");
    }
    if (list.empty())
        return f.error(list, "field '" + f.fieldName(key) + "': an empty list " + doesWhat +
                                 " nothing (give " + give + ", or remove the field)");
    for (Json::ArrayIndex i = 0; i < list.size(); ++i)
        VKH_TRY(parse(list[i], f.fieldName(key) + "[" + std::to_string(i) + "]"));
    return {};
}

// A node: its name, transform (after its parent's) and attributes (over
// its parent's), then what it holds — a mesh, strands, clusters, grow and
// drape rules — and its children, each in the node's transform.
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

    if (const Json::Value* m = f.get("mesh"))
        VKH_TRY(parseMesh(c, f, *m, name, xf));
    if (const Json::Value* mo = f.get("motion"))
        VKH_TRY(parseMotion(c, f, *mo, name, xf));
    if (const Json::Value* st = f.get("strands"))
        VKH_TRY(parseStrands(c, f, *st, name, xf, attrs));
    if (const Json::Value* cl = f.get("clusters"))
        VKH_TRY(eachItem(f, *cl, "clusters", false, "draws", "a cluster",
                         [&](const Json::Value& item, const std::string& field) {
                             return parseCluster(c, item, field, xf, attrs, name);
                         }));
    if (const Json::Value* g = f.get("grow"))
        VKH_TRY(eachItem(f, *g, "grow", true, "grows", "a rule",
                         [&](const Json::Value& item, const std::string& field) {
                             return parseGrow(c, item, field, xf, attrs, name);
                         }));
    if (const Json::Value* d = f.get("drape"))
        VKH_TRY(parseDrape(c, *d, f.fieldName("drape"), xf, attrs, name));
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
Status parseImage(const JsonDoc* doc, const Json::Value& im, Scene& scene) {
    JsonFields imf(*doc, im, "image");
    VKH_TRY(imf.isObject());
    int64_t w = scene.width, h = scene.height;
    VKH_TRY(imf.integer("width", w, 1, 16384));
    VKH_TRY(imf.integer("height", h, 1, 16384));
    scene.width = uint32_t(w), scene.height = uint32_t(h);
    int64_t aa = scene.antialias;
    VKH_TRY(imf.integer("antialias", aa, 1, 4));
    scene.antialias = uint32_t(aa);
    if (imf.has("clusterStrandPixels"))
        VKH_TRY(imf.number("clusterStrandPixels", scene.clusterStrandPixels, {0.0, 1000.0}));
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
    return {};
}

Status parseCamera(const JsonDoc* doc, const Json::Value& cam, Scene& scene) {
    JsonFields cf(*doc, cam, "camera");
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
    // Near and far planes: fitted to what the frame draws unless the scene
    // fixes both (Camera::clippedTo).
    if (cf.has("near") || cf.has("far")) {
        if (!cf.has("near") || !cf.has("far"))
            return cf.error(cam, "field 'camera': give both \"near\" and \"far\", or neither "
                                 "(then they follow the scene's bounds)");
        double n = 0, fa = 0;
        VKH_TRY(cf.number("near", n, {0.0, 1e30, true}));
        VKH_TRY(cf.number("far", fa, {0.0, 1e30, true}));
        if (!(fa > n * 1.0001))
            return cf.error(*cf.get("far"), "field 'camera.far': must be beyond \"near\"");
        scene.camera.nearPlane = float(n), scene.camera.farPlane = float(fa);
        scene.camera.fixedClip = true;
    }
    VKH_TRY(cf.rejectUnknown());
    if (glm::length(scene.camera.eye - scene.camera.target) < 1e-6f)
        return cf.error(cam, "field 'camera': the eye must differ from the target");
    const Camera& c = scene.camera;
    if (glm::length(glm::cross(glm::normalize(c.target - c.eye), c.up)) < 1e-4f)
        return cf.error(cf.has("up") ? *cf.get("up") : cam,
                        "field 'camera.up': must not be zero or along the view direction");
    return {};
}

Status parseLights(const JsonDoc* doc, JsonFields& f, const Json::Value& ls, Scene& scene) {
    if (!ls.isArray() || ls.size() > VKH_MAX_LIGHTS)
        return f.error(ls, "field 'lights': expected an array of at most " +
                               std::to_string(VKH_MAX_LIGHTS) + " lights");
    for (Json::ArrayIndex i = 0; i < ls.size(); ++i) {
        std::string lp = "lights[" + std::to_string(i) + "]";
        JsonFields lf(*doc, ls[i], lp);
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
        double specular = l.specular;
        VKH_TRY(lf.number("specular", specular, {0.0, 1.0}));
        l.specular = float(specular);
        if (!l.point && glm::length(l.vector) < 1e-6f)
            return lf.error(lf.has("direction") ? *lf.get("direction") : ls[i],
                            "field '" + lp + ".direction': must not be zero");
        VKH_TRY(lf.rejectUnknown());
        scene.lights.push_back(l);
    }
    return {};
}

Status parseShadows(const JsonDoc* doc, const Json::Value& sv, Scene& scene) {
    JsonFields sf(*doc, sv, "shadows");
    VKH_TRY(sf.isObject());
    VKH_TRY(sf.boolean("enabled", scene.shadows));
    int64_t res = scene.shadowResolution;
    VKH_TRY(sf.integer("resolution", res, 8, 256));
    scene.shadowResolution = uint32_t(res);
    VKH_TRY(sf.rejectUnknown());
    return {};
}

Status parseTextures(Ctx& c, JsonFields& f, const Json::Value& tx, Scene& scene) {
    const JsonDoc* doc = &c.doc;
    if (!tx.isObject())
        return f.error(tx, "field 'textures': expected an object of named textures");
    for (auto it = tx.begin(); it != tx.end(); ++it) {
        std::string name = it.name();
        JsonFields tf(*doc, *it, "textures." + name);
        VKH_TRY(tf.isObject());
        TextureSource src;
        VKH_TRY(pathField(c, tf, "file", src.file, "texture file"));
        if (const Json::Value* rec = tf.get("recipe")) {
            auto r = texelgen::parseRecipeValue(*doc, *rec, "textures." + name + ".recipe");
            if (!r)
                return r.error();
            // A few bytes of scene must not bake gigabytes: an inline recipe
            // stays under 256³ cells (about 0.7 GiB while baking and
            // rendering); larger textures are baked with fzt-bake and named
            // by 'file' (docs/scene-format.md).
            const uint64_t cells = uint64_t(r->resolution[0]) * r->resolution[1] * r->resolution[2];
            if (cells > kMaxInlineRecipeCells) {
                const Json::Value& at =
                    rec->isObject() && rec->isMember("resolution") ? (*rec)["resolution"] : *rec;
                return f.error(at, "field 'textures." + name +
                                       ".recipe.resolution': " + std::to_string(r->resolution[0]) +
                                       "x" + std::to_string(r->resolution[1]) + "x" +
                                       std::to_string(r->resolution[2]) +
                                       " cells; a recipe "
                                       "inside a scene bakes at most 256x256x256 (" +
                                       std::to_string(kMaxInlineRecipeCells) +
                                       " cells): bake larger ones with fzt-bake and give the "
                                       "texture a 'file'");
            }
            src.recipe = *r;
        }
        VKH_TRY(tf.rejectUnknown());
        if (src.file.empty() == !src.recipe.has_value())
            return tf.error(*it,
                            "field 'textures." + name + "': give either a 'file' or a 'recipe'");
        scene.textures[name] = src;
    }
    return {};
}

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
    if (const Json::Value* im = f.get("image"))
        VKH_TRY(parseImage(doc, *im, scene));
    if (const Json::Value* cam = f.get("camera"))
        VKH_TRY(parseCamera(doc, *cam, scene));
    if (const Json::Value* ls = f.get("lights"))
        VKH_TRY(parseLights(doc, f, *ls, scene));
    else
        scene.lights = RenderSettings{}.lights;
    if (const Json::Value* sv = f.get("shadows"))
        VKH_TRY(parseShadows(doc, *sv, scene));
    if (const Json::Value* tx = f.get("textures"))
        VKH_TRY(parseTextures(c, f, *tx, scene));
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

Result<Scene> loadScene(const std::string& path) {
    auto text = readFileText(path);
    if (!text)
        return text.error();
    return parseScene(*text, path);
}

} // namespace vkh
