#include "engine/fit/hair_fit.h"

#include "common/json_doc.h"
#include "common/parallel.h"
#include "common/progress.h"
#include "shared/shared_types.h"
#include "texelgen/baker.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <json/value.h>

namespace vkh::fit {

namespace {

constexpr size_t kMinStrands = 8;     // fewer: draw them as strands
constexpr size_t kStrandsPerLock = 4; // clusters are capped at strands / this
constexpr double kMaxExtent = 1e15;   // model units across the model
constexpr uint64_t kMaxPairs = 100'000'000;

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// How a lock's strands run in its texture: their RMS distance from their own
// straight line (texture units) and how much they turn per unit height.
glm::dvec2 textureStyle(const MappedLock& m) {
    double dev2 = 0.0, devN = 0.0, turn = 0.0, height = 0.0;
    for (const auto& line : m.lines) {
        // Least squares x(z), y(z) lines.
        double sz = 0, szz = 0, sx = 0, sy = 0, sxz = 0, syz = 0;
        const double n = double(line.size());
        for (const glm::dvec3& p : line)
            sz += p.z, szz += p.z * p.z, sx += p.x, sy += p.y, sxz += p.x * p.z, syz += p.y * p.z;
        const double det = n * szz - sz * sz;
        const double bx = det > 1e-12 ? (n * sxz - sz * sx) / det : 0.0;
        const double by = det > 1e-12 ? (n * syz - sz * sy) / det : 0.0;
        const double ax = (sx - bx * sz) / n, ay = (sy - by * sz) / n;
        for (const glm::dvec3& p : line) {
            const double ex = p.x - (ax + bx * p.z), ey = p.y - (ay + by * p.z);
            dev2 += ex * ex + ey * ey, devN += 1.0;
        }
        for (size_t k = 2; k < line.size(); ++k) {
            const glm::dvec3 a = line[k - 1] - line[k - 2], b = line[k] - line[k - 1];
            const double la = glm::length(a), lb = glm::length(b);
            if (la > 0.0 && lb > 0.0)
                turn += std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0));
        }
        height += std::fabs(line.back().z - line.front().z);
    }
    return {std::sqrt(dev2 / std::max(devN, 1.0)), turn / std::max(height, 1e-6)};
}

// Small deterministic k-means for the texture groups: seeds at evenly spaced
// ranks of the first feature, so the same clusters give the same groups.
std::vector<uint32_t> groupStyles(const std::vector<glm::dvec2>& f, uint32_t groups) {
    const size_t n = f.size();
    std::vector<uint32_t> out(n, 0);
    if (groups <= 1 || n == 0)
        return out;
    glm::dvec2 mean(0.0), var(0.0);
    for (const auto& x : f)
        mean += x;
    mean /= double(n);
    for (const auto& x : f)
        var += (x - mean) * (x - mean);
    const glm::dvec2 scale(1.0 / std::sqrt(std::max(var.x / double(n), 1e-24)),
                           1.0 / std::sqrt(std::max(var.y / double(n), 1e-24)));
    std::vector<glm::dvec2> g(n);
    for (size_t i = 0; i < n; ++i)
        g[i] = (f[i] - mean) * scale;
    std::vector<size_t> order(n);
    for (size_t i = 0; i < n; ++i)
        order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return g[a].x < g[b].x; });
    std::vector<glm::dvec2> c(groups);
    for (uint32_t k = 0; k < groups; ++k)
        c[k] = g[order[(2 * size_t(k) + 1) * n / (2 * size_t(groups))]];
    for (int iter = 0; iter < 100; ++iter) {
        bool moved = false;
        for (size_t i = 0; i < n; ++i) {
            uint32_t best = 0;
            for (uint32_t k = 1; k < groups; ++k)
                if (glm::dot(g[i] - c[k], g[i] - c[k]) < glm::dot(g[i] - c[best], g[i] - c[best]))
                    best = k;
            moved |= out[i] != best || iter == 0;
            out[i] = best;
        }
        if (!moved)
            break;
        std::vector<glm::dvec2> s(groups, glm::dvec2(0.0));
        std::vector<double> cnt(groups, 0.0);
        for (size_t i = 0; i < n; ++i)
            s[out[i]] += g[i], cnt[out[i]] += 1.0;
        for (uint32_t k = 0; k < groups; ++k)
            if (cnt[k] > 0.0)
                c[k] = s[k] / cnt[k];
    }
    // Number the groups used in order of their first cluster.
    std::vector<uint32_t> renumber(groups, UINT32_MAX);
    uint32_t used = 0;
    for (uint32_t& o : out) {
        if (renumber[o] == UINT32_MAX)
            renumber[o] = used++;
        o = renumber[o];
    }
    return out;
}

} // namespace

Result<HairFit> fitHair(const StrandModel& input, const HairFitOptions& o, const Obstacle* obstacle,
                        const std::string& name) {
    HairFit fit;
    HairFitStats& st = fit.stats;
    st.strands = input.strands();
    if (o.textureResolution < 4 || o.textureResolution > 128)
        return makeError("the texture resolution must be in 4 … 128, got ", o.textureResolution);
    if (o.clusters < 1)
        return makeError("the cluster count must be at least 1");

    // 1. The strands a lock can hold: two or more points, some length.
    StrandModel model;
    model.defaultThickness = input.defaultThickness;
    const std::vector<size_t> inputFirst = input.firstPoints();
    glm::dvec3 colorSum(0.0);
    for (size_t s = 0; s < input.strands(); ++s) {
        const size_t a = inputFirst[s], n = input.counts[s];
        // Its length, and its width averaged along it (a strand may taper,
        // or thin to nothing at the edge of the lock it was exported from).
        double len = 0.0, widthLength = 0.0;
        for (size_t k = 1; k < n; ++k) {
            const double d =
                glm::length(glm::dvec3(input.points[a + k]) - glm::dvec3(input.points[a + k - 1]));
            len += d;
            if (!input.thickness.empty())
                widthLength +=
                    0.5 * d * (double(input.thickness[a + k - 1]) + double(input.thickness[a + k]));
        }
        if (n < 2 || !(len > 0.0)) {
            ++st.strandsSkipped;
            continue;
        }
        model.counts.push_back(uint32_t(n));
        model.points.insert(model.points.end(), input.points.begin() + long(a),
                            input.points.begin() + long(a + n));
        const double w = o.width                   ? *o.width
                         : input.thickness.empty() ? double(input.defaultThickness)
                                                   : widthLength / len;
        model.thickness.insert(model.thickness.end(), n, float(w));
        if (!input.color.empty())
            colorSum += glm::dvec3(input.color[a]);
    }
    st.strandsUsed = model.strands();
    if (st.strandsUsed < kMinStrands)
        return makeError(name, ": ", st.strandsUsed, " strand", st.strandsUsed == 1 ? "" : "s",
                         " of two or more points with some length (of ", st.strands,
                         "); a fit needs at least ", kMinStrands,
                         " — draw so few as a 'strands' node instead");
    for (float w : model.thickness)
        if (!(w > 0.0f) || !std::isfinite(w))
            return makeError(name, ": the strands have no width (", w,
                             "): give one with --width (model units)");
    if (!input.color.empty())
        fit.hairColor = glm::vec3(colorSum / double(st.strandsUsed));
    fit.boundsMin = fit.boundsMax = glm::dvec3(model.points.front());
    for (const glm::vec3& p : model.points)
        fit.boundsMin = glm::min(fit.boundsMin, glm::dvec3(p)),
        fit.boundsMax = glm::max(fit.boundsMax, glm::dvec3(p));
    // Squared distances between strands must stay finite.
    if (glm::length(fit.boundsMax - fit.boundsMin) > kMaxExtent)
        return makeError(name, ": the strands span more than ", kMaxExtent,
                         " units; scale the model down first");
    // k-means' work is strands × clusters a round: bounded so that no flag
    // makes a fit run for hours (about 100 s here at the limit).
    const uint64_t pairs =
        uint64_t(st.strandsUsed) * std::min<uint64_t>(o.clusters, st.strandsUsed / kStrandsPerLock);
    if (o.maxError <= 0.0 && pairs > kMaxPairs)
        return makeError(name, ": grouping ", st.strandsUsed, " strands into ", o.clusters,
                         " clusters is more work than a fit takes (strands × clusters at most ",
                         kMaxPairs, "): give fewer --clusters");
    const std::vector<size_t> first = model.firstPoints();
    const int threads = texelgen::resolveThreads(o.threads);

    // 2. Locks.
    auto t0 = std::chrono::steady_clock::now();
    const StrandShapes shapes = resampleStrands(model, o.shapeSamples);
    ClusteringOptions co;
    co.clusters = uint32_t(std::min<size_t>(o.maxError > 0.0 ? kMaxFitClusters : o.clusters,
                                            std::max<size_t>(1, st.strandsUsed / kStrandsPerLock)));
    co.maxSpread = o.maxError;
    co.seed = o.seed;
    co.threads = threads;
    const Clustering groups = clusterStrands(shapes, co);
    st.clusteringIterations = groups.iterations;
    std::vector<std::vector<uint32_t>> members(groups.groups);
    for (size_t s = 0; s < groups.assignment.size(); ++s)
        members[groups.assignment[s]].push_back(uint32_t(s));
    for (const std::vector<uint32_t>& m : members)
        st.widestSpread = std::max(st.widestSpread, lockSpread(shapes, m));
    st.errorMet = o.maxError <= 0.0 || st.widestSpread <= o.maxError;
    st.clusterSeconds = seconds(t0);

    // 3. A cylinder a lock, and its strands in its texture space.
    t0 = std::chrono::steady_clock::now();
    fit.clusters.resize(members.size());
    std::vector<MappedLock> mapped(members.size());
    {
        Progress progress("vkhair fit: clusters", members.size(), o.progress);
        std::atomic<size_t> next{0};
        runOnThreads(threads, [&] {
            for (size_t c; (c = next++) < members.size();) {
                fit.clusters[c] = fitCluster(model, first, members[c], o.cluster, obstacle);
                mapped[c] = mapIntoCluster(model, first, fit.clusters[c]);
                progress.advance();
            }
        });
        progress.finish();
    }
    for (size_t c = 0; c < members.size(); ++c) {
        st.pointsInside += mapped[c].pointsInside;
        st.pointsPulledIn += mapped[c].pointsPulledIn;
        st.pointsCut += mapped[c].pointsCut;
        st.strandsDropped += mapped[c].strandsDropped;
        st.clustersPushedOut += fit.clusters[c].pushedOut;
    }
    st.fitSeconds = seconds(t0);

    // 4. Textures: one a cluster, or shared by clusters whose strands run alike.
    t0 = std::chrono::steady_clock::now();
    const uint32_t most = std::clamp<uint32_t>(o.maxTextures, 1, VKH_MAX_HAIR_TEXTURES);
    if (fit.clusters.size() <= most) {
        for (uint32_t c = 0; c < fit.clusters.size(); ++c)
            fit.clusterTexture.push_back(c);
    } else {
        std::vector<glm::dvec2> styles;
        for (const MappedLock& m : mapped)
            styles.push_back(textureStyle(m));
        fit.clusterTexture = groupStyles(styles, most);
    }
    const uint32_t textures =
        *std::max_element(fit.clusterTexture.begin(), fit.clusterTexture.end()) + 1;
    std::vector<uint32_t> sharing(textures, 0);
    for (uint32_t t : fit.clusterTexture)
        ++sharing[t];
    const texelgen::GridDims dims{o.textureResolution, o.textureResolution,
                                  4 * o.textureResolution};
    for (uint32_t t = 0; t < textures; ++t) {
        std::vector<texelgen::Strand> strands;
        Json::Value prov(Json::objectValue);
        prov["generator"] = "vkhair fit";
        prov["model"] = name;
        prov["seed"] = Json::UInt64(o.seed);
        Json::Value cl(Json::arrayValue);
        // Every lock of the group pooled. (Baking only the lock with the
        // most strands instead gives crisper strands but crimped ones, and
        // measured further from the strands: RMS 0.031–0.038 against
        // 0.026–0.032 on the Blender groom, docs/fitting.md.)
        for (size_t c = 0; c < fit.clusters.size(); ++c) {
            if (fit.clusterTexture[c] != t)
                continue;
            cl.append(Json::UInt64(c));
            const FittedCluster& fc = fit.clusters[c];
            const double cell = 2.0 * fc.meanRadius * std::sqrt(fc.shape.aspect) / dims.nx;
            for (size_t i = 0; i < mapped[c].lines.size(); ++i) {
                texelgen::Strand s;
                s.points = std::move(mapped[c].lines[i]);
                s.tension = 0.0;
                s.opacity = mapped[c].widths[i] / cell / double(sharing[t]);
                s.opacityByLength = true;
                strands.push_back(std::move(s));
            }
        }
        prov["clusters"] = cl;
        Json::Value res(Json::arrayValue);
        res.append(dims.nx), res.append(dims.ny), res.append(dims.nz);
        prov["resolution"] = res;
        texelgen::BakeOptions bo;
        bo.threads = threads;
        bo.progress = o.progress;
        bo.progressLabel =
            "vkhair fit: texture " + std::to_string(t + 1) + "/" + std::to_string(textures);
        texelgen::BakeResult baked =
            texelgen::bakeStrands(dims, std::move(strands), {}, jsonToCompactString(prov), bo);
        fit.textures.push_back(std::move(baked.texture));
    }
    st.bakeSeconds = seconds(t0);
    return fit;
}

} // namespace vkh::fit
