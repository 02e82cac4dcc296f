#include "interchange/lock_fit.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace vkh {

Result<LockFit> fitLock(const StrandModel& model, const LockSelection& sel, double tension,
                        double opacity) {
    const std::vector<size_t> first = model.firstPoints();
    const size_t end =
        sel.count == SIZE_MAX ? model.strands() : std::min(model.strands(), sel.first + sel.count);
    if (sel.first >= model.strands() && model.strands() > 0)
        return makeError("the lock starts at strand ", sel.first, "; the model has ",
                         model.strands());
    std::vector<size_t> chosen;
    for (size_t i = sel.first; i < end; ++i) {
        if (model.counts[i] < 2)
            continue;
        if (sel.near && glm::distance(model.points[first[i]], *sel.near) > sel.radius)
            continue;
        chosen.push_back(i);
    }
    if (chosen.empty())
        return makeError("no strand of two points or more is in the chosen lock (", model.strands(),
                         " strands in the model",
                         sel.near ? ", none with its root within the radius of the point" : "",
                         ")");
    // The axis: mean root to mean tip, in double.
    glm::dvec3 root(0.0), tip(0.0);
    for (size_t i : chosen) {
        root += glm::dvec3(model.points[first[i]]);
        tip += glm::dvec3(model.points[first[i] + model.counts[i] - 1]);
    }
    root /= double(chosen.size());
    tip /= double(chosen.size());
    glm::dvec3 axis = tip - root;
    if (glm::length(axis) < 1e-12)
        axis = glm::dvec3(0, 0, 1); // a lock that comes back to its root: keep the model's z
    axis = glm::normalize(axis);
    // x from y × axis: a lock already along +z keeps its x and y.
    const glm::dvec3 helper = std::fabs(axis.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    const glm::dvec3 ex = glm::normalize(glm::cross(helper, axis)), ey = glm::cross(axis, ex);
    auto local = [&](glm::vec3 p) {
        const glm::dvec3 d = glm::dvec3(p) - root;
        return glm::dvec3(glm::dot(d, ex), glm::dot(d, ey), glm::dot(d, axis));
    };
    glm::dvec3 lo(1e300), hi(-1e300);
    double rootZ = 1e300;
    for (size_t i : chosen) {
        rootZ = std::min(rootZ, local(model.points[first[i]]).z);
        for (uint32_t k = 0; k < model.counts[i]; ++k) {
            const glm::dvec3 q = local(model.points[first[i] + k]);
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
    }
    const double z0 = std::min(rootZ, lo.z), height = hi.z - z0;
    const double across = std::max(hi.x - lo.x, hi.y - lo.y);
    if (height < 1e-12)
        return makeError("the chosen lock has no length along its axis");
    const double inner = 1.0 - 2.0 * sel.margin;
    const double s = across > 1e-12 ? inner / across : 1.0;
    const glm::dvec2 mid(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
    LockFit fit;
    fit.axis = glm::vec3(axis);
    fit.length = height;
    fit.chosen = chosen.size();
    for (size_t i : chosen) {
        texelgen::Strand out;
        out.tension = tension;
        out.opacity = opacity;
        for (uint32_t k = 0; k < model.counts[i]; ++k) {
            const glm::dvec3 q = local(model.points[first[i] + k]);
            out.points.push_back(
                {0.5 + (q.x - mid.x) * s, 0.5 + (q.y - mid.y) * s, (q.z - z0) / height});
        }
        fit.strands.push_back(std::move(out));
    }
    return fit;
}

} // namespace vkh
