#include "engine/scene/strand_export.h"

#include "common/atomic_file.h"
#include "common/check.h"
#include "engine/geometry/generalized_cylinder.h"
#include "engine/light/shadow_volume.h"
#include "texelgen/cardinal_spline.h"
#include "texelgen/fuzzy_texture.h"
#include "texelgen/recipe.h"
#include "texelgen/strand_growth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <utility>

namespace vkh {

namespace {

constexpr double kPi = std::numbers::pi;

// A texture's strands as polylines, and the opacity each adds to a cell.
struct TextureLines {
    std::vector<std::vector<glm::dvec3>> lines;
    double fadedDensity = 0.0; // per texture cell, under the edge fade (fadedTextureDensity)
};

// The angle whose eq. 5.9 coordinate is the boundary point b of [0, 1]²
// (the inverse of cylinderTexCoord), on the edge where |b − ½| is largest.
double boundaryAngle(glm::dvec2 d) {
    const double q = kPi / 2.0;
    if (std::fabs(d.x) >= std::fabs(d.y)) {
        const double t = 0.5 + d.y / (2.0 * std::fabs(d.x)); // along the edge, 0 … 1
        return d.x > 0.0 ? t * q - kPi / 4.0 : 3.0 * kPi / 4.0 + (1.0 - t) * q;
    }
    const double s = 0.5 + d.x / (2.0 * std::fabs(d.y));
    return d.y > 0.0 ? kPi / 4.0 + (1.0 - s) * q : 5.0 * kPi / 4.0 + s * q;
}

// A uniform number in [0, 1) from two indices (splitmix64): the same strands
// for the same scene, whatever the order of the work.
double hashUniform(uint64_t a, uint64_t b) {
    uint64_t x = a * 0x9e3779b97f4a7c15ull + b + 0x632be59bd9b4e019ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    x ^= x >> 31;
    return double(x >> 11) * 0x1.0p-53;
}

// x in [0, 1] with smoothstep(0, 1, x) = y (3x² − 2x³ = y).
double inverseSmoothstep(double y) {
    return 0.5 - std::sin(std::asin(std::clamp(1.0 - 2.0 * y, -1.0, 1.0)) / 3.0);
}

// The texture coordinate r a cluster runs over, [r0, r1]: its tiles are
// floor(r0) … ceil(r1) − 1.
std::pair<double, double> textureRange(const SceneCluster& c, double length) {
    const HairAttributes& a = c.attributes;
    if (a.tiling == HairAttributes::Tiling::kOnce)
        return {0.0, 1.0};
    return {a.textureOffset, a.textureOffset + length / a.repeatLength};
}

} // namespace

Result<StrandModel> exportSceneStrands(const PreparedScene& scene,
                                       const StrandExportOptions& options,
                                       StrandExportStats* stats) {
    StrandExportStats st;
    VKH_ASSERT(options.only.empty() || options.only.size() == scene.clusters.size());
    auto chosen = [&](size_t ci) { return options.only.empty() || options.only[ci]; };
    std::map<uint32_t, TextureLines> sampled; // per texture
    for (size_t ci = 0; ci < scene.clusters.size(); ++ci) {
        const uint32_t ti = scene.clusterTextures[ci];
        if (!chosen(ci) || sampled.count(ti))
            continue;
        // The texture's strands, regrown from the recipe its provenance records.
        const auto recipe = texelgen::recipeFromProvenance(scene.textures[ti].provenance);
        if (!recipe)
            return makeError("texture '", scene.textureNames[ti],
                             "' records no recipe to regrow its strands from (it was baked from "
                             "strands: export needs a recipe texture)");
        const std::vector<texelgen::Strand> strands = texelgen::growStrands(*recipe);
        TextureLines& out = sampled[ti];
        out.fadedDensity = fadedTextureDensity(scene.textures[ti]);
        for (const texelgen::Strand& s : strands) {
            texelgen::CardinalSpline spline(s.points, s.tension);
            std::vector<glm::dvec3> line;
            const int n = std::max(1, spline.segmentCount() * options.samplesPerSpan);
            for (int k = 0; k <= n; ++k)
                line.push_back(spline.position(spline.maxParameter() * k / n));
            out.lines.push_back(std::move(line));
        }
        st.textureStrands += strands.size();
    }
    // What the export will write, bounded before anything is allocated: a
    // tiny repeatLength multiplies the tiles along a cluster, and every tile
    // holds every texture strand.
    double planned = 0.0;
    for (size_t ci = 0; ci < scene.clusters.size(); ++ci) {
        if (!chosen(ci))
            continue;
        const SceneCluster& c = scene.clusters[ci];
        const auto [r0, r1] = textureRange(c, GeneralizedCylinder(c.shape).length());
        const double tiles = std::ceil(r1) - std::floor(r0);
        double perTile = 0.0;
        for (const auto& line : sampled[scene.clusterTextures[ci]].lines)
            perTile += double(line.size());
        perTile *= double(c.attributes.acrossTiles());
        const double own = tiles * perTile;
        if (!std::isfinite(tiles) || tiles > double(options.maxPoints) ||
            !(own <= double(options.maxPoints)))
            return makeError("cluster ", ci + 1, " of node '", c.node, "': repeatLength ",
                             c.attributes.repeatLength, " makes ", tiles,
                             " texture tiles along it; the export would write over ",
                             options.maxPoints, " points (give the cluster a larger repeatLength)");
        planned += own;
        if (!(planned <= double(options.maxPoints)))
            return makeError("the scene's first ", ci + 1, " clusters would write over ",
                             options.maxPoints, " points (fewer clusters, or larger repeatLength)");
    }
    StrandModel m;
    m.defaultThickness = 0.0f;
    m.info = "vkhair export";
    for (size_t ci = 0; ci < scene.clusters.size(); ++ci) {
        if (!chosen(ci))
            continue;
        const SceneCluster& c = scene.clusters[ci];
        const uint32_t ti = scene.clusterTextures[ci];
        const texelgen::FuzzyTexture& tex = scene.textures[ti];
        const GeneralizedCylinder g(c.shape);
        const HairAttributes& a = c.attributes;
        const bool once = a.tiling == HairAttributes::Tiling::kOnce;
        // Named, not a structured binding: the lambdas below capture them
        // (clang 14, which builds the fuzzers, cannot capture bindings).
        const std::pair<double, double> range = textureRange(c, g.length());
        const double r0 = range.first, r1 = range.second;
        const TextureLines& lines = sampled[ti];
        // Widths follow the local radius (a ray through the axis crosses the
        // same nx texture cells whatever the radius, so strands squeezed
        // into a thinner stretch must thin to keep its optical depth) and
        // the texture's fuzzy edge; their scale is set once the cluster's
        // strands are out, below.
        const size_t firstPoint = m.points.size(), firstStrand = m.counts.size();
        // The renderer fades a cluster's density out over the last
        // clusterTipFade of its length (and a grown one's in over its root
        // fade);
        // strands do it by number: each texture strand (in every tile) ends
        // at its own u, drawn so that the share still running at u is that
        // fade, and starts likewise.
        const double rootFade = clusterRootFade(c), tipFade = clusterTipFade(c);
        // Tiles across the cross-section (tilesAcross), mirrored as the
        // append pass fetches them: the texture's t runs over 1/across of
        // the square in each, reversed in every other one. Each holds every
        // texture strand, with ends of its own.
        const int across = a.acrossTiles();
        const size_t nLines = lines.lines.size();
        std::vector<double> uStart(nLines * size_t(across)), uEnd(nLines * size_t(across));
        for (size_t li = 0; li < uStart.size(); ++li) {
            uEnd[li] = 1.0 - tipFade + tipFade * inverseSmoothstep(hashUniform(ci, 2 * li));
            uStart[li] = rootFade * inverseSmoothstep(hashUniform(ci, 2 * li + 1));
        }
        ++st.clusters;
        const int kFirst = int(std::floor(r0)), kEnd = int(std::ceil(r1));
        st.tiles += size_t(kEnd - kFirst);
        // A texture strand runs on from tile to tile where its end in one
        // is its start in the next — always with mirrored tiles, which meet
        // at the same (x, y) — so each is written as one whole strand, root
        // to tip, as the hair it stands for is (a fit of the export groups
        // whole strands into locks, not tile-long pieces of them). In a
        // mirrored tile the line is walked from its z = 1 end, so u grows
        // along every strand. Where the ends do not meet (repeat tiling) the
        // strand breaks at the seam, as the rendered texture does.
        constexpr double kJoin = 1e-4;     // texture units across
        constexpr double kJoinAlong = 0.1; // tiles along
        for (size_t ai = 0; ai < uStart.size(); ++ai) {
            const size_t li = ai % nLines;
            const int tileAcross = int(ai / nLines);
            const auto& line = lines.lines[li];
            std::vector<glm::vec3> pts;
            std::vector<float> widths;
            auto flush = [&] {
                if (pts.size() >= 2) {
                    m.counts.push_back(uint32_t(pts.size()));
                    m.points.insert(m.points.end(), pts.begin(), pts.end());
                    m.thickness.insert(m.thickness.end(), widths.begin(), widths.end());
                    m.color.insert(m.color.end(), pts.size(), a.shading.hairColor);
                }
                pts.clear();
                widths.clear();
            };
            // The texture point (x, y), u and r last written, to join the
            // next tile's start to.
            glm::dvec2 lastXY(0.0);
            double lastU = 0.0, lastR = 0.0;
            auto add = [&](const glm::dvec3& p, double u, double r) {
                if (!pts.empty() && glm::dvec2(p) == lastXY && u == lastU)
                    return; // the same point, reached from both tiles
                lastXY = glm::dvec2(p), lastU = u, lastR = r;
                const double ty =
                    (double(tileAcross) + (tileAcross & 1 ? 1.0 - p.y : p.y)) / double(across);
                const glm::dvec2 d(p.x - 0.5, ty - 0.5);
                const double rho = std::min(1.0, 2.0 * std::max(std::fabs(d.x), std::fabs(d.y)));
                const Frame f = g.frameAt(u); // once a point, not again for its contour point
                const glm::dvec3 w =
                    rho < 1e-9
                        ? f.origin
                        : f.origin + rho * (g.surfacePoint(f, u, boundaryAngle(d)) - f.origin);
                pts.push_back(glm::vec3(w));
                widths.push_back(float(g.radiusAt(u) * gpu::edgeFade(float(rho))));
                if (pts.size() == 65536)
                    flush();
            };
            // The strand runs over [lo, hi] of the cluster: a segment that
            // crosses an end is cut there (u is linear in the texture's z
            // within a tile), not at its last point inside.
            const double lo = std::max(0.0, uStart[ai]), hi = std::min(1.0, uEnd[ai]);
            for (int k = kFirst; k < kEnd; ++k) {
                const bool flip = a.tiling == HairAttributes::Tiling::kMirror && (k & 1);
                // The texture coordinate r along the cluster of texture
                // point p in this tile, and its u.
                auto rOf = [&](const glm::dvec3& p) {
                    const double z = std::clamp(p.z, 0.0, 1.0);
                    return double(k) + (flip ? 1.0 - z : z);
                };
                auto uOf = [&](const glm::dvec3& p) {
                    const double r = rOf(p);
                    return once ? r : (r - r0) / (r1 - r0);
                };
                const size_t n = line.size();
                auto at = [&](size_t j) -> const glm::dvec3& { return line[flip ? n - 1 - j : j]; };
                // Joined to the last tile's piece only where it starts where
                // that one ended.
                if (!pts.empty() && !(glm::length(glm::dvec2(at(0)) - lastXY) < kJoin &&
                                      std::fabs(rOf(at(0)) - lastR) < kJoinAlong))
                    flush();
                double u0 = 0.0;
                for (size_t j = 0; j < n; ++j) {
                    const double u = uOf(at(j));
                    const bool inside = u >= lo && u <= hi;
                    if (j > 0) {
                        const bool wasInside = u0 >= lo && u0 <= hi;
                        for (double end : {lo, hi}) {
                            // Crossing `end` between the two points, either way.
                            if ((u0 - end) * (u - end) < 0.0 && wasInside != inside) {
                                const double t = (end - u0) / (u - u0);
                                const glm::dvec3 q = at(j - 1) + t * (at(j) - at(j - 1));
                                add(q, end, rOf(q));
                                if (!inside)
                                    flush(); // the cluster, or this strand, ends here
                            }
                        }
                    }
                    if (inside)
                        add(at(j), u, rOf(at(j)));
                    else
                        flush();
                    u0 = u;
                }
            }
            flush();
        }
        // The cluster's strands hold the hair its volume does: Σ width ×
        // length equals ∫σ dV, what the shadow grid splats for it, so both
        // cast the same shadow and cover as much on average. (Counting it
        // from the bake instead, α per cell visited, misses that a cell
        // across a cluster is some 3× narrower than one along it: the
        // strands came out 0.65× as much hair.)
        double held = 0.0;
        for (size_t i = firstPoint, s = firstStrand; s < m.counts.size(); i += m.counts[s++])
            for (size_t j = i; j + 1 < i + m.counts[s]; ++j)
                held += 0.5 * double(m.thickness[j] + m.thickness[j + 1]) *
                        double(glm::length(m.points[j + 1] - m.points[j]));
        // The material's density scale thickens the cluster's hair in the
        // renderer (and its shadow), so it thickens its strands too.
        const double want =
            a.shading.densityScale * clusterHairVolume(c, lines.fadedDensity, double(tex.nx));
        const float scale = held > 0.0 ? float(want / held) : 0.0f;
        for (size_t i = firstPoint; i < m.thickness.size(); ++i)
            m.thickness[i] *= scale;
        st.strandCluster.resize(m.counts.size(), uint32_t(ci));
    }
    if (stats)
        *stats = st;
    if (m.counts.empty())
        return makeError("the scene's clusters make no strands to export");
    return m;
}

std::vector<glm::vec3> pbrtBezierThrough(const std::vector<glm::vec3>& p) {
    // Catmull–Rom through the points as cubic Bézier segments: segment i
    // runs p[i] → p[i+1] with inner control points a sixth of the
    // neighbours' chord along; past the ends the neighbour is the mirror of
    // the next point (the end tangent follows the first and last segment).
    if (p.size() == 1)
        return {p[0], p[0], p[0], p[0]};
    const size_t n = p.size();
    auto at = [&](long i) {
        if (i < 0)
            return 2.0f * p[0] - p[1];
        if (i >= long(n))
            return 2.0f * p[n - 1] - p[n - 2];
        return p[size_t(i)];
    };
    std::vector<glm::vec3> b;
    b.reserve(3 * (n - 1) + 1);
    b.push_back(p[0]);
    for (long i = 0; i + 1 < long(n); ++i) {
        b.push_back(at(i) + (at(i + 1) - at(i - 1)) / 6.0f);
        b.push_back(at(i + 1) - (at(i + 2) - at(i)) / 6.0f);
        b.push_back(at(i + 1));
    }
    return b;
}

Status writePbrtCurves(const std::string& path, const StrandModel& m) {
    AtomicOutput out(path);
    FILE* f = std::fopen(out.tempPath().c_str(), "w");
    if (!f)
        return makeError(path, ": cannot write");
    std::fprintf(f, "# vkhair export: %zu strands, %zu points (pbrt-v4; Include this file)\n",
                 m.strands(), m.points.size());
    const std::vector<size_t> first = m.firstPoints();
    glm::vec3 current(-1.0f);
    bool open = false;
    for (size_t s = 0; s < m.strands(); ++s) {
        const size_t a = first[s];
        const glm::vec3 color = m.color.empty() ? m.defaultColor : m.color[a];
        if (color != current) {
            if (open)
                std::fprintf(f, "AttributeEnd\n");
            std::fprintf(f, "AttributeBegin\n  Material \"hair\" \"rgb reflectance\" [%g %g %g]\n",
                         color.x, color.y, color.z);
            current = color;
            open = true;
        }
        const std::vector<glm::vec3> p(m.points.begin() + long(a),
                                       m.points.begin() + long(a + m.counts[s]));
        const size_t last = a + m.counts[s] - 1;
        const float w0 = m.thickness.empty() ? m.defaultThickness : m.thickness[a];
        const float w1 = m.thickness.empty() ? m.defaultThickness : m.thickness[last];
        std::fprintf(f,
                     "  Shape \"curve\" \"string basis\" \"bezier\" \"string type\" \"cylinder\" "
                     "\"float width0\" [%.9g] \"float width1\" [%.9g] \"point3 P\" [",
                     w0, w1);
        for (const glm::vec3& q : pbrtBezierThrough(p))
            std::fprintf(f, " %.9g %.9g %.9g", q.x, q.y, q.z);
        std::fprintf(f, " ]\n");
    }
    if (open)
        std::fprintf(f, "AttributeEnd\n");
    const bool ok = std::ferror(f) == 0;
    if (std::fclose(f) != 0 || !ok)
        return makeError(path, ": write failed");
    return out.commit();
}

} // namespace vkh
