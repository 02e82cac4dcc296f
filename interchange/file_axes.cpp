#include "interchange/file_axes.h"

namespace vkh {

std::optional<UpAxis> parseUpAxis(const std::string& name) {
    if (name == "y")
        return UpAxis::kY;
    if (name == "z")
        return UpAxis::kZ;
    return std::nullopt;
}

glm::dmat4 worldToFileAxes(UpAxis up) {
    glm::dmat4 m(1.0);
    if (up == UpAxis::kZ) { // columns: where x, y and z go
        m[1] = glm::dvec4(0.0, 0.0, 1.0, 0.0);
        m[2] = glm::dvec4(0.0, -1.0, 0.0, 0.0);
    }
    return m;
}

void transformPoints(StrandModel& model, const glm::dmat4& m) {
    for (glm::vec3& p : model.points)
        p = glm::vec3(m * glm::dvec4(glm::dvec3(p), 1.0));
}

} // namespace vkh
