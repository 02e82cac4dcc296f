#include "texelgen/recipe.h"

#include "common/atomic_file.h"
#include "common/json_doc.h"
#include "texelgen/cardinal_spline.h"

#include <cmath>
#include <numbers>

namespace vkh::texelgen {

const std::vector<std::string>& presetNames() {
    static const std::vector<std::string> names{"straight", "wavy", "curly", "zigzag"};
    return names;
}

static double presetTension(const std::string& p) {
    if (p == "straight")
        return 0.2; // thesis: 0.1–0.3 for straight styles
    if (p == "zigzag")
        return 0.9; // sharp corners
    return 0.5;
}

bool presetHasPhase(const std::string& preset) {
    return preset == "wavy" || preset == "curly";
}

Status resolvePreset(SeedStrand& s, double phase) {
    s.points.clear();
    const double twoPi = 2.0 * std::numbers::pi;
    auto steps = [&](double periods) {
        return std::max(2, static_cast<int>(std::ceil(periods * s.pointsPerPeriod)));
    };
    if (s.preset == "straight") {
        for (int i = 0; i <= 4; ++i)
            s.points.push_back({0.0, 0.0, i / 4.0});
    } else if (s.preset == "wavy") {
        int n = steps(s.frequency);
        for (int i = 0; i <= n; ++i) {
            double z = double(i) / n;
            s.points.push_back(
                {s.amplitude * (std::sin(twoPi * s.frequency * z + phase) - std::sin(phase)), 0.0,
                 z});
        }
    } else if (s.preset == "curly") {
        // A helix around an axis offset by the radius, so the root sits at 0.
        int n = steps(s.frequency);
        for (int i = 0; i <= n; ++i) {
            double z = double(i) / n, a = twoPi * s.frequency * z + phase;
            s.points.push_back({s.amplitude * (std::cos(a) - std::cos(phase)),
                                s.amplitude * (std::sin(a) - std::sin(phase)), z});
        }
    } else if (s.preset == "zigzag") {
        int n = std::max(1, static_cast<int>(std::round(2.0 * s.frequency)));
        for (int i = 0; i <= n; ++i)
            s.points.push_back({(i % 2) ? s.amplitude : 0.0, 0.0, double(i) / n});
    } else {
        std::string known;
        for (const auto& p : presetNames())
            known += (known.empty() ? "" : ", ") + p;
        return makeError("unknown preset '", s.preset, "' (known: ", known, ")");
    }
    return {};
}

Result<BakeRecipe> presetRecipe(const std::string& preset) {
    BakeRecipe r;
    SeedStrand s;
    s.preset = preset;
    s.tension = presetTension(preset);
    VKH_TRY(resolvePreset(s));
    r.seeds.push_back(std::move(s));
    return r;
}

Status validateControlPoints(const std::vector<glm::dvec3>& pts, const std::string& where) {
    if (pts.size() < 2)
        return makeError(where, ": a strand needs at least two control points, got ", pts.size());
    for (size_t i = 0; i < pts.size(); ++i)
        for (int a = 0; a < 3; ++a)
            if (!std::isfinite(pts[i][a]))
                return makeError(where, ": control point ", i, " has a non-finite coordinate (",
                                 pts[i][a], ")");
    return {};
}

Status validateRecipe(const BakeRecipe& r, const std::string& origin) {
    const char* axes = "xyz";
    for (int a = 0; a < 3; ++a)
        if (r.resolution[a] < 1 || r.resolution[a] > kMaxResolution)
            return makeError(origin, ": resolution ", axes[a], " must be in [1, ", kMaxResolution,
                             "], got ", r.resolution[a]);
    if (!(r.opacity > 0.0 && r.opacity <= 1.0))
        return makeError(origin, ": opacity must be in (0, 1], got ", r.opacity);
    if (r.filter == FilterKind::kGaussian && !(r.sigma > 0.0 && r.sigma <= 4.0))
        return makeError(origin, ": sigma must be in (0, 4] cells, got ", r.sigma);
    if (!(r.roots.minDistance > 0.0 && r.roots.minDistance <= 1.0))
        return makeError(origin, ": poisson distance must be in (0, 1], got ", r.roots.minDistance);
    if (r.roots.minDistance < 0.002)
        return makeError(origin, ": poisson distance ", r.roots.minDistance,
                         " is below the supported minimum 0.002 (over 250,000 roots)");
    if (r.roots.darts < 1 || r.roots.darts > 10'000'000)
        return makeError(origin, ": darts must be in [1, 10000000], got ", r.roots.darts);
    if (r.clusters > 4096)
        return makeError(origin, ": clusters must be in [0, 4096], got ", r.clusters);
    if (!(r.clusterRadius > 0.0 && r.clusterRadius <= 2.0))
        return makeError(origin, ": cluster radius must be in (0, 2], got ", r.clusterRadius);
    if (!(r.strandDensity > 0.0 && r.strandDensity <= 1.0))
        return makeError(origin, ": strand density must be in (0, 1], got ", r.strandDensity);
    if (!(r.clump >= 0.0 && r.clump <= 1.0))
        return makeError(origin, ": clump must be in [0, 1], got ", r.clump);
    if (r.seeds.empty())
        return makeError(origin, ": at least one seed strand is needed");
    for (size_t i = 0; i < r.seeds.size(); ++i) {
        const SeedStrand& s = r.seeds[i];
        std::string w = origin + ": seed " + std::to_string(i);
        if (!(s.tension >= kMinTension && s.tension <= kMaxTension))
            return makeError(w, ": tension must be in [-1, 1], got ", s.tension);
        VKH_TRY(validateControlPoints(s.points, w));
    }
    return {};
}

namespace {

Status parseResolution(JsonFields& f, BakeRecipe& r) {
    const std::string field = f.fieldName("resolution");
    const Json::Value* v = f.get("resolution");
    if (!v)
        return {};
    auto one = [&](const Json::Value& e, uint32_t& out) -> Status {
        if (!e.isIntegral() || !e.isInt64() || e.asInt64() < 1 || e.asInt64() > kMaxResolution)
            return f.error(
                e, "field '" + field + "': each entry must be an integer in [1, 512], got " +
                       (e.isNumeric() ? formatNumber(e.asDouble()) : e.toStyledString()));
        out = static_cast<uint32_t>(e.asInt64());
        return {};
    };
    if (v->isArray()) {
        if (v->size() != 3)
            return f.error(*v, "field '" + field + "': expected one integer or [x, y, z], got " +
                                   std::to_string(v->size()) + " entries");
        for (Json::ArrayIndex i = 0; i < 3; ++i)
            VKH_TRY(one((*v)[i], r.resolution[i]));
        return {};
    }
    uint32_t n = 0;
    VKH_TRY(one(*v, n));
    r.resolution = {n, n, n};
    return {};
}

Status parseSeed(const JsonDoc& doc, const Json::Value& v, const std::string& path, SeedStrand& s) {
    JsonFields f(doc, v, path);
    VKH_TRY(f.isObject());
    bool hasPoints = f.has("points");
    std::string preset;
    VKH_TRY(f.string("preset", preset));
    if (hasPoints && !preset.empty())
        return f.error(v, "field '" + path + "': give either 'preset' or 'points', not both");
    if (!hasPoints && preset.empty())
        return f.error(v, "field '" + path + "': needs a 'preset' name or 'points'");
    s.preset = preset;
    s.tension = hasPoints ? 0.5 : presetTension(preset);
    VKH_TRY(f.number("tension", s.tension, {kMinTension, kMaxTension}));
    if (hasPoints) {
        const Json::Value* p = f.get("points");
        VKH_TRY(parseControlPoints(doc, *p, path + ".points", s.points));
    } else {
        VKH_TRY(f.number("amplitude", s.amplitude, {0.0, 1.0}));
        VKH_TRY(f.number("frequency", s.frequency, {0.0, 64.0}));
        int64_t ppp = s.pointsPerPeriod;
        VKH_TRY(f.integer("pointsPerPeriod", ppp, 3, 64));
        s.pointsPerPeriod = static_cast<int>(ppp);
        VKH_TRY(f.number("phaseJitter", s.phaseJitter, {0.0, 1.0}));
        if (s.phaseJitter > 0.0 && !presetHasPhase(preset))
            return f.error(*f.get("phaseJitter"), "field '" + path +
                                                      ".phaseJitter': only the wavy and curly "
                                                      "presets have a phase to jitter");
        if (auto st = resolvePreset(s); !st)
            return f.error(*f.get("preset"), st.error().message);
    }
    return f.rejectUnknown();
}

} // namespace

Status parseControlPoints(const JsonDoc& doc, const Json::Value& v, const std::string& field,
                          std::vector<glm::dvec3>& out) {
    if (!v.isArray())
        return makeError(doc.where(v), ": field '", field, "': expected an array of [x, y, z]");
    if (v.size() < 2)
        return makeError(doc.where(v), ": field '", field,
                         "': a strand needs at least two control points, got ", v.size());
    out.clear();
    for (Json::ArrayIndex i = 0; i < v.size(); ++i) {
        const Json::Value& p = v[i];
        std::string name = field + "[" + std::to_string(i) + "]";
        if (!p.isArray() || p.size() != 3)
            return makeError(doc.where(p), ": field '", name, "': expected [x, y, z]");
        glm::dvec3 q;
        for (Json::ArrayIndex a = 0; a < 3; ++a) {
            auto c = jsonFiniteNumber(doc, p[a], name);
            if (!c)
                return c.error();
            q[static_cast<int>(a)] = *c;
        }
        out.push_back(q);
    }
    return {};
}

Json::Value pointsToJson(const std::vector<glm::dvec3>& points) {
    Json::Value pts(Json::arrayValue);
    for (const auto& p : points) {
        Json::Value q(Json::arrayValue);
        q.append(p.x);
        q.append(p.y);
        q.append(p.z);
        pts.append(q);
    }
    return pts;
}

Result<BakeRecipe> parseRecipe(const std::string& text, const std::string& fileName) {
    auto doc = JsonDoc::parse(text, fileName);
    if (!doc)
        return doc.error();
    return guardJson(fileName, [&] { return parseRecipeValue(*doc, doc->root(), ""); });
}

Result<BakeRecipe> parseRecipeValue(const JsonDoc& docRef, const Json::Value& root,
                                    const std::string& prefix) {
    const JsonDoc* doc = &docRef;
    auto join = [&](const std::string& name) {
        return prefix.empty() ? name : prefix + "." + name;
    };
    BakeRecipe r;
    JsonFields f(*doc, root, prefix);
    VKH_TRY(f.isObject());
    VKH_TRY(parseResolution(f, r));
    int64_t seed = 1;
    VKH_TRY(f.integer("seed", seed, 0, INT64_MAX));
    r.seed = static_cast<uint64_t>(seed);
    VKH_TRY(f.number("opacity", r.opacity, {0.0, 1.0, true}));
    std::string filter = "gaussian";
    VKH_TRY(f.string("filter", filter));
    if (filter == "gaussian")
        r.filter = FilterKind::kGaussian;
    else if (filter == "none")
        r.filter = FilterKind::kNone;
    else
        return f.error(*f.get("filter"), "field '" + join("filter") +
                                             "': expected \"gaussian\" or \"none\", got \"" +
                                             filter + "\"");
    VKH_TRY(f.number("sigma", r.sigma, {0.0, 4.0, true}));

    if (const Json::Value* rv = f.get("roots")) {
        JsonFields rf(*doc, *rv, join("roots"));
        VKH_TRY(rf.isObject());
        VKH_TRY(rf.number("poissonDistance", r.roots.minDistance, {0.002, 1.0}));
        std::string mode = "darts";
        VKH_TRY(rf.string("mode", mode));
        if (mode == "darts")
            r.roots.mode = PoissonMode::kDarts;
        else if (mode == "maximal")
            r.roots.mode = PoissonMode::kMaximal;
        else
            return rf.error(*rf.get("mode"), "field '" + join("roots.mode") +
                                                 "': expected \"darts\" or \"maximal\", got \"" +
                                                 mode + "\"");
        int64_t darts = r.roots.darts;
        VKH_TRY(rf.integer("darts", darts, 1, 10'000'000));
        r.roots.darts = static_cast<uint32_t>(darts);
        VKH_TRY(rf.rejectUnknown());
    }
    if (const Json::Value* cv = f.get("clusters")) {
        JsonFields cf(*doc, *cv, join("clusters"));
        VKH_TRY(cf.isObject());
        int64_t count = r.clusters;
        VKH_TRY(cf.integer("count", count, 0, 4096));
        r.clusters = static_cast<uint32_t>(count);
        VKH_TRY(cf.number("radius", r.clusterRadius, {0.0, 2.0, true}));
        VKH_TRY(cf.number("strandDensity", r.strandDensity, {0.0, 1.0, true}));
        VKH_TRY(cf.number("clump", r.clump, {0.0, 1.0}));
        VKH_TRY(cf.rejectUnknown());
    }
    if (const Json::Value* sv = f.get("seeds")) {
        if (!sv->isArray() || sv->empty())
            return f.error(*sv, "field '" + join("seeds") +
                                    "': expected a non-empty array of seed strands");
        for (Json::ArrayIndex i = 0; i < sv->size(); ++i) {
            SeedStrand s;
            VKH_TRY(parseSeed(*doc, (*sv)[i], join("seeds[" + std::to_string(i) + "]"), s));
            r.seeds.push_back(std::move(s));
        }
    } else {
        auto def = presetRecipe("curly");
        r.seeds = def->seeds;
    }
    VKH_TRY(f.rejectUnknown());
    VKH_TRY(validateRecipe(r, doc->where(root)));
    return r;
}

Result<BakeRecipe> loadRecipe(const std::string& path) {
    auto text = readFileText(path);
    if (!text)
        return text.error();
    return parseRecipe(*text, path);
}

const char* filterName(FilterKind f) {
    return f == FilterKind::kNone ? "none" : "gaussian";
}
const char* poissonModeName(PoissonMode m) {
    return m == PoissonMode::kMaximal ? "maximal" : "darts";
}

Json::Value recipeToJson(const BakeRecipe& r) {
    Json::Value j(Json::objectValue);
    Json::Value res(Json::arrayValue);
    for (uint32_t n : r.resolution)
        res.append(n);
    j["resolution"] = res;
    j["seed"] = Json::UInt64(r.seed);
    j["opacity"] = r.opacity;
    j["filter"] = filterName(r.filter);
    j["sigma"] = r.sigma;
    j["roots"]["poissonDistance"] = r.roots.minDistance;
    j["roots"]["mode"] = poissonModeName(r.roots.mode);
    j["roots"]["darts"] = r.roots.darts;
    j["clusters"]["count"] = r.clusters;
    j["clusters"]["radius"] = r.clusterRadius;
    j["clusters"]["strandDensity"] = r.strandDensity;
    j["clusters"]["clump"] = r.clump;
    Json::Value seeds(Json::arrayValue);
    for (const SeedStrand& s : r.seeds) {
        Json::Value sj(Json::objectValue);
        sj["tension"] = s.tension;
        if (!s.preset.empty()) {
            sj["preset"] = s.preset;
            sj["amplitude"] = s.amplitude;
            sj["frequency"] = s.frequency;
            sj["pointsPerPeriod"] = s.pointsPerPeriod;
            if (s.phaseJitter > 0.0) // written only when used: older provenance stays byte-equal
                sj["phaseJitter"] = s.phaseJitter;
        } else {
            sj["points"] = pointsToJson(s.points);
        }
        seeds.append(sj);
    }
    j["seeds"] = seeds;
    return j;
}

std::optional<BakeRecipe> recipeFromProvenance(const std::string& provenance) {
    auto prov = JsonDoc::parse(provenance, "provenance");
    if (!prov || !prov->root().isObject() || !prov->root().isMember("recipe"))
        return std::nullopt;
    auto r = parseRecipeValue(*prov, prov->root()["recipe"], "recipe");
    if (!r)
        return std::nullopt;
    return *r;
}

} // namespace vkh::texelgen
