#include "engine/cli/export_command.h"

#include "common/atomic_file.h"
#include "engine/cli/cli_common.h"
#include "engine/light/shadow_volume.h"
#include "engine/scene/pbrt_scene.h"
#include "engine/scene/scene_setup.h"
#include "engine/scene/strand_export.h"
#include "interchange/file_axes.h"
#include "interchange/vdb_export.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <utility>
#include <vector>

namespace vkh {

CLI::App* addExportCommand(CLI::App& app, ExportCommandOptions& o) {
    CLI::App* exp = app.add_subcommand(
        "export", "Write a scene's hair as explicit strands (.hair, .data, pbrt-v4 curves) and as "
                  "an OpenVDB density; no Vulkan needed");
    exp->add_option("scene", o.scene, "Scene file (.json)")->required();
    exp->add_option("--hair", o.hair, "Strands as cyHair .hair (points, thickness, colour)");
    exp->add_option("--data", o.data, "Strands as USC-HairSalon .data (points only)");
    exp->add_option("--pbrt", o.pbrt,
                    "Strands as pbrt-v4 Shape \"curve\" (Bézier segments through every point, hair "
                    "material), to Include");
    exp->add_option("--pbrt-scene", o.pbrtScene,
                    "A whole pbrt-v4 scene FILE.pbrt of the view `vkhair render` draws: camera, "
                    "film, lights, the meshes as FILE-mesh-N.ply, the hair as FILE-hair.pbrt "
                    "(docs/interchange.md)");
    exp->add_option("--vdb", o.vdb,
                    "Hair extinction as an OpenVDB float grid 'density', world space (Blender: "
                    "a Volume object)");
    exp->add_option("--vdb-resolution", o.vdbResolution, "Voxels along the density's longest side")
        ->check(CLI::Range(8u, 512u))
        ->capture_default_str();
    exp->add_option("--up", o.up,
                    "Up axis of every file written: y (glTF and vkhair's scenes, the face towards "
                    "+Z) or z (Blender: +90° about X, the face towards -Y)")
        ->check(CLI::IsMember({"y", "z"}))
        ->capture_default_str();
    exp->add_flag("-q,--quiet", o.quiet, "No progress or summary on stderr");
    return exp;
}

int runExport(const ExportCommandOptions& o) {
    if (o.hair.empty() && o.data.empty() && o.pbrt.empty() && o.pbrtScene.empty() && o.vdb.empty())
        return usage("nothing to do: give --hair OUT.hair, --data OUT.data, --pbrt OUT.pbrt, "
                     "--pbrt-scene OUT.pbrt or --vdb OUT.vdb",
                     "export");
    if (!o.pbrtScene.empty() &&
        (o.pbrtScene.size() <= 5 || o.pbrtScene.compare(o.pbrtScene.size() - 5, 5, ".pbrt") != 0))
        return usage("--pbrt-scene " + o.pbrtScene + ": the name must end in .pbrt", "export");
    // Every output's folder before any work.
    for (const auto& [flag, out] : {std::pair<const char*, const std::string*>{"--hair", &o.hair},
                                    {"--data", &o.data},
                                    {"--pbrt", &o.pbrt},
                                    {"--pbrt-scene", &o.pbrtScene},
                                    {"--vdb", &o.vdb}})
        if (!out->empty())
            if (auto w = checkWritableFolder(*out, flag); !w)
                return fail(w.error().message);
    auto scene = loadScene(o.scene);
    if (!scene)
        return fail(scene.error().message);
    auto ready = prepareScene(*scene, 0, !o.quiet);
    if (!ready)
        return fail(ready.error().message);
    const glm::dmat4 toFile = worldToFileAxes(*parseUpAxis(o.up));
    std::vector<AtomicOutput> outs;
    if (!o.hair.empty() || !o.data.empty() || !o.pbrt.empty() || !o.pbrtScene.empty()) {
        StrandExportStats st;
        auto m = exportSceneStrands(*ready, {}, &st);
        if (!m)
            return fail(o.scene + ": " + m.error().message);
        transformPoints(*m, toFile);
        if (!o.hair.empty()) {
            outs.emplace_back(o.hair);
            if (auto w = writeCyHair(outs.back().tempPath(), *m); !w)
                return fail(w.error().message);
        }
        if (!o.data.empty()) {
            outs.emplace_back(o.data);
            if (auto w = writeHairSalon(outs.back().tempPath(), *m); !w)
                return fail(w.error().message);
        }
        if (!o.pbrt.empty()) {
            outs.emplace_back(o.pbrt);
            if (auto w = writePbrtCurves(outs.back().tempPath(), *m); !w)
                return fail(w.error().message);
        }
        if (!o.pbrtScene.empty())
            if (auto w = writePbrtScene(o.pbrtScene, *ready, *m, toFile, outs); !w)
                return fail(w.error().message);
        if (!o.quiet)
            std::fprintf(stderr,
                         "vkhair export: %zu strands, %zu points from %zu clusters (%zu texture "
                         "tiles, %zu strands a texture)\n",
                         m->strands(), m->points.size(), st.clusters, st.tiles, st.textureStrands);
    }
    if (!o.vdb.empty()) {
        ShadowOptions so;
        so.resolution = o.vdbResolution;
        const ShadowVolume v = sceneShadowVolume(*ready, ready->settings.lights, so);
        if (v.empty())
            return fail(o.scene + ": the scene has no hair volume to export");
        outs.emplace_back(o.vdb);
        if (auto w = writeDensityVdb(outs.back().tempPath(), v.sigma, v.nx, v.ny, v.nz, v.origin,
                                     v.voxel, toFile);
            !w)
            return fail(w.error().message);
        if (!o.quiet)
            std::fprintf(stderr, "vkhair export: density %ux%ux%u voxels of %.4g\n", v.nx, v.ny,
                         v.nz, v.voxel);
    }
    for (auto& out : outs)
        if (auto c = out.commit(); !c)
            return fail(c.error().message);
    return 0;
}

} // namespace vkh
