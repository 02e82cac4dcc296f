#pragma once
// Signed distance to a triangle mesh, exact: the closest point comes from an
// Embree BVH point query (Debian's libembree-dev) and the sign from the
// angle-weighted pseudo-normal of the closest feature — face, edge or vertex
// (Bærentzen & Aanæs 2005). Why not a voxel SDF (OpenVDB meshToLevelSet): its
// sign comes from flood-filling the narrow band, which leaks through open
// boundaries such as the head's neck cut and eye holes, and its accuracy is
// one voxel; the pseudo-normal sign is a local test, right for every point
// whose closest feature lies on a closed part of the surface, and a query is
// a few microseconds. A point whose closest feature is an open boundary edge
// or vertex lies beyond where the surface ends: outside. Vertices are welded by position first, so
// UV seams do not open the surface. Used by cluster growth (hair that lies on the head), the cloth
// drape's collisions, the shadow grid's solid voxels and the fit (axes kept out of the head).
//
//   auto head = MeshDistance::build(worldPrimitives);        // Result<shared_ptr>
//   SurfacePoint s = (*head)->closest({0, 0.9, 0.1});
//   if (s.distance < 0) { /* inside */ }
#include "common/result.h"
#include "engine/geometry/gltf_mesh.h"

#include <cmath>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vkh {

struct SurfacePoint {
    glm::dvec3 point;  // closest point on the surface
    glm::dvec3 normal; // outward unit normal there (the pseudo-normal)
    double distance;   // signed: negative inside
};

// Anything cluster growth can lie on and must stay out of.
// An axis-aligned box holding a surface.
struct Bounds {
    glm::dvec3 lo, hi;
};

class Obstacle {
  public:
    virtual ~Obstacle() = default;
    // A box holding the whole surface, if the obstacle has one: what falls
    // past it can no longer touch (the drape stops there).
    virtual std::optional<Bounds> bounds() const { return std::nullopt; }
    virtual SurfacePoint closest(glm::dvec3 p) const = 0;
    // The same, looking only within `reach` of p: a point farther than that
    // from the surface (outside or inside) reports distance = reach and its
    // own position. Cheaper where only nearness matters.
    virtual SurfacePoint closestWithin(glm::dvec3 p, double reach) const {
        SurfacePoint s = closest(p);
        return std::fabs(s.distance) <= reach ? s : SurfacePoint{p, s.normal, reach};
    }
    // The same answer as closest(p), given `bound` ≥ p's distance to the
    // surface (e.g. a neighbour's distance plus the way from it: distance is
    // 1-Lipschitz), which lets a search start small.
    virtual SurfacePoint closestNear(glm::dvec3 p, double bound) const {
        (void)bound;
        return closest(p);
    }
    // Whether an open boundary of the surface (where it ends: a neck cut, an
    // eye hole) may lie within r of p. Away from one, the sign of the
    // distance changes only where a path crosses the surface.
    virtual bool openBoundaryWithin(glm::dvec3 p, double r) const {
        (void)p, (void)r;
        return true;
    }
    // The distance from p to the nearest open boundary, or `atMost` where
    // none is nearer (a lower bound that a cached point can carry: like the
    // surface distance it is 1-Lipschitz). 0: may be anywhere.
    virtual double openBoundaryDistance(glm::dvec3 p, double atMost) const {
        (void)p, (void)atMost;
        return 0.0;
    }
};

class SphereObstacle final : public Obstacle {
  public:
    SphereObstacle(glm::dvec3 centre, double radius) : m_centre(centre), m_radius(radius) {}
    SurfacePoint closest(glm::dvec3 p) const override;
    std::optional<Bounds> bounds() const override {
        return Bounds{m_centre - glm::dvec3(m_radius), m_centre + glm::dvec3(m_radius)};
    }
    bool openBoundaryWithin(glm::dvec3, double) const override { return false; }
    double openBoundaryDistance(glm::dvec3, double atMost) const override { return atMost; }

  private:
    glm::dvec3 m_centre;
    double m_radius;
};

class MeshDistance final : public Obstacle {
  public:
    // Every primitive's triangles, in the space queries are made in. An empty
    // mesh is an error.
    static Result<std::shared_ptr<const MeshDistance>>
    build(const std::vector<MeshPrimitive>& primitives);
    ~MeshDistance() override;
    MeshDistance(const MeshDistance&) = delete;
    MeshDistance& operator=(const MeshDistance&) = delete;

    SurfacePoint closest(glm::dvec3 p) const override;
    SurfacePoint closestWithin(glm::dvec3 p, double reach) const override;
    SurfacePoint closestNear(glm::dvec3 p, double bound) const override;
    bool openBoundaryWithin(glm::dvec3 p, double r) const override;
    double openBoundaryDistance(glm::dvec3 p, double atMost) const override;
    std::optional<Bounds> bounds() const override { return m_bounds; }
    size_t triangleCount() const { return m_tris.size(); }

    // Closest point on triangle (a, b, c) to p; `feature` says which part is
    // closest: 0 the face, 1–3 edge ab, bc, ca, 4–6 vertex a, b, c. Exposed for
    // tests (brute force over all triangles).
    static glm::dvec3 closestOnTriangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c,
                                        int& feature);

  private:
    MeshDistance() = default;
    SurfacePoint query(glm::dvec3 p, float radius) const;
    struct Tri {
        uint32_t v[3];
        uint32_t edge[3]; // ab, bc, ca into m_edgeNormal
    };
    friend struct MeshDistanceQuery;
    std::vector<glm::dvec3> m_vertices;
    Bounds m_bounds{};
    std::vector<glm::dvec3> m_vertexNormal; // angle-weighted
    std::vector<glm::dvec3> m_edgeNormal;   // sum of the adjacent faces' unit normals
    std::vector<glm::dvec3> m_faceNormal;
    std::vector<uint8_t> m_edgeOpen, m_vertexOpen; // on a boundary (one face)
    std::vector<Tri> m_tris;
    struct TriGeometry { // each triangle's corners, side by side
        glm::dvec3 a, b, c;
    };
    std::vector<TriGeometry> m_triGeometry;
    std::vector<glm::vec4> m_triSphere; // centre, radius: a sphere holding each triangle
    struct OpenEdges {                  // up to 16 consecutive open edges and a sphere holding them
        glm::dvec4 sphere;
        std::vector<std::pair<glm::dvec3, glm::dvec3>> edges;
    };
    std::vector<OpenEdges> m_openEdges;
    std::vector<float> m_embreeVertices; // x, y, z, pad (Embree reads 16 bytes)
    void* m_device = nullptr;            // RTCDevice
    void* m_scene = nullptr;             // RTCScene
};

} // namespace vkh
