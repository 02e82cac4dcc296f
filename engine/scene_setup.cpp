#include "engine/scene_setup.h"

#include "engine/cluster_growth.h"
#include "engine/gltf_mesh.h"
#include "texelgen/baker.h"
#include "texelgen/fzt_file.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace vkh {

namespace {
MeshPrimitive uvSphere(float radius, glm::vec4 color) {
    MeshPrimitive p;
    p.mesh = "sphere";
    p.baseColor = color;
    const int rings = 48, segs = 96;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segs; ++j) {
            float th = 3.14159265f * float(i) / rings, ph = 6.2831853f * float(j) / segs;
            glm::vec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
            p.positions.push_back(radius * n);
            p.normals.push_back(n);
        }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segs; ++j) {
            uint32_t a = uint32_t(i * (segs + 1) + j), b = a + uint32_t(segs + 1);
            p.indices.insert(p.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    return p;
}
} // namespace

std::vector<const texelgen::FuzzyTexture*>
texturePointers(const std::vector<texelgen::FuzzyTexture>& textures) {
    std::vector<const texelgen::FuzzyTexture*> p;
    for (const auto& t : textures)
        p.push_back(&t);
    return p;
}

std::vector<uint32_t> textureWidths(const std::vector<texelgen::FuzzyTexture>& textures) {
    std::vector<uint32_t> w;
    for (const auto& t : textures)
        w.push_back(t.nx);
    return w;
}

Result<PreparedScene> prepareScene(const Scene& scene, int threads) {
    PreparedScene out;
    out.clusters = scene.clusters;
    for (const SceneMesh& m : scene.meshes) {
        if (m.file.empty()) {
            out.meshes.push_back(transformed(uvSphere(m.sphereRadius, m.color), m.transform));
            continue;
        }
        auto loaded = loadGltf(m.file);
        if (!loaded)
            return loaded.error();
        const int imageBase = int(out.meshImages.size());
        out.meshImages.insert(out.meshImages.end(), loaded->images.begin(), loaded->images.end());
        for (const MeshPrimitive& p : loaded->primitives) {
            out.meshes.push_back(transformed(p, m.transform));
            if (p.baseColorImage >= 0)
                out.meshes.back().baseColorImage = imageBase + p.baseColorImage;
        }
    }
    for (const GrowRule& g : scene.growth) {
        if (g.mesh.empty()) {
            auto grown = growClusters(g, nullptr);
            out.clusters.insert(out.clusters.end(), grown.begin(), grown.end());
            continue;
        }
        const SceneMesh* mesh = nullptr;
        for (const SceneMesh& m : scene.meshes)
            if (m.node == g.mesh)
                mesh = &m;
        if (!mesh)
            return makeError(scene.file, ": node '", g.node, "' grows from mesh '", g.mesh,
                             "', but no node of that name has a mesh");
        auto loaded = loadGltf(mesh->file);
        if (!loaded)
            return loaded.error();
        const MeshPrimitive* region = loaded->find(g.material);
        if (!region)
            return makeError(scene.file, ": node '", g.node, "' grows from material '", g.material,
                             "', which ", mesh->file, " does not have");
        MeshPrimitive world = transformed(*region, mesh->transform);
        auto grown = growClusters(g, &world);
        out.clusters.insert(out.clusters.end(), grown.begin(), grown.end());
    }
    if (out.clusters.empty())
        return makeError(scene.file, ": the scene has no hair clusters");

    // Each texture the clusters use, once, in order of first use.
    for (const auto& c : out.clusters) {
        auto at = std::find(out.textureNames.begin(), out.textureNames.end(), c.attributes.texture);
        if (at == out.textureNames.end()) {
            if (out.textureNames.size() == VKH_MAX_HAIR_TEXTURES)
                return makeError(scene.file, ": clusters use more than ", VKH_MAX_HAIR_TEXTURES,
                                 " fuzzy textures");
            out.textureNames.push_back(c.attributes.texture);
            at = out.textureNames.end() - 1;
        }
        out.clusterTextures.push_back(uint32_t(at - out.textureNames.begin()));
    }
    for (const std::string& name : out.textureNames) {
        const TextureSource& src = scene.textures.at(name);
        if (src.recipe) {
            texelgen::BakeOptions o;
            o.threads = threads;
            out.textures.push_back(texelgen::bakeRecipe(*src.recipe, o).texture);
        } else {
            auto t = texelgen::readFzt(src.file);
            if (!t)
                return t.error();
            out.textures.push_back(std::move(*t));
        }
    }

    RenderSettings& s = out.settings;
    s.width = scene.width;
    s.height = scene.height;
    s.camera = scene.camera;
    s.lights = scene.lights;
    s.background = scene.background;
    s.drawVolumeBox = false;
    // Materials: each distinct set of hair attributes once, from index 1.
    std::vector<uint32_t> materialOf;
    for (const auto& c : out.clusters) {
        const Shading& sh = c.attributes.shading;
        uint32_t found = 0;
        for (size_t i = 0; i < s.materials.size(); ++i) {
            const Shading& o = s.materials[i];
            if (o.hairColor == sh.hairColor && o.ambient == sh.ambient && o.kd == sh.kd &&
                o.ks == sh.ks && o.exponent == sh.exponent && o.densityScale == sh.densityScale)
                found = uint32_t(i + 1);
        }
        if (!found) {
            if (s.materials.size() + 1 >= VKH_MAX_MATERIALS)
                return makeError(scene.file, ": more than ", VKH_MAX_MATERIALS - 1,
                                 " different hair materials");
            s.materials.push_back(sh);
            found = uint32_t(s.materials.size());
        }
        materialOf.push_back(found);
    }
    out.rings = buildClusterRings(out.clusters, materialOf, out.clusterTextures,
                                  textureWidths(out.textures));
    out.clusterMaterials = materialOf;
    return out;
}

} // namespace vkh
