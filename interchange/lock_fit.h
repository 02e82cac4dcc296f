#pragma once
// A lock of real strands fitted into the fuzzy texture's unit cube, so that a
// captured curl becomes a fuzzy texture (fzt-bake --strands-from).
//
// The lock is a subset of the model's strands (all of them, a range, or those
// whose root lies within a radius of a point). Its axis runs from the mean
// root to the mean tip; the strands are turned so that the axis is +z, their
// roots start at z = 0 and their furthest point reaches z = 1, and the cross
// section is scaled by one factor for x and y (a round curl stays round) to
// fill [margin, 1 − margin]. Strands of one point are skipped.
//
//   LockSelection sel; sel.near = glm::vec3(0, 1.6, 0.1); sel.radius = 0.01;
//   auto lock = fitLock(model, sel, 0.5, 0.25);   // Result<vector<Strand>>
#include "common/result.h"
#include "interchange/strand_files.h"
#include "texelgen/strand_growth.h"

#include <optional>

namespace vkh {

struct LockSelection {
    size_t first = 0;              // a range of strands: [first, first + count)
    size_t count = SIZE_MAX;       //   (SIZE_MAX: to the end)
    std::optional<glm::vec3> near; // and/or roots within `radius` of this point
    float radius = 0.0f;
    double margin = 0.05; // left free at the cube's sides
};

struct LockFit {
    std::vector<texelgen::Strand> strands; // in the unit cube
    glm::vec3 axis{0.0f};                  // the lock's axis in the model's space
    double length = 0.0;                   // model units that became the cube's height
    size_t chosen = 0;                     // strands taken from the model
};

Result<LockFit> fitLock(const StrandModel& model, const LockSelection& selection, double tension,
                        double opacity);

} // namespace vkh
