#include "engine/scene/gltf_mesh.h"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>
#include <tiny_gltf.h>

namespace vkh {
namespace {

// Reads accessor element i as `n` floats (or integer indices), honouring the
// buffer view's stride; false if the accessor is out of its buffer.
bool readFloats(const tinygltf::Model& m, const tinygltf::Accessor& a, int n,
                std::vector<float>& out) {
    if (a.bufferView < 0 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        return false;
    const auto& view = m.bufferViews[size_t(a.bufferView)];
    const auto& buf = m.buffers[size_t(view.buffer)];
    size_t stride = view.byteStride ? view.byteStride : size_t(n) * 4;
    size_t base = view.byteOffset + a.byteOffset;
    if (a.count > 0 && base + stride * (a.count - 1) + size_t(n) * 4 > buf.data.size())
        return false;
    out.resize(a.count * size_t(n));
    for (size_t i = 0; i < a.count; ++i)
        std::memcpy(&out[i * size_t(n)], buf.data.data() + base + stride * i, size_t(n) * 4);
    return true;
}

bool readIndices(const tinygltf::Model& m, const tinygltf::Accessor& a,
                 std::vector<uint32_t>& out) {
    if (a.bufferView < 0)
        return false;
    const auto& view = m.bufferViews[size_t(a.bufferView)];
    const auto& buf = m.buffers[size_t(view.buffer)];
    size_t size = a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT     ? 4
                  : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                  : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE  ? 1
                                                                              : 0;
    if (!size)
        return false;
    size_t stride = view.byteStride ? view.byteStride : size;
    size_t base = view.byteOffset + a.byteOffset;
    if (a.count > 0 && base + stride * (a.count - 1) + size > buf.data.size())
        return false;
    out.resize(a.count);
    for (size_t i = 0; i < a.count; ++i) {
        const uint8_t* p = buf.data.data() + base + stride * i;
        out[i] = size == 4   ? uint32_t(p[0] | p[1] << 8 | p[2] << 16 | uint32_t(p[3]) << 24)
                 : size == 2 ? uint32_t(p[0] | p[1] << 8)
                             : p[0];
    }
    return true;
}

glm::mat4 nodeMatrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        glm::mat4 m;
        for (int i = 0; i < 16; ++i)
            glm::value_ptr(m)[i] = float(n.matrix[size_t(i)]);
        return m;
    }
    glm::mat4 m(1.0f);
    if (n.translation.size() == 3)
        m = glm::translate(m, glm::vec3(float(n.translation[0]), float(n.translation[1]),
                                        float(n.translation[2])));
    if (n.rotation.size() == 4)
        m *= glm::mat4_cast(glm::quat(float(n.rotation[3]), float(n.rotation[0]),
                                      float(n.rotation[1]), float(n.rotation[2])));
    if (n.scale.size() == 3)
        m = glm::scale(m, glm::vec3(float(n.scale[0]), float(n.scale[1]), float(n.scale[2])));
    return m;
}

} // namespace

const MeshPrimitive* LoadedMesh::find(const std::string& name) const {
    for (const auto& p : primitives)
        if (p.material == name)
            return &p;
    for (const auto& p : primitives)
        if (p.mesh == name)
            return &p;
    return nullptr;
}

glm::vec3 LoadedMesh::boundsMin() const {
    glm::vec3 lo(1e30f);
    for (const auto& p : primitives)
        for (const auto& v : p.positions)
            lo = glm::min(lo, v);
    return lo;
}

glm::vec3 LoadedMesh::boundsMax() const {
    glm::vec3 hi(-1e30f);
    for (const auto& p : primitives)
        for (const auto& v : p.positions)
            hi = glm::max(hi, v);
    return hi;
}

Result<LoadedMesh> loadGltf(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        return makeError(path, ": no such file");
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    std::string ext = std::filesystem::path(path).extension().string();
    bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                            : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    if (!ok)
        return makeError(path, ": not a readable glTF 2.0 file: ", err.empty() ? warn : err);
    LoadedMesh out;
    out.file = path;
    std::string failure;
    std::function<void(int, glm::mat4)> visit = [&](int nodeIndex, glm::mat4 parent) {
        if (!failure.empty() || nodeIndex < 0 || size_t(nodeIndex) >= model.nodes.size())
            return;
        const tinygltf::Node& node = model.nodes[size_t(nodeIndex)];
        glm::mat4 xf = parent * nodeMatrix(node);
        if (node.mesh >= 0 && size_t(node.mesh) < model.meshes.size()) {
            const tinygltf::Mesh& mesh = model.meshes[size_t(node.mesh)];
            glm::mat3 nxf = glm::inverseTranspose(glm::mat3(xf));
            for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
                const tinygltf::Primitive& prim = mesh.primitives[pi];
                std::string where = "mesh '" + mesh.name + "' primitive " + std::to_string(pi);
                if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
                    failure = where + ": only triangle primitives are supported";
                    return;
                }
                auto pos = prim.attributes.find("POSITION");
                if (pos == prim.attributes.end()) {
                    failure = where + ": has no POSITION attribute";
                    return;
                }
                MeshPrimitive mp;
                mp.mesh = mesh.name;
                std::vector<float> f;
                if (!readFloats(model, model.accessors[size_t(pos->second)], 3, f)) {
                    failure = where + ": POSITION is not float VEC3 inside its buffer";
                    return;
                }
                for (size_t i = 0; i + 2 < f.size(); i += 3)
                    mp.positions.push_back(
                        glm::vec3(xf * glm::vec4(f[i], f[i + 1], f[i + 2], 1.0f)));
                if (prim.indices >= 0) {
                    if (!readIndices(model, model.accessors[size_t(prim.indices)], mp.indices)) {
                        failure = where + ": unreadable indices";
                        return;
                    }
                } else {
                    for (uint32_t i = 0; i < mp.positions.size(); ++i)
                        mp.indices.push_back(i);
                }
                for (uint32_t idx : mp.indices)
                    if (idx >= mp.positions.size()) {
                        failure = where + ": index " + std::to_string(idx) + " out of range";
                        return;
                    }
                auto nrm = prim.attributes.find("NORMAL");
                if (nrm != prim.attributes.end() &&
                    readFloats(model, model.accessors[size_t(nrm->second)], 3, f) &&
                    f.size() == mp.positions.size() * 3) {
                    for (size_t i = 0; i + 2 < f.size(); i += 3)
                        mp.normals.push_back(
                            glm::normalize(nxf * glm::vec3(f[i], f[i + 1], f[i + 2])));
                } else {
                    // No normals: face normals accumulated on the vertices.
                    mp.normals.assign(mp.positions.size(), glm::vec3(0.0f));
                    for (size_t t = 0; t + 2 < mp.indices.size(); t += 3) {
                        glm::vec3 a = mp.positions[mp.indices[t]],
                                  b = mp.positions[mp.indices[t + 1]],
                                  c = mp.positions[mp.indices[t + 2]];
                        glm::vec3 n = glm::cross(b - a, c - a);
                        for (int k = 0; k < 3; ++k)
                            mp.normals[mp.indices[t + size_t(k)]] += n;
                    }
                    for (auto& n : mp.normals)
                        n = glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0, 1, 0);
                }
                if (prim.material >= 0 && size_t(prim.material) < model.materials.size()) {
                    const auto& mat = model.materials[size_t(prim.material)];
                    mp.material = mat.name;
                    const auto& c = mat.pbrMetallicRoughness.baseColorFactor;
                    if (c.size() == 4)
                        mp.baseColor =
                            glm::vec4(float(c[0]), float(c[1]), float(c[2]), float(c[3]));
                    const auto& bt = mat.pbrMetallicRoughness.baseColorTexture;
                    auto uv = prim.attributes.find("TEXCOORD_" + std::to_string(bt.texCoord));
                    if (bt.index >= 0 && size_t(bt.index) < model.textures.size() &&
                        uv != prim.attributes.end() &&
                        readFloats(model, model.accessors[size_t(uv->second)], 2, f) &&
                        f.size() == mp.positions.size() * 2) {
                        int src = model.textures[size_t(bt.index)].source;
                        if (src < 0 || size_t(src) >= model.images.size() ||
                            model.images[size_t(src)].image.empty()) {
                            failure = where + ": base colour texture " + std::to_string(bt.index) +
                                      " has no decodable image";
                            return;
                        }
                        for (size_t i = 0; i + 1 < f.size(); i += 2)
                            mp.uvs.push_back({f[i], f[i + 1]});
                        mp.baseColorImage = src;
                    }
                }
                out.primitives.push_back(std::move(mp));
            }
        }
        for (int child : node.children)
            visit(child, xf);
    };
    int sceneIndex = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (size_t(sceneIndex) < model.scenes.size()) {
        for (int n : model.scenes[size_t(sceneIndex)].nodes)
            visit(n, glm::mat4(1.0f));
    } else {
        for (size_t n = 0; n < model.nodes.size(); ++n)
            visit(int(n), glm::mat4(1.0f));
    }
    if (!failure.empty())
        return makeError(path, ": ", failure);
    for (const tinygltf::Image& im : model.images) {
        MeshImage mi;
        if (!im.image.empty() && im.component >= 3 && im.bits == 8) {
            mi.width = uint32_t(im.width);
            mi.height = uint32_t(im.height);
            mi.rgba.resize(size_t(im.width) * size_t(im.height) * 4);
            for (size_t p = 0; p < size_t(im.width) * size_t(im.height); ++p)
                for (int ch = 0; ch < 4; ++ch)
                    mi.rgba[p * 4 + size_t(ch)] =
                        ch < im.component ? im.image[p * size_t(im.component) + size_t(ch)] : 255;
        }
        out.images.push_back(std::move(mi));
    }
    if (out.primitives.empty())
        return makeError(path, ": the file holds no triangle meshes");
    return out;
}

} // namespace vkh
