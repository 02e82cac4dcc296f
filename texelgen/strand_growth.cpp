#include "texelgen/strand_growth.h"

#include "common/atomic_file.h"
#include "common/check.h"
#include "common/json_doc.h"
#include "common/rng.h"
#include "texelgen/cardinal_spline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace vkh::texelgen {

namespace {
struct Cluster {
    glm::dvec2 centre;
    double angle;
    size_t seed;
    double phase = 0.0; // wave phase of a phase-jittered seed
};

std::vector<Cluster> placeClusters(const BakeRecipe& r) {
    std::vector<Cluster> out;
    if (r.clusters == 0)
        return out;
    // Centres spread by dart throwing at a spacing that fits `clusters` disks;
    // if the budget runs out first the rest are uniform.
    Pcg32 rng(r.seed, 0xc1u);
    double spacing = 0.75 / std::sqrt(double(r.clusters));
    std::vector<glm::dvec2> centres;
    for (uint32_t dart = 0; dart < 200u * r.clusters && centres.size() < r.clusters; ++dart) {
        glm::dvec2 p{rng.uniform(), rng.uniform()};
        bool ok = true;
        for (const auto& q : centres) {
            glm::dvec2 d = p - q;
            ok = ok && d.x * d.x + d.y * d.y >= spacing * spacing;
        }
        if (ok)
            centres.push_back(p);
    }
    while (centres.size() < r.clusters)
        centres.push_back({rng.uniform(), rng.uniform()});
    Pcg32 angles(r.seed, 0xa9u);
    Pcg32 phases(r.seed, 0xf5u); // its own stream: unjittered bakes keep their bytes
    for (size_t k = 0; k < centres.size(); ++k) {
        Cluster c{centres[k], angles.uniform(0.0, 2.0 * std::numbers::pi), k % r.seeds.size()};
        if (r.seeds[c.seed].phaseJitter > 0.0)
            c.phase = phases.uniform(0.0, 2.0 * std::numbers::pi);
        out.push_back(c);
    }
    return out;
}
} // namespace

std::vector<Strand> growStrands(const BakeRecipe& r, GrowthStats* stats) {
    std::vector<glm::dvec2> roots = poissonDisk(r.roots, r.seed);
    std::vector<Cluster> clusters = placeClusters(r);
    Pcg32 keep(r.seed, 0xdeu);
    Pcg32 jitter(r.seed, 0x7au);
    SeedStrand shifted; // a phase-jittered seed, resolved per strand
    std::vector<Strand> strands;
    strands.reserve(roots.size());
    for (size_t i = 0; i < roots.size(); ++i) {
        const glm::dvec2 root = roots[i];
        // Thinning draws one number per root whatever happens, so changing
        // the radius does not reshuffle which roots survive.
        bool kept = keep.uniform() < r.strandDensity;
        const SeedStrand* seed = &r.seeds[i % r.seeds.size()];
        double angle = 0.0, phase = 0.0;
        glm::dvec2 centre = root;
        if (!clusters.empty()) {
            size_t best = 0;
            double bestD = std::numeric_limits<double>::max();
            for (size_t k = 0; k < clusters.size(); ++k) {
                glm::dvec2 d = root - clusters[k].centre;
                double dd = d.x * d.x + d.y * d.y;
                if (dd < bestD) {
                    bestD = dd;
                    best = k;
                }
            }
            if (std::sqrt(bestD) > r.clusterRadius)
                continue;
            seed = &r.seeds[clusters[best].seed];
            angle = clusters[best].angle;
            centre = clusters[best].centre;
            phase = clusters[best].phase;
        }
        if (!kept)
            continue;
        if (seed->phaseJitter > 0.0) {
            shifted = *seed;
            phase += seed->phaseJitter * jitter.uniform(-std::numbers::pi, std::numbers::pi);
            const bool resolved = bool(resolvePreset(shifted, phase));
            VKH_ASSERT(resolved); // a preset validated with the recipe
            seed = &shifted;
        }
        const glm::dvec3 origin = seed->points.front();
        double height = 0.0;
        for (const auto& p : seed->points)
            height = std::max(height, p.z - origin.z);
        const double c = std::cos(angle), s = std::sin(angle);
        Strand st;
        st.tension = seed->tension;
        st.opacity = r.opacity;
        st.points.reserve(seed->points.size());
        for (const auto& p : seed->points) {
            glm::dvec3 off = p - origin;
            glm::dvec2 rot{c * off.x - s * off.y, s * off.x + c * off.y};
            double pull = height > 0.0 ? r.clump * std::clamp(off.z / height, 0.0, 1.0) : 0.0;
            glm::dvec2 xy = root + rot - pull * (root - centre);
            st.points.push_back({xy.x, xy.y, off.z});
        }
        strands.push_back(std::move(st));
    }
    if (stats) {
        stats->roots = roots.size();
        stats->strands = strands.size();
    }
    return strands;
}

namespace {
Result<std::vector<Strand>> strandsFrom(const JsonDoc* doc, double defaultTension,
                                        double defaultOpacity);
}

Result<std::vector<Strand>> loadStrands(const std::string& path, double defaultTension,
                                        double defaultOpacity) {
    auto text = readFileText(path);
    if (!text)
        return text.error();
    return parseStrands(*text, path, defaultTension, defaultOpacity);
}

Result<std::vector<Strand>> parseStrands(const std::string& text, const std::string& name,
                                         double defaultTension, double defaultOpacity) {
    auto doc = JsonDoc::parse(text, name);
    if (!doc)
        return doc.error();
    return guardJson(name, [&] { return strandsFrom(&*doc, defaultTension, defaultOpacity); });
}

namespace {
Result<std::vector<Strand>> strandsFrom(const JsonDoc* doc, double defaultTension,
                                        double defaultOpacity) {
    JsonFields top(*doc, doc->root(), "");
    VKH_TRY(top.isObject());
    std::string format;
    VKH_TRY(top.string("format", format));
    if (!format.empty() && format != "vkhair-strands")
        return top.error(*top.get("format"),
                         "field 'format': expected \"vkhair-strands\", got \"" + format + "\"");
    int64_t version = 1;
    VKH_TRY(top.integer("version", version, 1, 1));
    const Json::Value* arr = top.get("strands");
    if (!arr)
        return top.error(doc->root(), "missing field 'strands'");
    if (!arr->isArray() || arr->empty())
        return top.error(*arr, "field 'strands': expected a non-empty array");
    VKH_TRY(top.rejectUnknown());
    std::vector<Strand> out;
    for (Json::ArrayIndex i = 0; i < arr->size(); ++i) {
        std::string name = "strands[" + std::to_string(i) + "]";
        JsonFields f(*doc, (*arr)[i], name);
        VKH_TRY(f.isObject());
        Strand s;
        s.tension = defaultTension;
        s.opacity = defaultOpacity;
        VKH_TRY(f.number("tension", s.tension, {kMinTension, kMaxTension}));
        VKH_TRY(f.number("opacity", s.opacity, {0.0, 1.0, true}));
        const Json::Value* pts = f.get("points");
        if (!pts)
            return f.error((*arr)[i], "field '" + name + "': missing 'points'");
        VKH_TRY(parseControlPoints(*doc, *pts, name + ".points", s.points));
        VKH_TRY(f.rejectUnknown());
        out.push_back(std::move(s));
    }
    return out;
}
} // namespace

Status saveStrands(const std::string& path, const std::vector<Strand>& strands) {
    Json::Value j(Json::objectValue);
    j["format"] = "vkhair-strands";
    j["version"] = 1;
    Json::Value arr(Json::arrayValue);
    for (const Strand& s : strands) {
        Json::Value sj(Json::objectValue);
        sj["tension"] = s.tension;
        sj["opacity"] = s.opacity;
        sj["points"] = pointsToJson(s.points);
        arr.append(sj);
    }
    j["strands"] = arr;
    std::string text = jsonToPrettyString(j) + "\n";
    return writeFileAtomic(path, {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
}

} // namespace vkh::texelgen
