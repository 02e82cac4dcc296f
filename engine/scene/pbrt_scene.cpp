#include "engine/scene/pbrt_scene.h"

#include "engine/scene/strand_export.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <string_view>

namespace vkh {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string stemOf(const std::string& path) {
    const std::string_view p(path);
    return std::string(p.substr(0, p.size() - std::string_view(".pbrt").size()));
}

// A binary little-endian PLY that pbrt-v4's "plymesh" reads: float positions
// and normals, triangles as uchar-counted int lists.
Status writePly(const std::string& path, const std::string& shownPath, const MeshPrimitive& m,
                const glm::dmat4& toFile) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f)
        return makeError(shownPath, ": cannot write");
    const bool normals = m.normals.size() == m.positions.size();
    std::fprintf(f,
                 "ply\nformat binary_little_endian 1.0\ncomment vkhair export: mesh '%s', "
                 "material '%s'\nelement vertex %zu\nproperty float x\nproperty float y\n"
                 "property float z\n",
                 m.mesh.c_str(), m.material.c_str(), m.positions.size());
    if (normals)
        std::fprintf(f, "property float nx\nproperty float ny\nproperty float nz\n");
    std::fprintf(f, "element face %zu\nproperty list uchar int vertex_indices\nend_header\n",
                 m.triangles());
    const glm::dmat3 turn(toFile);
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3 p(toFile * glm::dvec4(glm::dvec3(m.positions[i]), 1.0));
        std::fwrite(&p, sizeof(float), 3, f);
        if (normals) {
            const glm::vec3 n(turn * glm::dvec3(m.normals[i]));
            std::fwrite(&n, sizeof(float), 3, f);
        }
    }
    for (size_t t = 0; t < m.triangles(); ++t) {
        const unsigned char three = 3;
        std::fwrite(&three, 1, 1, f);
        for (int k = 0; k < 3; ++k) {
            const int32_t idx = int32_t(m.indices[3 * t + size_t(k)]);
            std::fwrite(&idx, sizeof idx, 1, f);
        }
    }
    const bool ok = std::ferror(f) == 0;
    if (std::fclose(f) != 0 || !ok)
        return makeError(shownPath, ": write failed");
    return {};
}

} // namespace

std::string pbrtHairPath(const std::string& path) {
    return stemOf(path) + "-hair.pbrt";
}

std::string pbrtMeshPath(const std::string& path, size_t mesh) {
    return stemOf(path) + "-mesh-" + std::to_string(mesh) + ".ply";
}

Status writePbrtScene(const std::string& path, const PreparedScene& scene, const StrandModel& hair,
                      const glm::dmat4& worldToFile, std::vector<AtomicOutput>& outs) {
    if (path.size() <= 5 || path.compare(path.size() - 5, 5, ".pbrt") != 0)
        return makeError(path, ": a pbrt scene's name must end in .pbrt");
    const RenderSettings& s = scene.settings;
    const glm::dmat3 turn(worldToFile);
    auto point = [&](glm::vec3 p) { return glm::dvec3(worldToFile * glm::dvec4(p, 1.0)); };

    outs.emplace_back(pbrtHairPath(path));
    VKH_TRY(writePbrtCurves(outs.back().tempPath(), hair));
    std::vector<std::string> meshNames;
    for (size_t i = 0; i < scene.meshes.size(); ++i) {
        outs.emplace_back(pbrtMeshPath(path, i));
        VKH_TRY(writePly(outs.back().tempPath(), outs.back().finalPath(), scene.meshes[i],
                         worldToFile));
        meshNames.push_back(fs::path(pbrtMeshPath(path, i)).filename().string());
    }

    outs.emplace_back(path);
    FILE* f = std::fopen(outs.back().tempPath().c_str(), "w");
    if (!f)
        return makeError(path, ": cannot write");
    const Camera& c = s.camera;
    const glm::dvec3 eye = point(c.eye), target = point(c.target), up = turn * glm::dvec3(c.up);
    // pbrt's fov spans the shorter image side; vkhair's is vertical.
    double fov = c.fovYDegrees;
    if (s.height > s.width)
        fov = glm::degrees(2.0 * std::atan(std::tan(glm::radians(fov) / 2.0) * s.width / s.height));
    const std::string stem = fs::path(stemOf(path)).filename().string();
    std::fprintf(f,
                 "# vkhair export: a pbrt-v4 scene of what `vkhair render` draws (%ux%u).\n"
                 "# pbrt's camera space is left-handed: the flip keeps the image unmirrored.\n"
                 "Scale -1 1 1\n"
                 "LookAt %.9g %.9g %.9g  %.9g %.9g %.9g  %.9g %.9g %.9g\n"
                 "Camera \"perspective\" \"float fov\" [ %.9g ]\n"
                 "Sampler \"zsobol\" \"integer pixelsamples\" [ 64 ]\n"
                 "# Light bounces many times inside hair.\n"
                 "Integrator \"volpath\" \"integer maxdepth\" [ 32 ]\n"
                 "Film \"rgb\" \"integer xresolution\" [ %u ] \"integer yresolution\" [ %u ]\n"
                 "    \"string filename\" [ \"%s.exr\" ]\n"
                 "WorldBegin\n",
                 s.width, s.height, eye.x, eye.y, eye.z, target.x, target.y, target.z, up.x, up.y,
                 up.z, fov, s.width, s.height, stem.c_str());
    std::fprintf(
        f, "# vkhair's ambient term.\nLightSource \"infinite\" \"rgb L\" [ %.9g %.9g %.9g ]\n",
        s.shading.ambient, s.shading.ambient, s.shading.ambient);
    for (const Light& l : s.lights) {
        if (l.specular != 1.0f)
            std::fprintf(f,
                         "# vkhair scales this light's highlights by %.9g; pbrt's hair has no such "
                         "control, so here they are whole.\n",
                         double(l.specular));
        if (l.point) {
            const glm::dvec3 p = point(l.vector);
            std::fprintf(f,
                         "# A point light: vkhair's does not fall off with distance, pbrt's does.\n"
                         "LightSource \"point\" \"point3 from\" [ %.9g %.9g %.9g ] \"rgb I\" "
                         "[ %.9g %.9g %.9g ]\n",
                         p.x, p.y, p.z, l.color.x, l.color.y, l.color.z);
        } else {
            const glm::dvec3 d = glm::normalize(turn * glm::dvec3(l.vector));
            std::fprintf(f,
                         "# Scale π: vkhair's diffuse term is albedo · colour · cos θ.\n"
                         "LightSource \"distant\" \"point3 from\" [ %.9g %.9g %.9g ] \"point3 to\" "
                         "[ 0 0 0 ] \"rgb L\" [ %.9g %.9g %.9g ] \"float scale\" [ %.9g ]\n",
                         d.x, d.y, d.z, l.color.x, l.color.y, l.color.z, kPi);
        }
    }
    for (size_t i = 0; i < scene.meshes.size(); ++i) {
        const MeshPrimitive& m = scene.meshes[i];
        std::fprintf(f, "AttributeBegin\n");
        if (m.baseColorImage >= 0)
            std::fprintf(f, "  # Its base-colour image is not written: the factor alone.\n");
        std::fprintf(f,
                     "  Material \"diffuse\" \"rgb reflectance\" [ %.9g %.9g %.9g ]\n"
                     "  Shape \"plymesh\" \"string filename\" [ \"%s\" ]\nAttributeEnd\n",
                     m.baseColor.x, m.baseColor.y, m.baseColor.z, meshNames[i].c_str());
    }
    std::fprintf(f, "Include \"%s\"\n", fs::path(pbrtHairPath(path)).filename().string().c_str());
    const bool ok = std::ferror(f) == 0;
    if (std::fclose(f) != 0 || !ok)
        return makeError(path, ": write failed");
    return {};
}

} // namespace vkh
