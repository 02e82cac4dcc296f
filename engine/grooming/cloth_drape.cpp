#include "engine/grooming/cloth_drape.h"

#include "common/budget.h"
#include "common/progress.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <optional>

namespace vkh {

namespace {

struct Constraint {
    uint32_t a, b;
    double rest, stiffness;
};

std::vector<Constraint> gridConstraints(const DrapeSettings& s, const std::vector<glm::dvec3>& x) {
    std::vector<Constraint> out;
    auto at = [&](uint32_t i, uint32_t j) { return j * s.nx + i; };
    auto add = [&](uint32_t a, uint32_t b, double k) {
        out.push_back({a, b, glm::length(x[a] - x[b]), k});
    };
    // Structural springs hold the grid's size; shear keeps cells square; soft
    // bend springs let it wrap a head instead of folding sharply.
    for (uint32_t j = 0; j < s.nz; ++j)
        for (uint32_t i = 0; i < s.nx; ++i) {
            if (i + 1 < s.nx)
                add(at(i, j), at(i + 1, j), 1.0);
            if (j + 1 < s.nz)
                add(at(i, j), at(i, j + 1), 1.0);
            if (i + 1 < s.nx && j + 1 < s.nz) {
                add(at(i, j), at(i + 1, j + 1), 0.7);
                add(at(i + 1, j), at(i, j + 1), 0.7);
            }
            if (i + 2 < s.nx)
                add(at(i, j), at(i + 2, j), 0.15);
            if (j + 2 < s.nz)
                add(at(i, j), at(i, j + 2), 0.15);
        }
    return out;
}

} // namespace

Status validateDrape(const DrapeSettings& s, const std::string& where) {
    auto finite3 = [](glm::dvec3 v) {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    if (s.nx < 2 || s.nz < 2 || s.nx > 256 || s.nz > 256)
        return makeError(where, ": grid must be 2 … 256 particles a side, got ", s.nx, " x ", s.nz);
    if (!finite3(s.centre))
        return makeError(where, ": centre must be finite");
    if (!(s.size.x > 0.0 && s.size.y > 0.0 && std::isfinite(s.size.x) && std::isfinite(s.size.y)))
        return makeError(where, ": size must be positive, got ", s.size.x, " x ", s.size.y);
    if (s.maxSteps < 1 || s.maxSteps > 1'000'000)
        return makeError(where, ": steps must be in [1, 1000000], got ", s.maxSteps);
    if (!(s.timeStep > 0.0 && s.timeStep <= 0.1))
        return makeError(where, ": time step must be in (0, 0.1] s, got ", s.timeStep);
    if (!(s.friction >= 0.0 && s.friction <= 1.0))
        return makeError(where, ": friction must be in [0, 1], got ", s.friction);
    if (!(s.damping >= 0.0 && s.damping * s.timeStep < 1.0))
        return makeError(where, ": damping must be ≥ 0 and below 1 / time step, got ", s.damping);
    if (!(s.thickness >= 0.0 && s.thickness < 1.0))
        return makeError(where, ": thickness must be in [0, 1), got ", s.thickness);
    if (!(s.gravity > 0.0 && s.gravity < 1e3))
        return makeError(where, ": gravity must be in (0, 1000), got ", s.gravity);
    if (!(s.snap >= 0.0 && s.snap <= 4.0))
        return makeError(where, ": snap must be in [0, 4] grid spacings, got ", s.snap);
    if (s.iterations < 1 || s.iterations > 64)
        return makeError(where, ": iterations must be in [1, 64], got ", s.iterations);
    // Each step projects every constraint `iterations` times (about four a
    // particle); the product is the run's cost if it never settles.
    return checkBudget(where, "the drape (grid × steps × iterations)",
                       {s.nx, s.nz, s.maxSteps, s.iterations}, kDrapeWorkLimit,
                       "particle projections",
                       "lower 'steps' or 'grid' (a 64 × 64 grid settles within 4000 steps)");
}

Result<DrapeGrid> drapeCloth(const DrapeSettings& s, const Obstacle& obstacle, bool progress) {
    VKH_TRY(validateDrape(s, "drape"));
    // A grid that can never touch would fall through every step it is
    // allowed: refuse one dropped beside or below the obstacle at once, and
    // stop one that has fallen past it.
    const std::optional<Bounds> box = obstacle.bounds();
    if (box) {
        const glm::dvec3 lo = box->lo - s.thickness, hi = box->hi + s.thickness;
        const glm::dvec2 half = 0.5 * s.size;
        if (s.centre.x + half.x < lo.x || s.centre.x - half.x > hi.x ||
            s.centre.z + half.y < lo.z || s.centre.z - half.y > hi.z)
            return makeError("the grid (x ", s.centre.x - half.x, " … ", s.centre.x + half.x,
                             ", z ", s.centre.z - half.y, " … ", s.centre.z + half.y,
                             ") is dropped beside the mesh (x ", box->lo.x, " … ", box->hi.x,
                             ", z ", box->lo.z, " … ", box->hi.z,
                             ") and would never touch it: move 'centre' over it");
        if (s.centre.y < lo.y)
            return makeError("the grid is dropped at y = ", s.centre.y,
                             ", below the mesh (its lowest point is at y = ", box->lo.y,
                             "), and would never touch it: raise 'centre' above the mesh");
    }
    DrapeGrid g;
    g.nx = s.nx, g.nz = s.nz;
    const size_t n = size_t(s.nx) * s.nz;
    g.positions.resize(n);
    g.touching.assign(n, 0);
    g.normals.assign(n, glm::dvec3(0.0));
    for (uint32_t j = 0; j < s.nz; ++j)
        for (uint32_t i = 0; i < s.nx; ++i)
            g.positions[g.index(i, j)] =
                s.centre + glm::dvec3(s.size.x * (double(i) / (s.nx - 1) - 0.5), 0.0,
                                      s.size.y * (double(j) / (s.nz - 1) - 0.5));
    g.restLength = std::min(s.size.x / (s.nx - 1), s.size.y / (s.nz - 1));
    const std::vector<Constraint> constraints = gridConstraints(s, g.positions);
    std::vector<glm::dvec3> v(n, glm::dvec3(0.0)), pred(n);
    std::vector<double> invMass(n, 1.0);
    const double dt = s.timeStep;
    const glm::dvec3 gravity(0.0, -s.gravity, 0.0);
    bool touched = false;
    // Over the step limit: a drape that settles early ends the line there.
    Progress shown("vkhair: draping", uint64_t(s.maxSteps), progress);
    for (g.steps = 0; g.steps < s.maxSteps; shown.advance()) {
        for (size_t p = 0; p < n; ++p) {
            if (invMass[p] > 0.0)
                v[p] = v[p] * (1.0 - s.damping * dt) + gravity * dt;
            pred[p] = g.positions[p] + v[p] * dt;
        }
        for (uint32_t it = 0; it < s.iterations; ++it)
            for (const Constraint& c : constraints) {
                const double w = invMass[c.a] + invMass[c.b];
                if (w == 0.0)
                    continue;
                glm::dvec3 d = pred[c.b] - pred[c.a];
                const double len = glm::length(d);
                if (len < 1e-12)
                    continue;
                const glm::dvec3 corr = (len - c.rest) / (len * w) * c.stiffness * d;
                pred[c.a] += invMass[c.a] * corr;
                pred[c.b] -= invMass[c.b] * corr;
            }
        // Contacts last, so every step ends with nothing inside the obstacle.
        double energy = 0.0;
        size_t free = 0;
        for (size_t p = 0; p < n; ++p) {
            if (invMass[p] == 0.0) {
                v[p] = glm::dvec3(0.0);
                continue;
            }
            const double reach = s.thickness + glm::length(pred[p] - g.positions[p]) + 1e-3;
            const SurfacePoint sp = obstacle.closestWithin(pred[p], reach);
            glm::dvec3 vel = (pred[p] - g.positions[p]) / dt;
            if (sp.distance < s.thickness) {
                // Outside, along the true gradient (from the closest point),
                // so the particle ends exactly `thickness` off; inside, along
                // the feature's pseudo-normal.
                const glm::dvec3 off = pred[p] - sp.point;
                const double len = glm::length(off);
                pred[p] = sp.point +
                          (sp.distance > 1e-9 && len > 1e-12 ? off / len : sp.normal) * s.thickness;
                g.touching[p] = 1;
                g.normals[p] = sp.normal;
                touched = true;
                if (s.friction >= 1.0) {
                    invMass[p] = 0.0; // sticks where it touched
                    vel = glm::dvec3(0.0);
                } else {
                    const glm::dvec3 vn = glm::dot(vel, sp.normal) * sp.normal;
                    vel = (vel - vn) * (1.0 - s.friction) +
                          glm::max(0.0, glm::dot(vel, sp.normal)) * sp.normal;
                }
            } else if (s.friction < 1.0) {
                g.touching[p] = 0;
            }
            v[p] = vel;
            g.positions[p] = pred[p];
            energy += 0.5 * glm::dot(vel, vel);
            ++free;
        }
        ++g.steps;
        if (box && !touched) {
            double top = -std::numeric_limits<double>::infinity();
            for (const glm::dvec3& p : g.positions)
                top = std::max(top, p.y);
            if (top < box->lo.y - s.thickness)
                return makeError("the grid fell past the mesh without touching it (", g.steps,
                                 " steps): move 'centre' over it");
        }
        const double mean = free ? energy / double(free) : 0.0;
        g.energy.push_back(mean);
        if (touched && mean < s.restEnergy) {
            g.settled = true;
            break;
        }
    }
    const double snap = s.snap * g.restLength;
    for (size_t p = 0; p < n; ++p) {
        if (g.touching[p])
            continue;
        const SurfacePoint sp = obstacle.closestWithin(g.positions[p], snap + s.thickness);
        if (std::fabs(sp.distance) < snap + s.thickness && sp.distance > -snap) {
            g.positions[p] = sp.point + sp.normal * s.thickness;
            g.touching[p] = 1;
            g.normals[p] = sp.normal;
        }
    }
    return g;
}

} // namespace vkh
