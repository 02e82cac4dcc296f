#include "engine/scene/scene_setup.h"

#include "common/check.h"
#include "common/rng.h"
#include "engine/geometry/gltf_mesh.h"
#include "engine/geometry/mesh_distance.h"
#include "engine/grooming/cluster_growth.h"
#include "interchange/strand_files.h"
#include "shared/strand_points.h"
#include "texelgen/baker.h"
#include "texelgen/fzt_file.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <set>

namespace vkh {

namespace {

// The strand level of detail's shuffle: fixed, so a scene's strands keep
// their ranks (and a frame its pixels) from run to run.
constexpr uint64_t kStrandRankSeed = 0x5eedu;

MeshPrimitive uvSphere(float radius, glm::vec4 color) {
    MeshPrimitive p;
    p.mesh = "sphere";
    p.baseColor = color;
    const int rings = 48, segs = 96;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segs; ++j) {
            float th = 3.14159265f * float(i) / rings, ph = 6.2831853f * float(j) / segs;
            glm::vec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
            p.positions.push_back(radius * n);
            p.normals.push_back(n);
        }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segs; ++j) {
            uint32_t a = uint32_t(i * (segs + 1) + j), b = a + uint32_t(segs + 1);
            p.indices.insert(p.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    return p;
}
} // namespace

ShadowVolume sceneShadowVolume(const PreparedScene& scene, const std::vector<Light>& lights,
                               const ShadowOptions& options, const std::vector<Shading>* materials,
                               const Obstacle* blockers) {
    std::vector<const Obstacle*> obstacles;
    if (blockers)
        obstacles.push_back(blockers);
    else if (scene.meshDistance)
        obstacles.push_back(scene.meshDistance.get());
    // The grid covers the meshes too, so they receive the hair's shadow.
    ShadowOptions o = options;
    for (const MeshPrimitive& m : scene.meshes)
        for (const glm::vec3& p : m.positions)
            o.receiversMin = glm::min(o.receiversMin, glm::dvec3(p)),
            o.receiversMax = glm::max(o.receiversMax, glm::dvec3(p));
    // Clusters, then the drapes' cells.
    std::vector<SceneCluster> hair = scene.clusters;
    std::vector<uint32_t> textures = scene.clusterTextures, mats = scene.clusterMaterials;
    o.sigmaScale.assign(scene.clusters.size(), 1.0f);
    o.proxiesFrom = scene.clusters.size();
    for (const ShellProxy& p : scene.shellProxies) {
        hair.push_back(p.cluster);
        textures.push_back(p.texture);
        mats.push_back(p.material);
        o.sigmaScale.push_back(p.sigma);
    }
    return buildShadowVolume(hair, textures, mats, scene.textures,
                             materials ? *materials : scene.settings.materials, obstacles, lights,
                             o, scene.strandPoints);
}

std::vector<const texelgen::FuzzyTexture*>
texturePointers(const std::vector<texelgen::FuzzyTexture>& textures) {
    std::vector<const texelgen::FuzzyTexture*> p;
    for (const auto& t : textures)
        p.push_back(&t);
    return p;
}

std::vector<uint32_t> textureWidths(const std::vector<texelgen::FuzzyTexture>& textures) {
    std::vector<uint32_t> w;
    for (const auto& t : textures)
        w.push_back(t.nx);
    return w;
}

namespace {

// Each scene mesh's primitives, in world space, as a range of out.meshes.
using MeshRanges = std::vector<std::pair<size_t, size_t>>;

Result<MeshRanges> loadMeshes(const Scene& scene, PreparedScene& out) {
    MeshRanges ranges;
    for (const SceneMesh& m : scene.meshes) {
        const size_t first = out.meshes.size();
        if (m.file.empty()) {
            out.meshes.push_back(transformed(uvSphere(m.sphereRadius, m.color), m.transform));
            ranges.push_back({first, out.meshes.size()});
            continue;
        }
        auto loaded = loadGltf(m.file);
        if (!loaded)
            return loaded.error();
        const int imageBase = int(out.meshImages.size());
        out.meshImages.insert(out.meshImages.end(), loaded->images.begin(), loaded->images.end());
        for (const MeshPrimitive& p : loaded->primitives) {
            out.meshes.push_back(transformed(p, m.transform));
            if (p.baseColorImage >= 0)
                out.meshes.back().baseColorImage = imageBase + p.baseColorImage;
        }
        ranges.push_back({first, out.meshes.size()});
        // The node's motion may be its file's own animation: its samples,
        // carried into the scene by the node's transform.
        if (out.motion && out.motion->node == m.node && !out.motion->animation.empty()) {
            NodeMotion& mo = *out.motion;
            const MeshAnimation* anim = nullptr;
            std::string names;
            for (const MeshAnimation& a : loaded->animations) {
                if (a.name == mo.animation)
                    anim = &a;
                names += (names.empty() ? "'" : ", '") + a.name + "'";
            }
            if (!anim)
                return makeError(scene.file, ": node '", m.node, "': its mesh ", m.file,
                                 " has no animation '", mo.animation, "' (",
                                 names.empty() ? std::string("it has none") : "it has " + names,
                                 ")");
            mo.gltf = *anim;
            mo.fileToScene = glm::dmat4(m.transform);
        }
    }
    // Their distance, once: growth, drapes and light through hair share it.
    if (!out.meshes.empty()) {
        auto distance = MeshDistance::build(out.meshes);
        if (!distance)
            return makeError(scene.file, ": ", distance.error().message);
        out.meshDistance = std::move(*distance);
    }
    return ranges;
}

// The primitive of out.meshes a rule grows (or drapes) from: its mesh node's
// primitive whose material (or mesh) has the rule's name. Rule: GrowRule or
// DrapeRule (where, node, mesh, material).
template <class Rule>
Result<size_t> growthRegion(const Scene& scene, const MeshRanges& ranges, const PreparedScene& out,
                            const Rule& g) {
    size_t mi = scene.meshes.size();
    for (size_t i = 0; i < scene.meshes.size(); ++i)
        if (scene.meshes[i].node == g.mesh)
            mi = i;
    if (mi == scene.meshes.size()) {
        std::string names;
        for (const SceneMesh& m : scene.meshes)
            names += (names.empty() ? "'" : ", '") + m.node + "'";
        return makeError(g.where, ": node '", g.node, "' grows from mesh '", g.mesh,
                         "', but no node of that name has a mesh (",
                         names.empty() ? std::string("there are none") : "meshes: " + names, ")");
    }
    const SceneMesh& mesh = scene.meshes[mi];
    auto [first, last] = ranges[mi];
    size_t region = last;
    for (size_t i = first; i < last; ++i)
        if (out.meshes[i].material == g.material ||
            (region == last && out.meshes[i].mesh == g.material))
            region = i;
    if (region == last && mesh.file.empty())
        return makeError(g.where, ": node '", g.node, "' grows from material '", g.material,
                         "' of node '", g.mesh,
                         "', a sphere, which has no materials: grow from "
                         "the sphere itself with \"from\": {\"sphere\": {\"center\": [x, y, z], "
                         "\"radius\": r}}");
    if (region == last) {
        std::string names;
        for (size_t i = first; i < last; ++i)
            names += (names.empty() ? "'" : ", '") + out.meshes[i].material + "'";
        return makeError(g.where, ": node '", g.node, "' grows from material '", g.material,
                         "', which ", mesh.file, " does not have (it has ",
                         names.empty() ? std::string("none") : names, ")");
    }
    if (out.meshes[region].triangles() == 0)
        return makeError(g.where, ": material '", g.material, "' has no triangles to grow from");
    return region;
}

Status growAll(const Scene& scene, const MeshRanges& ranges, PreparedScene& out, int threads,
               bool progress) {
    for (const GrowRule& g : scene.growth) {
        if (g.mesh.empty()) {
            SphereObstacle sphere(glm::dvec3(g.sphereCenter), g.sphereRadius);
            auto grown = growClusters(g, nullptr, sphere, threads, progress);
            if (!grown)
                return grown.error();
            out.clusters.insert(out.clusters.end(), grown->begin(), grown->end());
            continue;
        }
        auto region = growthRegion(scene, ranges, out, g);
        if (!region)
            return region.error();
        out.meshes[*region].hairRegion = true;
        // Hair stays out of every mesh of the scene: the same distance the
        // shadows use.
        auto grown = growClusters(g, &out.meshes[*region], *out.meshDistance, threads, progress);
        if (!grown)
            return grown.error();
        out.clusters.insert(out.clusters.end(), grown->begin(), grown->end());
    }
    return {};
}

// Short hair: each drape rule's grid settled over the scene's meshes (the
// distance growth uses); its region remembered for the shells.
Status drapeAll(const Scene& scene, const MeshRanges& ranges, PreparedScene& out) {
    for (const DrapeRule& r : scene.drapes) {
        auto region = growthRegion(scene, ranges, out, r);
        if (!region)
            return region.error();
        out.meshes[*region].hairRegion = true;
        PreparedDrape d;
        d.rule = r;
        d.region = *region;
        auto onRegion = MeshDistance::build({out.meshes[*region]});
        if (!onRegion)
            return makeError(r.where, ": ", onRegion.error().message);
        d.regionDistance = std::move(*onRegion);
        out.drapes.push_back(std::move(d));
    }
    return {};
}

} // namespace

Status redrapeScene(PreparedScene& out, bool progress) {
    out.shellVertices.clear();
    out.shellProxies.clear();
    for (PreparedDrape& d : out.drapes) {
        const DrapeRule& r = d.rule;
        auto grid = drapeCloth(r.drape, *out.meshDistance, progress);
        if (!grid)
            return makeError(r.where, ": ", grid.error().message);
        const double near = 2.0 * r.drape.thickness + 1e-4;
        const MeshDistance& regionDistance = *d.regionDistance;
        const texelgen::FuzzyTexture& t = out.textures[d.texture];
        const ShellTexture tex{d.material, d.texture, t.nx, t.nz};
        ShellGeometry g = buildShell(*grid, r.shell, tex, [&](glm::dvec3 p) {
            return std::fabs(regionDistance.closestWithin(p, near).distance) < near;
        });
        if (g.cells == 0)
            return makeError(r.where, ": no cell of the settled grid rests on '", r.material,
                             "': move 'centre' over it or make 'size' larger");
        for (const ShellCell& cell : g.cellShapes) {
            ShellProxy p;
            p.cluster.node = r.node;
            p.cluster.attributes = r.attributes;
            p.cluster.shape.trajectory = {cell.base, cell.top};
            p.cluster.shape.rootRadius = p.cluster.shape.tipRadius = cell.radius;
            p.texture = tex.texture;
            p.material = tex.material;
            // The splat takes texture cells 2r/nx across; the shells' are
            // height/nz up the cell.
            const double height = glm::length(cell.top - cell.base);
            p.sigma = height > 0.0 ? float(2.0 * cell.radius * t.nz / (height * t.nx)) : 0.0f;
            out.shellProxies.push_back(std::move(p));
        }
        d.grid = std::move(*grid);
        d.cells = g.cells;
        out.shellVertices.insert(out.shellVertices.end(), g.vertices.begin(), g.vertices.end());
    }
    return {};
}

namespace {

// Each texture the clusters and drapes use, once, in order of first use:
// baked or read.
Status gatherTextures(const Scene& scene, PreparedScene& out, int threads, bool progress) {
    auto indexOf = [&](const std::string& name) -> Result<uint32_t> {
        auto at = std::find(out.textureNames.begin(), out.textureNames.end(), name);
        if (at == out.textureNames.end()) {
            if (out.textureNames.size() == VKH_MAX_HAIR_TEXTURES)
                return makeError(scene.file, ": the hair uses more than ", VKH_MAX_HAIR_TEXTURES,
                                 " fuzzy textures");
            out.textureNames.push_back(name);
            at = out.textureNames.end() - 1;
        }
        return uint32_t(at - out.textureNames.begin());
    };
    for (const auto& c : out.clusters) {
        auto i = indexOf(c.attributes.texture);
        if (!i)
            return i.error();
        out.clusterTextures.push_back(*i);
    }
    for (PreparedDrape& d : out.drapes) {
        auto i = indexOf(d.rule.attributes.texture);
        if (!i)
            return i.error();
        d.texture = *i;
    }
    for (const std::string& name : out.textureNames) {
        auto src = scene.textures.find(name);
        if (src == scene.textures.end()) {
            std::string names;
            for (const auto& [n, t] : scene.textures)
                names += (names.empty() ? "'" : ", '") + n + "'";
            return makeError(scene.file, ": no texture named '", name, "' (",
                             names.empty() ? std::string("the scene has none") : "it has " + names,
                             ")");
        }
        if (src->second.recipe) {
            texelgen::BakeOptions o;
            o.threads = threads;
            o.progress = progress;
            o.progressLabel = "vkhair: baking texture '" + name + "'";
            out.textures.push_back(texelgen::bakeRecipe(*src->second.recipe, o).texture);
        } else {
            auto t = texelgen::readFzt(src->second.file);
            if (!t)
                return t.error();
            out.textures.push_back(std::move(*t));
        }
    }
    return {};
}

// Materials: each distinct set of hair attributes once, from index 1; the
// index of each cluster's (and, in out.drapes, each drape's).
Result<std::vector<uint32_t>> assignMaterials(const Scene& scene, PreparedScene& out) {
    std::vector<Shading>& materials = out.settings.materials;
    std::vector<uint32_t> materialOf;
    std::vector<const Shading*> all;
    for (const auto& c : out.clusters)
        all.push_back(&c.attributes.shading);
    for (const PreparedDrape& d : out.drapes)
        all.push_back(&d.rule.attributes.shading);
    for (const SceneStrands& s : scene.strands)
        all.push_back(&s.attributes.shading);
    for (const Shading* shading : all) {
        const Shading& sh = *shading;
        uint32_t found = 0;
        for (size_t i = 0; i < materials.size(); ++i)
            if (materials[i] == sh)
                found = uint32_t(i + 1);
        if (!found) {
            if (materials.size() + 1 >= VKH_MAX_MATERIALS)
                return makeError(scene.file, ": more than ", VKH_MAX_MATERIALS - 1,
                                 " different hair materials");
            materials.push_back(sh);
            found = uint32_t(materials.size());
        }
        materialOf.push_back(found);
    }
    for (size_t k = 0; k < out.drapes.size(); ++k)
        out.drapes[k].material = materialOf[out.clusters.size() + k];
    out.strandMaterials.assign(materialOf.begin() + long(out.clusters.size() + out.drapes.size()),
                               materialOf.end());
    materialOf.resize(out.clusters.size());
    return materialOf;
}

// Each strand file read, transformed to world space and packed for the GPU
// (packStrands), every node's strands emitted rank by rank.
Status loadStrands(const Scene& scene, PreparedScene& out) {
    StrandsByRank byRank(VKH_STRAND_RANKS);
    uint64_t total = 0;
    for (size_t k = 0; k < scene.strands.size(); ++k) {
        const SceneStrands& s = scene.strands[k];
        auto m = readStrandFile(s.file);
        if (!m)
            return m.error();
        // A node that draws nothing is a mistake worth naming (the wrong
        // file, an export that failed), not an empty image.
        if (m->strands() == 0)
            return makeError(s.file, ": the file holds no strands (node '", s.node,
                             "' would draw nothing)");
        total += m->points.size();
        if (total > kMaxStrandPoints)
            return makeError(s.file, ": the scene's strands have ", total, " points; at most ",
                             kMaxStrandPoints, " fit one storage binding on every device");
        const uint32_t material = out.strandMaterials[k];
        packStrands(
            *m, s.transform, float(s.width), [&](size_t) { return material; }, k, byRank);
    }
    out.strandPoints.clear();
    appendStrandsByRank(out.strandPoints, byRank);
    return {};
}

} // namespace

// A seeded shuffle of the model's strands cut into VKH_STRAND_RANKS equal
// shares, so that any fraction kept is that fraction of the strands, spread
// over the whole model.
void packStrands(const StrandModel& m, const glm::mat4& transform, float width,
                 const std::function<uint32_t(size_t)>& materialOf, uint64_t stream,
                 StrandsByRank& byRank) {
    VKH_ASSERT_EQ(byRank.size(), size_t(VKH_STRAND_RANKS));
    const size_t n = m.strands();
    std::vector<uint32_t> order(n);
    for (size_t j = 0; j < n; ++j)
        order[j] = uint32_t(j);
    Pcg32 rng(kStrandRankSeed, stream);
    for (size_t j = n; j > 1; --j)
        std::swap(order[j - 1], order[rng.below(uint32_t(j))]);
    // Widths scale with the transform (the cube root of its volume scale).
    const float scale = std::cbrt(std::fabs(glm::determinant(glm::mat3(transform))));
    size_t at = 0;
    for (size_t j = 0; j < n; ++j) {
        const uint32_t count = m.counts[j];
        const uint32_t rank = uint32_t(uint64_t(order[j]) * VKH_STRAND_RANKS / n);
        const uint32_t material = materialOf(j);
        std::vector<glm::uvec4>& dst = byRank[rank];
        for (uint32_t i = 0; i < count; ++i, ++at) {
            const glm::vec3 p = glm::vec3(transform * glm::vec4(m.points[at], 1.0f));
            const float w =
                width > 0.0f ? width
                             : scale * (m.thickness.empty() ? m.defaultThickness : m.thickness[at]);
            dst.push_back(gpu::packStrandPoint(p, w, material, i + 1 == count, rank));
        }
    }
}

void appendStrandsByRank(std::vector<glm::uvec4>& points, StrandsByRank& byRank) {
    VKH_ASSERT_EQ(byRank.size(), size_t(VKH_STRAND_RANKS));
    // Both sorted by rank: merged rank by rank, each rank's strands whole.
    std::vector<glm::uvec4> merged;
    size_t extra = 0;
    for (const auto& r : byRank)
        extra += r.size();
    merged.reserve(points.size() + extra);
    size_t at = 0;
    for (uint32_t rank = 0; rank < VKH_STRAND_RANKS; ++rank) {
        while (at < points.size() && gpu::strandPointRank(points[at]) == rank)
            merged.push_back(points[at++]);
        merged.insert(merged.end(), byRank[rank].begin(), byRank[rank].end());
        byRank[rank] = {};
    }
    VKH_ASSERT_EQ(at, points.size());
    points = std::move(merged);
}

Result<PreparedScene> prepareScene(const Scene& scene, int threads, bool progress) {
    PreparedScene out;
    out.clusters = scene.clusters;
    out.motion = scene.motion; // a glTF animation's samples come with the meshes
    auto ranges = loadMeshes(scene, out);
    if (!ranges)
        return ranges.error();
    VKH_TRY(growAll(scene, *ranges, out, threads, progress));
    VKH_TRY(drapeAll(scene, *ranges, out));
    if (out.clusters.empty() && out.drapes.empty() && scene.strands.empty())
        return makeError(scene.file, ": the scene has no hair (clusters, grow, drape or strands)");
    VKH_TRY(gatherTextures(scene, out, threads, progress));
    if (out.textures.empty()) {
        // Strands only: the renderer's atlas still needs a texture.
        texelgen::FuzzyTexture none;
        none.nx = none.ny = none.nz = 1;
        none.density = {0};
        none.tangent = {{0, 0, 0, 0}};
        none.provenance = "{}";
        out.textures.push_back(std::move(none));
        out.textureNames.push_back("");
    }
    RenderSettings& s = out.settings;
    s.width = scene.width;
    s.supersample = scene.antialias;
    s.height = scene.height;
    s.camera = scene.camera;
    s.lights = scene.lights;
    s.shadows = scene.shadows;
    s.shadowResolution = scene.shadowResolution;
    s.background = scene.background;
    s.drawVolumeBox = false;
    auto materialOf = assignMaterials(scene, out);
    if (!materialOf)
        return materialOf.error();
    out.rings = buildClusterRings(out.clusters, *materialOf, out.clusterTextures,
                                  textureWidths(out.textures));
    out.clusterMaterials = std::move(*materialOf);
    VKH_TRY(loadStrands(scene, out));
    VKH_TRY(redrapeScene(out, progress));
    sceneBounds(out, s.boundsMin, s.boundsMax);
    if (scene.motion) {
        for (size_t i = 0; i < scene.meshes.size(); ++i)
            if (scene.meshes[i].node == scene.motion->node)
                out.movingMeshes = (*ranges)[i];
    }
    return out;
}

void sceneBounds(const PreparedScene& scene, glm::vec3& lo, glm::vec3& hi) {
    lo = glm::vec3(INFINITY), hi = glm::vec3(-INFINITY);
    auto add = [&](glm::vec3 p, float r) {
        if (!std::isfinite(p.x + p.y + p.z + r))
            return;
        lo = glm::min(lo, p - r), hi = glm::max(hi, p + r);
    };
    // A contour lies within its radius along the normal and radius × aspect
    // along the binormal, its bend moving the wide axis's ends by at most
    // bend·(radius·aspect)²/2: a sphere of that holds it.
    for (const gpu::ClusterRing& r : scene.rings.rings) {
        const float wide = r.normal.w * std::max(1.0f, r.binormal.w);
        add(glm::vec3(r.origin), wide + 0.5f * std::fabs(r.shape.x) * wide * wide);
    }
    for (const MeshPrimitive& m : scene.meshes)
        for (const glm::vec3& p : m.positions)
            add(p, 0.0f);
    for (const glm::uvec4& p : scene.strandPoints)
        add(gpu::strandPointPosition(p), 0.5f * gpu::strandPointWidth(p));
    for (const gpu::SliceVertex& v : scene.shellVertices)
        add(glm::vec3(v.world), 0.0f);
}

} // namespace vkh
