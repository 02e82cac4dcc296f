#include "interchange/vdb_export.h"

#include "common/atomic_file.h"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

namespace vkh {

namespace {

openvdb::math::Transform::Ptr transformFor(const glm::dmat4& m) {
    // glm is column-major with column vectors; openvdb's Mat4d is row-major
    // with row vectors (p' = p · M): the same numbers, transposed access.
    openvdb::math::Mat4d mat;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            mat(r, c) = m[r][c];
    return openvdb::math::Transform::createLinearTransform(mat);
}

Status writeGrids(const std::string& path, openvdb::GridPtrVec grids) {
    AtomicOutput out(path);
    try {
        openvdb::io::File file(out.tempPath());
        file.write(grids);
        file.close();
    } catch (const std::exception& e) {
        return makeError(path, ": cannot write the OpenVDB file: ", e.what());
    }
    return out.commit();
}

} // namespace

Status writeTextureVdb(const std::string& path, const texelgen::FuzzyTexture& t,
                       const glm::dmat4& cubeToWorld) {
    openvdb::initialize();
    // Index (i, j, k) → cube ((i + ½)/nx, …) → world.
    glm::dmat4 indexToCube(1.0);
    indexToCube[0][0] = 1.0 / t.nx;
    indexToCube[1][1] = 1.0 / t.ny;
    indexToCube[2][2] = 1.0 / t.nz;
    indexToCube[3] = glm::dvec4(0.5 / t.nx, 0.5 / t.ny, 0.5 / t.nz, 1.0);
    auto xform = transformFor(cubeToWorld * indexToCube);
    auto density = openvdb::FloatGrid::create(0.0f);
    auto tangent = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    density->setName("density");
    tangent->setName("tangent");
    density->setTransform(xform);
    tangent->setTransform(xform->copy());
    density->setGridClass(openvdb::GRID_FOG_VOLUME);
    tangent->setVectorType(openvdb::VEC_INVARIANT);
    auto da = density->getAccessor();
    auto ta = tangent->getAccessor();
    for (uint32_t z = 0; z < t.nz; ++z)
        for (uint32_t y = 0; y < t.ny; ++y)
            for (uint32_t x = 0; x < t.nx; ++x) {
                const size_t i = t.index(x, y, z);
                const float d = texelgen::halfToFloat(t.density[i]);
                if (!(d > 0.0f))
                    continue;
                const openvdb::Coord c{int(x), int(y), int(z)};
                da.setValue(c, d);
                const auto& g = t.tangent[i];
                const openvdb::Vec3s v{float(g[0]) / 127.0f, float(g[1]) / 127.0f,
                                       float(g[2]) / 127.0f};
                if (v.length() > 1e-6f)
                    ta.setValue(c, v.unitSafe());
            }
    density->insertMeta("vkhair_provenance", openvdb::StringMetadata(t.provenance));
    return writeGrids(path, {density, tangent});
}

Status writeDensityVdb(const std::string& path, const std::vector<float>& values, uint32_t nx,
                       uint32_t ny, uint32_t nz, glm::dvec3 origin, double voxel,
                       const glm::dmat4& worldToFile) {
    openvdb::initialize();
    glm::dmat4 indexToWorld(voxel);
    indexToWorld[3] = glm::dvec4(origin + 0.5 * voxel, 1.0);
    auto density = openvdb::FloatGrid::create(0.0f);
    density->setName("density");
    density->setTransform(transformFor(worldToFile * indexToWorld));
    density->setGridClass(openvdb::GRID_FOG_VOLUME);
    auto da = density->getAccessor();
    for (uint32_t z = 0; z < nz; ++z)
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t x = 0; x < nx; ++x) {
                const float v = values[x + size_t(nx) * (y + size_t(ny) * z)];
                if (v > 0.0f)
                    da.setValue(openvdb::Coord{int(x), int(y), int(z)}, v);
            }
    return writeGrids(path, {density});
}

Result<std::vector<VdbVoxel>> readVdbVoxels(const std::string& path) {
    openvdb::initialize();
    try {
        openvdb::io::File file(path);
        file.open();
        auto base = file.readGrid("density");
        auto density = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
        if (!density)
            return makeError(path, ": 'density' is not a float grid");
        openvdb::Vec3SGrid::Ptr tangent;
        if (file.hasGrid("tangent"))
            tangent = openvdb::gridPtrCast<openvdb::Vec3SGrid>(file.readGrid("tangent"));
        file.close();
        std::vector<VdbVoxel> out;
        for (auto it = density->cbeginValueOn(); it; ++it) {
            VdbVoxel v;
            const openvdb::Coord c = it.getCoord();
            v.index = {c.x(), c.y(), c.z()};
            const openvdb::Vec3d w = density->indexToWorld(c);
            v.world = {w.x(), w.y(), w.z()};
            v.density = *it;
            if (tangent) {
                const openvdb::Vec3s t = tangent->tree().getValue(c);
                v.tangent = {t.x(), t.y(), t.z()};
            }
            out.push_back(v);
        }
        return out;
    } catch (const std::exception& e) {
        return makeError(path, ": cannot read the OpenVDB file: ", e.what());
    }
}

} // namespace vkh
