// libFuzzer harness: `vkhair export` of a scene (engine/scene/strand_export.h)
// — parse, prepare, export, then write the strands as .hair and read them
// back, then draw every cluster as close-up strands. Every scene must give
// strands or an Error; what the export accepts must write a file its own
// reader takes, with every strand and point.
//
// The export's cost follows the scene's bakes and tiles, so the harness
// keeps to what a run can afford: inline recipes of at most 16³ cells and
// roots at least 0.02 apart, no meshes (no growth, drape or strand files),
// and the export's point limit lowered to 2^18 (the limit's own checks are
// what it exercises). The scene mutator of fuzz_scene.cpp applies here too.
#include "engine/scene/close_up_strands.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_setup.h"
#include "engine/scene/strand_export.h"
#include "interchange/strand_files.h"
#include "shared/strand_points.h"

#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

bool affordable(const vkh::Scene& s) {
    if (!s.meshes.empty() || !s.growth.empty() || !s.drapes.empty() || !s.strands.empty() ||
        s.clusters.size() > 64)
        return false;
    for (const auto& [name, t] : s.textures) {
        if (!t.recipe)
            return false; // a .fzt on disk: the fzt harness reads those
        for (uint32_t n : t.recipe->resolution)
            if (n > 16)
                return false;
        if (t.recipe->roots.minDistance < 0.02 || t.recipe->seeds.size() > 8)
            return false;
    }
    return true;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto scene = vkh::parseScene(text, "fuzz.json");
    if (!scene || !affordable(*scene))
        return 0;
    auto ready = vkh::prepareScene(*scene, 1);
    if (!ready)
        return 0;
    vkh::StrandExportOptions options;
    options.maxPoints = uint64_t(1) << 18;
    auto m = vkh::exportSceneStrands(*ready, options);
    if (!m)
        return 0;
    if (m->points.size() > options.maxPoints)
        std::abort(); // the bound was not kept
    const std::vector<uint8_t> bytes = vkh::serializeCyHair(*m);
    auto back = vkh::parseCyHair(bytes.data(), bytes.size(), "export.hair");
    if (m->strands() > 0 && (!back || back->counts != m->counts || back->points != m->points))
        std::abort(); // the export wrote what its own reader refuses or changes
    // Every cluster seen close up (close_up_strands.h): no more points than
    // the export just made (it samples as finely at most), every strand
    // whole, ranked in order, and the clusters it took gone from the volumes.
    const size_t clusters = ready->clusters.size();
    const vkh::CloseUpStats st = vkh::drawCloseUpsAsStrands(*ready, 1e-6f);
    if (st.clusters + ready->clusters.size() != clusters ||
        ready->strandPoints.size() > m->points.size())
        std::abort();
    size_t ends = 0;
    uint32_t rank = 0;
    for (const glm::uvec4& p : ready->strandPoints) {
        if (vkh::gpu::strandPointRank(p) < rank)
            std::abort(); // the strand level of detail draws a prefix of ranks
        rank = vkh::gpu::strandPointRank(p);
        ends += vkh::gpu::strandPointEnds(p);
    }
    if (ends != st.strands ||
        (!ready->strandPoints.empty() && !vkh::gpu::strandPointEnds(ready->strandPoints.back())))
        std::abort();
    return 0;
}
