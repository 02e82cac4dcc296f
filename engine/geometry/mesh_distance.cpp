#include "engine/geometry/mesh_distance.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <embree3/rtcore.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <unordered_map>

namespace vkh {

SurfacePoint SphereObstacle::closest(glm::dvec3 p) const {
    glm::dvec3 d = p - m_centre;
    double len = glm::length(d);
    glm::dvec3 n = len > 0.0 ? d / len : glm::dvec3(0, 1, 0);
    return {m_centre + m_radius * n, n, len - m_radius};
}

// Ericson, Real-Time Collision Detection §5.1.5, with the feature recorded.
glm::dvec3 MeshDistance::closestOnTriangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c,
                                           int& feature) {
    glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0)
        return feature = 4, a;
    glm::dvec3 bp = p - b;
    double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3)
        return feature = 5, b;
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0)
        return feature = 1, a + (d1 / (d1 - d3)) * ab;
    glm::dvec3 cp = p - c;
    double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6)
        return feature = 6, c;
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0)
        return feature = 3, a + (d2 / (d2 - d6)) * ac;
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return feature = 2, b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    double denom = 1.0 / (va + vb + vc);
    return feature = 0, a + ab * (vb * denom) + ac * (vc * denom);
}

struct MeshDistanceQuery {
    const MeshDistance* mesh;
    glm::dvec3 p;
    double best = std::numeric_limits<double>::infinity();
    glm::dvec3 point{0.0};
    uint32_t tri = 0;
    int feature = 0;
    bool found = false;

    static bool visit(RTCPointQueryFunctionArguments* args) {
        auto* q = static_cast<MeshDistanceQuery*>(args->userPtr);
        // Embree hands over every triangle whose box meets the search
        // sphere; most lie wholly farther than the best so far, which their
        // bounding sphere shows for a fraction of the exact test's cost.
        const glm::vec4& sphere = q->mesh->m_triSphere[args->primID];
        const glm::dvec3 off = q->p - glm::dvec3(sphere);
        const double reach = q->best + double(sphere.w);
        if (glm::dot(off, off) > reach * reach)
            return false;
        const MeshDistance::TriGeometry& t = q->mesh->m_triGeometry[args->primID];
        int feature = 0;
        glm::dvec3 c = MeshDistance::closestOnTriangle(q->p, t.a, t.b, t.c, feature);
        const glm::dvec3 pc = q->p - c;
        const double d2 = glm::dot(pc, pc);
        if (d2 > q->best * q->best * (1.0 + 1e-9)) // surely farther: no square root
            return false;
        const double d = std::sqrt(d2);
        if (d >= q->best)
            return false;
        q->best = d, q->point = c, q->tri = args->primID, q->feature = feature, q->found = true;
        // Slightly larger than d: the BVH's bounds are floats.
        args->query->radius = float(d * (1.0 + 1e-5) + 1e-7);
        return true;
    }
};

Result<std::shared_ptr<const MeshDistance>>
MeshDistance::build(const std::vector<MeshPrimitive>& primitives) {
    std::shared_ptr<MeshDistance> m(new MeshDistance());
    // Weld by exact position: glTF splits vertices at UV and normal seams.
    std::unordered_map<std::string, uint32_t> weld;
    auto vertexOf = [&](glm::vec3 p) {
        std::string key(reinterpret_cast<const char*>(&p), sizeof p);
        auto [it, added] = weld.emplace(key, uint32_t(m->m_vertices.size()));
        if (added)
            m->m_vertices.push_back(glm::dvec3(p));
        return it->second;
    };
    std::unordered_map<uint64_t, uint32_t> edges;
    auto edgeOf = [&](uint32_t a, uint32_t b) {
        uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
        auto [it, added] = edges.emplace(key, uint32_t(m->m_edgeNormal.size()));
        if (added)
            m->m_edgeNormal.push_back(glm::dvec3(0.0));
        return it->second;
    };
    for (const MeshPrimitive& prim : primitives) {
        for (size_t i = 0; i + 2 < prim.indices.size(); i += 3) {
            Tri t;
            bool valid = true;
            glm::dvec3 given(0.0); // the file's vertex normals, summed
            for (int k = 0; k < 3; ++k) {
                uint32_t idx = prim.indices[i + size_t(k)];
                if (idx >= prim.positions.size()) {
                    valid = false;
                    break;
                }
                t.v[k] = vertexOf(prim.positions[idx]);
                if (idx < prim.normals.size())
                    given += glm::dvec3(prim.normals[idx]);
            }
            if (!valid || t.v[0] == t.v[1] || t.v[1] == t.v[2] || t.v[0] == t.v[2])
                continue;
            const auto& v = m->m_vertices;
            glm::dvec3 n = glm::cross(v[t.v[1]] - v[t.v[0]], v[t.v[2]] - v[t.v[0]]);
            double len = glm::length(n);
            if (!(len > 1e-30))
                continue; // degenerate: no normal, and never the only closest feature
            // Outward is what the file's normals say where it has them:
            // winding is not consistent in every file (or every sphere).
            if (glm::dot(n, given) < 0.0)
                n = -n, std::swap(t.v[1], t.v[2]);
            m->m_faceNormal.push_back(n / len);
            for (int k = 0; k < 3; ++k)
                t.edge[k] = edgeOf(t.v[k], t.v[(k + 1) % 3]);
            m->m_tris.push_back(t);
        }
    }
    if (m->m_tris.empty())
        return makeError("mesh distance: the mesh has no triangles with area");
    m->m_triGeometry.reserve(m->m_tris.size());
    m->m_triSphere.reserve(m->m_tris.size());
    m->m_bounds = {m->m_vertices[m->m_tris[0].v[0]], m->m_vertices[m->m_tris[0].v[0]]};
    for (const Tri& t : m->m_tris) {
        const auto& v = m->m_vertices;
        MeshDistance::TriGeometry g{v[t.v[0]], v[t.v[1]], v[t.v[2]]};
        for (glm::dvec3 corner : {g.a, g.b, g.c}) {
            m->m_bounds.lo = glm::min(m->m_bounds.lo, corner);
            m->m_bounds.hi = glm::max(m->m_bounds.hi, corner);
        }
        // A float sphere (a sixth of the bytes: the query is bound by memory)
        // that holds the triangle, its own rounding included.
        const glm::vec3 centre((g.a + g.b + g.c) / 3.0);
        double r = 0.0;
        for (glm::dvec3 corner : {g.a, g.b, g.c})
            r = std::max(r, glm::length(corner - glm::dvec3(centre)));
        m->m_triSphere.push_back(glm::vec4(centre, float(r * (1.0 + 1e-5) + 1e-9)));
        m->m_triGeometry.push_back(g);
    }
    m->m_vertexNormal.assign(m->m_vertices.size(), glm::dvec3(0.0));
    std::vector<uint32_t> edgeFaces(m->m_edgeNormal.size(), 0);
    for (const Tri& t : m->m_tris)
        for (int k = 0; k < 3; ++k)
            ++edgeFaces[t.edge[k]];
    m->m_edgeOpen.assign(m->m_edgeNormal.size(), 0);
    m->m_vertexOpen.assign(m->m_vertices.size(), 0);
    std::vector<std::pair<glm::dvec3, glm::dvec3>> open; // the open edges' ends
    glm::dvec3 boxLo(1e300), boxHi(-1e300);
    for (const Tri& t : m->m_tris)
        for (int k = 0; k < 3; ++k)
            if (edgeFaces[t.edge[k]] == 1) {
                m->m_edgeOpen[t.edge[k]] = 1;
                m->m_vertexOpen[t.v[k]] = m->m_vertexOpen[t.v[(k + 1) % 3]] = 1;
                open.push_back({m->m_vertices[t.v[k]], m->m_vertices[t.v[(k + 1) % 3]]});
                boxLo = glm::min(boxLo, open.back().first);
                boxHi = glm::max(boxHi, open.back().first);
            }
    // Open edges in groups of 16 neighbours (sorted along a Morton curve of
    // their midpoints), each group in a bounding sphere.
    auto morton = [&](const std::pair<glm::dvec3, glm::dvec3>& e) {
        glm::dvec3 f =
            (0.5 * (e.first + e.second) - boxLo) / glm::max(boxHi - boxLo, glm::dvec3(1e-30));
        uint64_t code = 0;
        for (int bit = 9; bit >= 0; --bit)
            for (int axis = 0; axis < 3; ++axis)
                code = code << 1 | ((uint64_t(std::clamp(f[axis], 0.0, 1.0) * 1023.0) >> bit) & 1u);
        return code;
    };
    std::stable_sort(open.begin(), open.end(),
                     [&](const auto& a, const auto& b) { return morton(a) < morton(b); });
    for (size_t i = 0; i < open.size(); ++i) {
        if (i % 16 == 0)
            m->m_openEdges.emplace_back();
        m->m_openEdges.back().edges.push_back(open[i]);
    }
    for (OpenEdges& group : m->m_openEdges) {
        glm::dvec3 lo(1e300), hi(-1e300);
        for (auto [a, b] : group.edges)
            lo = glm::min(lo, glm::min(a, b)), hi = glm::max(hi, glm::max(a, b));
        const glm::dvec3 c = 0.5 * (lo + hi);
        double r = 0.0;
        for (auto [a, b] : group.edges)
            r = std::max({r, glm::length(a - c), glm::length(b - c)});
        group.sphere = glm::dvec4(c, r * (1.0 + 1e-9) + 1e-12);
    }
    for (size_t i = 0; i < m->m_tris.size(); ++i) {
        const Tri& t = m->m_tris[i];
        glm::dvec3 n = m->m_faceNormal[i];
        for (int k = 0; k < 3; ++k) {
            m->m_edgeNormal[t.edge[k]] += n;
            glm::dvec3 p = m->m_vertices[t.v[k]];
            glm::dvec3 e1 = glm::normalize(m->m_vertices[t.v[(k + 1) % 3]] - p);
            glm::dvec3 e2 = glm::normalize(m->m_vertices[t.v[(k + 2) % 3]] - p);
            double angle = std::acos(std::clamp(glm::dot(e1, e2), -1.0, 1.0));
            m->m_vertexNormal[t.v[k]] += angle * n;
        }
    }

    RTCDevice device = rtcNewDevice("threads=1");
    if (!device)
        return makeError("mesh distance: Embree could not start (rtcNewDevice failed)");
    m->m_device = device;
    RTCScene scene = rtcNewScene(device);
    m->m_scene = scene;
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                           RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                           m->m_vertices.size()));
    auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), m->m_tris.size()));
    if (!vb || !ib) {
        rtcReleaseGeometry(geom);
        return makeError("mesh distance: Embree could not allocate the mesh's ", m->m_tris.size(),
                         " triangles");
    }
    for (size_t i = 0; i < m->m_vertices.size(); ++i)
        for (int k = 0; k < 3; ++k)
            vb[3 * i + size_t(k)] = float(m->m_vertices[i][k]);
    for (size_t i = 0; i < m->m_tris.size(); ++i)
        std::memcpy(ib + 3 * i, m->m_tris[i].v, sizeof m->m_tris[i].v);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    return std::shared_ptr<const MeshDistance>(std::move(m));
}

MeshDistance::~MeshDistance() {
    if (m_scene)
        rtcReleaseScene(static_cast<RTCScene>(m_scene));
    if (m_device)
        rtcReleaseDevice(static_cast<RTCDevice>(m_device));
}

SurfacePoint MeshDistance::closest(glm::dvec3 p) const {
    return query(p, std::numeric_limits<float>::infinity());
}

SurfacePoint MeshDistance::closestWithin(glm::dvec3 p, double reach) const {
    // A bounded search sphere prunes most of the BVH.
    SurfacePoint s = query(p, float(reach * (1.0 + 1e-5)));
    return std::isinf(s.distance) ? SurfacePoint{p, glm::dvec3(0, 1, 0), reach} : s;
}

SurfacePoint MeshDistance::closestNear(glm::dvec3 p, double bound) const {
    if (!(bound < 1e30))
        return closest(p);
    SurfacePoint s = query(p, float(bound * (1.0 + 1e-5) + 1e-7));
    return std::isinf(s.distance) ? closest(p) : s; // a bound that was not one
}

bool MeshDistance::openBoundaryWithin(glm::dvec3 p, double r) const {
    for (const OpenEdges& group : m_openEdges) {
        if (glm::length(p - glm::dvec3(group.sphere)) > r + group.sphere.w)
            continue;
        for (auto [a, b] : group.edges) {
            const glm::dvec3 ab = b - a;
            const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
            if (glm::length(p - (a + t * ab)) <= r)
                return true;
        }
    }
    return false;
}

double MeshDistance::openBoundaryDistance(glm::dvec3 p, double atMost) const {
    double best = atMost;
    for (const OpenEdges& group : m_openEdges) {
        if (glm::length(p - glm::dvec3(group.sphere)) - group.sphere.w >= best)
            continue;
        for (auto [a, b] : group.edges) {
            const glm::dvec3 ab = b - a;
            const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
            best = std::min(best, glm::length(p - (a + t * ab)));
        }
    }
    return best;
}

SurfacePoint MeshDistance::query(glm::dvec3 p, float radius) const {
    MeshDistanceQuery q{this, p, double(radius)}; // only closer triangles count
    RTCPointQuery query;
    query.x = float(p.x), query.y = float(p.y), query.z = float(p.z);
    query.radius = radius;
    query.time = 0.0f;
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(static_cast<RTCScene>(m_scene), &query, &context, &MeshDistanceQuery::visit, &q);
    if (!q.found)
        return {p, glm::dvec3(0, 1, 0), std::numeric_limits<double>::infinity()}; // none within
    const Tri& t = m_tris[q.tri];
    glm::dvec3 pseudo = q.feature == 0   ? m_faceNormal[q.tri]
                        : q.feature <= 3 ? m_edgeNormal[t.edge[q.feature - 1]]
                                         : m_vertexNormal[t.v[q.feature - 4]];
    glm::dvec3 d = p - q.point;
    double sign = glm::dot(d, pseudo) < 0.0 ? -1.0 : 1.0;
    // Closest to an open boundary (the neck cut, an eye hole): the point lies
    // beyond where the surface ends, which is outside.
    if ((q.feature >= 1 && q.feature <= 3 && m_edgeOpen[t.edge[q.feature - 1]]) ||
        (q.feature >= 4 && m_vertexOpen[t.v[q.feature - 4]]))
        sign = 1.0;
    glm::dvec3 n = q.best > 1e-12 ? sign * d / q.best : glm::normalize(pseudo);
    return {q.point, n, sign * q.best};
}

} // namespace vkh
