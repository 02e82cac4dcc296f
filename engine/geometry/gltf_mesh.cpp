#include "engine/geometry/gltf_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>
#include <optional>
#include <tiny_gltf.h>

namespace vkh {
namespace {

// Every index and range in the file is checked before use: glTF files are
// input, and tinygltf checks little of what its arrays point at.
template <class T> const T* at(const std::vector<T>& v, int i) {
    return i >= 0 && size_t(i) < v.size() ? &v[size_t(i)] : nullptr;
}

// The bytes of accessor `a` as `count` elements of `elementBytes`, `stride`
// apart, all inside its buffer view and buffer; an error says what is out.
struct AccessorBytes {
    const uint8_t* base = nullptr;
    size_t stride = 0, count = 0;
};

Result<AccessorBytes> accessorBytes(const tinygltf::Model& m, int index, int type,
                                    size_t elementBytes, const char* what) {
    const tinygltf::Accessor* a = at(m.accessors, index);
    if (!a)
        return makeError(what, ": accessor ", index, " does not exist (the file has ",
                         m.accessors.size(), ")");
    if (a->sparse.isSparse)
        return makeError(what, ": accessor ", index, " is sparse, which is not supported");
    if (a->type != type)
        return makeError(what, ": accessor ", index, " has the wrong type (", a->type, ")");
    const tinygltf::BufferView* view = at(m.bufferViews, a->bufferView);
    if (!view)
        return makeError(what, ": accessor ", index, " names buffer view ", a->bufferView,
                         ", which does not exist");
    const tinygltf::Buffer* buf = at(m.buffers, view->buffer);
    if (!buf)
        return makeError(what, ": buffer view ", a->bufferView, " names buffer ", view->buffer,
                         ", which does not exist");
    // In 64 bits, each term bounded first, so that nothing wraps.
    const uint64_t bufSize = buf->data.size();
    if (view->byteOffset > bufSize || view->byteLength > bufSize - view->byteOffset)
        return makeError(what, ": buffer view ", a->bufferView, " (offset ", view->byteOffset,
                         ", length ", view->byteLength, ") lies outside its buffer of ", bufSize,
                         " bytes");
    const uint64_t stride = view->byteStride ? view->byteStride : elementBytes;
    if (stride < elementBytes || stride > 252)
        return makeError(what, ": buffer view ", a->bufferView, " has byte stride ", stride,
                         " for elements of ", elementBytes, " bytes");
    const uint64_t count = a->count;
    if (count > view->byteLength) // every element takes at least a byte
        return makeError(what, ": accessor ", index, " claims ", count,
                         " elements, more than its buffer view holds");
    if (count > 0 && (a->byteOffset > view->byteLength ||
                      (count - 1) * stride + elementBytes > view->byteLength - a->byteOffset))
        return makeError(what, ": accessor ", index, " (", count, " elements from byte ",
                         a->byteOffset, ") runs past the end of buffer view ", a->bufferView);
    return AccessorBytes{buf->data.data() + view->byteOffset + a->byteOffset, size_t(stride),
                         size_t(count)};
}

// Accessor `index` as float vectors of `n` components (n = 1 … 4).
Result<std::vector<float>> readFloats(const tinygltf::Model& m, int index, int n,
                                      const char* what) {
    const tinygltf::Accessor* a = at(m.accessors, index);
    if (a && a->componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        return makeError(what, ": accessor ", index, " is not float");
    const int type = n == 1   ? TINYGLTF_TYPE_SCALAR
                     : n == 2 ? TINYGLTF_TYPE_VEC2
                     : n == 3 ? TINYGLTF_TYPE_VEC3
                              : TINYGLTF_TYPE_VEC4;
    auto bytes = accessorBytes(m, index, type, size_t(n) * 4, what);
    if (!bytes)
        return bytes.error();
    std::vector<float> out(bytes->count * size_t(n));
    for (size_t i = 0; i < bytes->count; ++i)
        std::memcpy(&out[i * size_t(n)], bytes->base + bytes->stride * i, size_t(n) * 4);
    for (float v : out)
        if (!std::isfinite(v))
            return makeError(what, ": accessor ", index, " holds a value that is not finite");
    return out;
}

Result<std::vector<uint32_t>> readIndices(const tinygltf::Model& m, int index) {
    const tinygltf::Accessor* a = at(m.accessors, index);
    const int type = a ? a->componentType : -1;
    const size_t size = type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT     ? 4
                        : type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                        : type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE  ? 1
                                                                         : 0;
    if (a && !size)
        return makeError("indices: accessor ", index, " is not unsigned byte, short or int");
    auto bytes =
        accessorBytes(m, index, TINYGLTF_TYPE_SCALAR, std::max<size_t>(size, 1), "indices");
    if (!bytes)
        return bytes.error();
    std::vector<uint32_t> out(bytes->count);
    for (size_t i = 0; i < bytes->count; ++i) {
        const uint8_t* p = bytes->base + bytes->stride * i;
        out[i] = size == 4   ? uint32_t(p[0] | p[1] << 8 | p[2] << 16 | uint32_t(p[3]) << 24)
                 : size == 2 ? uint32_t(p[0] | p[1] << 8)
                             : p[0];
    }
    return out;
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

namespace {
// The key span holding t in `times` and how far along it (held before and
// after the keys).
std::pair<size_t, double> span(const std::vector<double>& times, double t) {
    if (times.size() < 2 || t <= times.front())
        return {0, 0.0};
    if (t >= times.back())
        return {times.size() - 2, 1.0};
    const size_t k = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    return {k, (t - times[k]) / (times[k + 1] - times[k])};
}
} // namespace

glm::dmat4 MeshAnimation::motionAt(double t) const {
    glm::dvec3 tr = restTranslate;
    if (translate.size() == 1)
        tr = translate[0];
    else if (translate.size() > 1) {
        auto [k, u] = span(translateTimes, t);
        tr = translateStep ? translate[u >= 1.0 ? k + 1 : k]
                           : glm::mix(translate[k], translate[k + 1], u);
    }
    glm::dquat r = restRotate;
    if (rotate.size() == 1)
        r = rotate[0];
    else if (rotate.size() > 1) {
        auto [k, u] = span(rotateTimes, t);
        r = rotateStep ? rotate[u >= 1.0 ? k + 1 : k] : glm::slerp(rotate[k], rotate[k + 1], u);
    }
    return parent * glm::translate(glm::dmat4(1.0), tr) * glm::mat4_cast(r) *
           glm::scale(glm::dmat4(1.0), scale) * restInverse;
}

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

namespace {

// One triangle primitive in world space (transform `xf`, normals by `nxf`).
Result<MeshPrimitive> readPrimitive(const tinygltf::Model& model, const tinygltf::Mesh& mesh,
                                    const tinygltf::Primitive& prim, const glm::mat4& xf) {
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
        return makeError("only triangle primitives are supported (mode ", prim.mode, ")");
    auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end())
        return makeError("has no POSITION attribute");
    MeshPrimitive mp;
    mp.mesh = mesh.name;
    auto f = readFloats(model, pos->second, 3, "POSITION");
    if (!f)
        return f.error();
    for (size_t i = 0; i + 2 < f->size(); i += 3) {
        const glm::vec3 p = glm::vec3(xf * glm::vec4((*f)[i], (*f)[i + 1], (*f)[i + 2], 1.0f));
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return makeError("a vertex is not finite after its node's transform");
        mp.positions.push_back(p);
    }
    if (prim.indices >= 0) {
        auto idx = readIndices(model, prim.indices);
        if (!idx)
            return idx.error();
        mp.indices = std::move(*idx);
    } else {
        for (uint32_t i = 0; i < mp.positions.size(); ++i)
            mp.indices.push_back(i);
    }
    if (mp.indices.size() % 3 != 0)
        return makeError(mp.indices.size(), " indices, not a whole number of triangles");
    for (uint32_t idx : mp.indices)
        if (idx >= mp.positions.size())
            return makeError("index ", idx, " out of range (", mp.positions.size(), " vertices)");
    const glm::mat3 nxf = glm::inverseTranspose(glm::mat3(xf));
    auto nrm = prim.attributes.find("NORMAL");
    std::optional<std::vector<float>> normals;
    if (nrm != prim.attributes.end()) {
        auto n = readFloats(model, nrm->second, 3, "NORMAL");
        if (!n)
            return n.error();
        if (n->size() == mp.positions.size() * 3)
            normals = std::move(*n);
    }
    if (normals) {
        for (size_t i = 0; i + 2 < normals->size(); i += 3) {
            glm::vec3 n = nxf * glm::vec3((*normals)[i], (*normals)[i + 1], (*normals)[i + 2]);
            mp.normals.push_back(glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0, 1, 0));
        }
    } else {
        // No normals: face normals accumulated on the vertices.
        mp.normals.assign(mp.positions.size(), glm::vec3(0.0f));
        for (size_t t = 0; t + 2 < mp.indices.size(); t += 3) {
            glm::vec3 a = mp.positions[mp.indices[t]], b = mp.positions[mp.indices[t + 1]],
                      c = mp.positions[mp.indices[t + 2]];
            glm::vec3 n = glm::cross(b - a, c - a);
            for (int k = 0; k < 3; ++k)
                mp.normals[mp.indices[t + size_t(k)]] += n;
        }
        for (auto& n : mp.normals)
            n = glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0, 1, 0);
    }
    if (const tinygltf::Material* mat = at(model.materials, prim.material)) {
        mp.material = mat->name;
        const auto& c = mat->pbrMetallicRoughness.baseColorFactor;
        if (c.size() == 4)
            mp.baseColor = glm::vec4(float(c[0]), float(c[1]), float(c[2]), float(c[3]));
        const auto& bt = mat->pbrMetallicRoughness.baseColorTexture;
        auto uv = prim.attributes.find("TEXCOORD_" + std::to_string(bt.texCoord));
        if (const tinygltf::Texture* tex = at(model.textures, bt.index);
            tex && uv != prim.attributes.end()) {
            auto uvs = readFloats(model, uv->second, 2, "TEXCOORD");
            if (!uvs)
                return uvs.error();
            if (uvs->size() == mp.positions.size() * 2) {
                const tinygltf::Image* im = at(model.images, tex->source);
                if (!im || im->image.empty())
                    return makeError("base colour texture ", bt.index, " has no decodable image");
                for (size_t i = 0; i + 1 < uvs->size(); i += 2)
                    mp.uvs.push_back({(*uvs)[i], (*uvs)[i + 1]});
                mp.baseColorImage = tex->source;
            }
        }
    }
    return mp;
}

// Decoded 8-bit images as RGBA; others (and any whose size disagrees with its
// pixels) stay empty, so meshes using them draw untextured.
MeshImage rgbaImage(const tinygltf::Image& im) {
    MeshImage mi;
    const uint64_t pixels = uint64_t(std::max(im.width, 0)) * uint64_t(std::max(im.height, 0));
    if (im.image.empty() || im.component < 3 || im.component > 4 || im.bits != 8 ||
        pixels * uint64_t(im.component) != im.image.size())
        return mi;
    mi.width = uint32_t(im.width);
    mi.height = uint32_t(im.height);
    mi.rgba.resize(size_t(pixels) * 4);
    for (size_t p = 0; p < pixels; ++p)
        for (int ch = 0; ch < 4; ++ch)
            mi.rgba[p * 4 + size_t(ch)] =
                ch < im.component ? im.image[p * size_t(im.component) + size_t(ch)] : 255;
    return mi;
}

} // namespace

namespace {
Result<LoadedMesh> meshFromModel(const tinygltf::Model& model, const std::string& path);
}

Result<LoadedMesh> loadGltf(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        return makeError(path, ": no such file");
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    const std::string ext = std::filesystem::path(path).extension().string();
    bool ok = false;
    try {
        ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                           : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    } catch (const std::exception& e) {
        return makeError(path, ": not a readable glTF 2.0 file: ", e.what());
    }
    if (!ok)
        return makeError(path, ": not a readable glTF 2.0 file: ", err.empty() ? warn : err);
    return meshFromModel(model, path);
}

Result<LoadedMesh> parseGlb(const uint8_t* data, size_t size, const std::string& name) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    bool ok = false;
    try {
        // No base directory: a .glb from memory may not name other files.
        ok = loader.LoadBinaryFromMemory(&model, &err, &warn, data,
                                         unsigned(std::min<size_t>(size, UINT32_MAX)), "");
    } catch (const std::exception& e) {
        return makeError(name, ": not a readable glTF 2.0 file: ", e.what());
    }
    if (!ok)
        return makeError(name, ": not a readable glTF 2.0 file: ", err.empty() ? warn : err);
    return meshFromModel(model, name);
}

namespace {
// The keys of one sampler as times and `n`-float values; the times finite
// and increasing, one value a time.
Status readSampler(const tinygltf::Model& m, const tinygltf::AnimationSampler& s, int n,
                   std::vector<double>& times, std::vector<float>& values) {
    if (s.interpolation == "CUBICSPLINE")
        return makeError("CUBICSPLINE keys are not supported (export them LINEAR or STEP)");
    auto t = readFloats(m, s.input, 1, "keyframe times");
    if (!t)
        return t.error();
    auto v = readFloats(m, s.output, n, "keyframe values");
    if (!v)
        return v.error();
    if (t->empty() || v->size() != t->size() * size_t(n))
        return makeError("the keys have ", t->size(), " times and ", v->size() / size_t(n),
                         " values");
    if (t->size() > kMaxAnimationKeys)
        return makeError(t->size(), " keys, more than ", kMaxAnimationKeys);
    for (size_t i = 1; i < t->size(); ++i)
        if (!((*t)[i] > (*t)[i - 1]))
            return makeError("key times do not increase (", (*t)[i - 1], " then ", (*t)[i], ")");
    if ((*t)[0] < 0.0f || double(t->back()) > kMaxAnimationSeconds)
        return makeError("key times outside 0 … ", kMaxAnimationSeconds, " s");
    times.assign(t->begin(), t->end());
    values = std::move(*v);
    return {};
}

Result<MeshAnimation> readAnimation(const tinygltf::Model& m, const tinygltf::Animation& a,
                                    const std::vector<glm::mat4>& parentOf,
                                    const std::vector<int>& depthOf) {
    // The root-most node (of the scene drawn) with a translation or rotation
    // channel carries the whole file; other nodes' channels, and scale, are
    // not read.
    int node = -1;
    for (const tinygltf::AnimationChannel& c : a.channels) {
        if (c.target_path != "translation" && c.target_path != "rotation")
            continue;
        if (!at(m.nodes, c.target_node) || depthOf[size_t(c.target_node)] < 0)
            continue;
        if (node < 0 || depthOf[size_t(c.target_node)] < depthOf[size_t(node)])
            node = c.target_node;
    }
    if (node < 0)
        return makeError("no channel moves or turns a node of the scene");
    MeshAnimation out;
    out.name = a.name;
    std::vector<float> tv, rv;
    for (const tinygltf::AnimationChannel& c : a.channels) {
        if (c.target_node != node ||
            (c.target_path != "translation" && c.target_path != "rotation"))
            continue;
        const tinygltf::AnimationSampler* s = at(a.samplers, c.sampler);
        if (!s)
            return makeError("channel names sampler ", c.sampler, ", which does not exist");
        const bool rot = c.target_path == "rotation";
        VKH_TRY(readSampler(m, *s, rot ? 4 : 3, rot ? out.rotateTimes : out.translateTimes,
                            rot ? rv : tv));
        (rot ? out.rotateStep : out.translateStep) = s->interpolation == "STEP";
    }
    for (size_t k = 0; k + 2 < tv.size(); k += 3)
        out.translate.push_back({tv[k], tv[k + 1], tv[k + 2]});
    for (size_t k = 0; k + 3 < rv.size(); k += 4) {
        glm::dquat q(rv[k + 3], rv[k], rv[k + 1], rv[k + 2]);
        if (!(glm::length(q) > 0.5))
            return makeError("rotation key ", k / 4, " is not a unit quaternion");
        q = glm::normalize(q);
        // The nearer of ±q to the key before: a blend turns the short way.
        if (!out.rotate.empty() && glm::dot(q, out.rotate.back()) < 0.0)
            q = -q;
        out.rotate.push_back(q);
    }
    // Every key of both channels, in time order.
    out.times = out.translateTimes;
    out.times.insert(out.times.end(), out.rotateTimes.begin(), out.rotateTimes.end());
    std::sort(out.times.begin(), out.times.end());
    out.times.erase(std::unique(out.times.begin(), out.times.end()), out.times.end());
    const tinygltf::Node& n = m.nodes[size_t(node)];
    if (n.matrix.size() == 16)
        return makeError("node ", node, " is animated but placed by a matrix");
    if (n.translation.size() == 3)
        out.restTranslate = {n.translation[0], n.translation[1], n.translation[2]};
    if (n.rotation.size() == 4)
        out.restRotate =
            glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
    if (n.scale.size() == 3)
        out.scale = {n.scale[0], n.scale[1], n.scale[2]};
    out.parent = glm::dmat4(parentOf[size_t(node)]);
    const glm::dmat4 rest = out.parent * glm::translate(glm::dmat4(1.0), out.restTranslate) *
                            glm::mat4_cast(out.restRotate) * glm::scale(glm::dmat4(1.0), out.scale);
    if (!std::isfinite(glm::determinant(rest)) || std::fabs(glm::determinant(rest)) < 1e-30)
        return makeError("node ", node, "'s rest transform is degenerate");
    out.restInverse = glm::inverse(rest);
    return out;
}

Result<LoadedMesh> meshFromModel(const tinygltf::Model& model, const std::string& path) {
    LoadedMesh out;
    out.file = path;
    // The node graph walked without recursion: each node once (glTF nodes
    // have one parent), so a cycle or a shared child is an error, not a
    // stack overflow or an exponential walk.
    std::vector<uint8_t> seen(model.nodes.size(), 0);
    // Each node's parent's world transform and its depth, for animations.
    std::vector<glm::mat4> parentOf(model.nodes.size(), glm::mat4(1.0f));
    std::vector<int> depthOf(model.nodes.size(), -1);
    std::vector<std::pair<int, glm::mat4>> stack;
    const tinygltf::Scene* scene =
        at(model.scenes, model.defaultScene >= 0 ? model.defaultScene : 0);
    if (scene) {
        for (auto it = scene->nodes.rbegin(); it != scene->nodes.rend(); ++it)
            stack.push_back({*it, glm::mat4(1.0f)});
    } else {
        // No scene: the nodes no other node names as a child are the roots.
        std::vector<uint8_t> isChild(model.nodes.size(), 0);
        for (const tinygltf::Node& n : model.nodes)
            for (int c : n.children)
                if (at(model.nodes, c))
                    isChild[size_t(c)] = 1;
        for (size_t n = model.nodes.size(); n-- > 0;)
            if (!isChild[n])
                stack.push_back({int(n), glm::mat4(1.0f)});
    }
    while (!stack.empty()) {
        auto [index, parent] = stack.back();
        stack.pop_back();
        const tinygltf::Node* node = at(model.nodes, index);
        if (!node)
            return makeError(path, ": node ", index, " does not exist (the file has ",
                             model.nodes.size(), ")");
        if (seen[size_t(index)])
            return makeError(path, ": node ", index,
                             " is reached twice: the node hierarchy has a cycle or a shared child");
        seen[size_t(index)] = 1;
        parentOf[size_t(index)] = parent;
        if (depthOf[size_t(index)] < 0)
            depthOf[size_t(index)] = 0; // a root
        const glm::mat4 xf = parent * nodeMatrix(*node);
        if (const tinygltf::Mesh* mesh = at(model.meshes, node->mesh)) {
            const float det = glm::determinant(glm::mat3(xf));
            if (!std::isfinite(det) || std::fabs(det) < 1e-12f)
                return makeError(path, ": node ", index, " ('", node->name,
                                 "'): its transform is degenerate or not finite");
            for (size_t pi = 0; pi < mesh->primitives.size(); ++pi) {
                auto mp = readPrimitive(model, *mesh, mesh->primitives[pi], xf);
                if (!mp)
                    return makeError(path, ": mesh '", mesh->name, "' primitive ", pi, ": ",
                                     mp.error().message);
                out.primitives.push_back(std::move(*mp));
            }
        }
        for (auto it = node->children.rbegin(); it != node->children.rend(); ++it) {
            stack.push_back({*it, xf});
            if (at(model.nodes, *it) && depthOf[size_t(*it)] < 0)
                depthOf[size_t(*it)] = depthOf[size_t(index)] + 1;
        }
    }
    for (size_t a = 0; a < model.animations.size(); ++a) {
        auto anim = readAnimation(model, model.animations[a], parentOf, depthOf);
        if (!anim)
            return makeError(path, ": animation ", a, " ('", model.animations[a].name,
                             "'): ", anim.error().message);
        if (anim->name.empty())
            anim->name = "animation " + std::to_string(a);
        out.animations.push_back(std::move(*anim));
    }
    for (const tinygltf::Image& im : model.images)
        out.images.push_back(rgbaImage(im));
    if (out.primitives.empty())
        return makeError(path, ": the file holds no triangle meshes");
    return out;
}
} // namespace

} // namespace vkh
