#pragma once
// Short hair by cloth drape (thesis ch. 4): a rectangular mass-spring grid is
// dropped over an obstacle (the head, through the same signed distance that
// cluster growth uses) and left to settle; with friction at its maximum the
// particles stick where they first touch, so the grid wraps the head and
// its steady state is a parametrization of the part it covers, with no
// texture coordinates needed. No Vulkan.
//
// Integration: position-based dynamics (Müller et al. 2007), not explicit
// springs: distance constraints (structural, shear, bend) are projected a
// few times a step, which is unconditionally stable at any stiffness and
// time step, where an explicit mass-spring grid stiff enough not to stretch
// over a head needs steps small enough to make a 64×64 drape take minutes.
// Constraints are projected in a fixed order, so a drape is reproducible
// to the bit.
//
//   DrapeSettings d;  d.centre = {0, 0.95, 0};  d.size = {0.3, 0.3};
//   auto grid = drapeCloth(d, *headDistance);          // Result<DrapeGrid>
//   if (grid->touching[grid->index(i, j)]) { ... }
#include "common/result.h"
#include "engine/geometry/mesh_distance.h"

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace vkh {

struct DrapeSettings {
    glm::dvec3 centre{0.0, 1.0, 0.0}; // the flat grid's centre when dropped (world)
    glm::dvec2 size{0.3, 0.3};        // its extent along world x and z
    uint32_t nx = 64, nz = 64;        // particles along x and z (2 … 256 each)
    uint32_t maxSteps = 4000;         // step limit
    double timeStep = 1.0 / 240.0;    // seconds
    double gravity = 9.81;            // m/s², along −y
    // Friction at a contact, 0 … 1: the fraction of the tangential velocity
    // a touching particle loses each step; 1 (the thesis's maximum) makes it
    // stick where it first touched.
    double friction = 1.0;
    // Velocity lost per second (the thesis minimises it; a little lets the
    // parts hanging free come to rest).
    double damping = 1.0;
    double thickness = 0.001; // particles rest this far off the surface
    // Steady state: the mean kinetic energy per unit mass of the free
    // particles below this (m²/s²), after the grid has touched.
    double restEnergy = 1e-5;
    uint32_t iterations = 10; // constraint projections a step
    // Once settled, particles this close to the surface (as a fraction of the
    // grid spacing) are laid onto it and count as touching: a flat sheet
    // cannot wrap a head without folds, whose particles end a little off it.
    double snap = 0.75;
};

struct DrapeGrid {
    uint32_t nx = 0, nz = 0;
    std::vector<glm::dvec3> positions; // row-major: index(i, j) = j·nx + i
    std::vector<uint8_t> touching;     // 1: resting on the obstacle
    std::vector<glm::dvec3> normals;   // the obstacle's normal under touching particles
    uint32_t steps = 0;                // steps taken
    bool settled = false;              // reached restEnergy (else the step limit)
    std::vector<double> energy;        // mean kinetic energy per unit mass after each step
    double restLength = 0.0;           // the shorter grid spacing (world)
    size_t index(uint32_t i, uint32_t j) const { return size_t(j) * nx + i; }
};

// The most particle projections (nx · nz · steps · iterations) one drape may
// ask for: about three minutes on a 2-core machine if it never settles
// (a 256 × 256 grid over 4000 steps, 2.6e9, took 120 s). A 64 × 64 drape
// asks for 1.6e8.
constexpr uint64_t kDrapeWorkLimit = uint64_t(1) << 32;

// Checks the settings (an Error names the field, `where` first), the work
// within kDrapeWorkLimit among them.
Status validateDrape(const DrapeSettings& s, const std::string& where);
// progress: a progress line on stderr (over the step limit) when it takes
// more than a second. Where the obstacle has bounds, a grid dropped beside
// or below them, or one that falls past them without touching, is an Error
// (it could only fall until the step limit).
Result<DrapeGrid> drapeCloth(const DrapeSettings& s, const Obstacle& obstacle,
                             bool progress = false);

} // namespace vkh
