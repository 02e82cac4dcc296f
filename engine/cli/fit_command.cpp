#include "engine/cli/fit_command.h"

#include "common/atomic_file.h"
#include "common/cli_checks.h"
#include "engine/fit/fitted_scene.h"
#include "engine/geometry/gltf_mesh.h"
#include "engine/geometry/mesh_distance.h"
#include "interchange/strand_files.h"
#include "shared/shared_types.h"
#include "texelgen/fzt_file.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace vkh {

namespace {

namespace fs = std::filesystem;

int fail(const std::string& msg) {
    std::cerr << "vkhair fit: " << withoutTemporaryNames(msg) << "\n";
    return 1;
}

// A flag's value that cannot work: bad usage, exit 2 (README).
int usage(const std::string& msg) {
    std::cerr << "vkhair fit: " << msg << " (see vkhair fit --help)\n";
    return 2;
}

// As the readers compare extensions: exactly.
std::string extensionOf(const std::string& path) {
    return fs::path(path).extension().string();
}

} // namespace

CLI::App* addFitCommand(CLI::App& app, FitCommandOptions& o) {
    CLI::App* fit = app.add_subcommand(
        "fit", "Turn a strand model (.hair, .data) into clusters and fuzzy textures: a scene that "
               "renders like the strands, many times faster (docs/fitting.md); no Vulkan needed");
    fit->add_option("model", o.model, "Strand model: cyHair .hair or USC-HairSalon .data")
        ->required();
    fit->add_option("-o,--output", o.output,
                    "Scene to write (.json); its textures go beside it as NAME.fit0.fzt, …")
        ->required();
    CLI::Option* clusters =
        fit->add_option("--clusters", o.fit.clusters,
                        "Clusters to group the strands into (at most a quarter of the strands)")
            ->check(CLI::Range(1u, fit::kMaxFitClusters))
            ->capture_default_str();
    fit->add_option("--max-error", o.fit.maxError,
                    "Instead of --clusters: as many clusters as it takes for no lock's strands to "
                    "run more than this from their mean strand (RMS, model units; e.g. 0.01 for "
                    "1 cm in metres); the summary says how many it took")
        ->check(CLI::Range(1e-9, 1e9))
        ->excludes(clusters);
    fit->add_option("--mesh", o.mesh,
                    "The head (.glb or .gltf, in the model's space): put in the scene, and no "
                    "cluster's axis enters it (docs/fitting.md says why not its whole volume)");
    fit->add_option("--texture-resolution", o.fit.textureResolution,
                    "Texture cells across a cluster (4x that along it)")
        ->check(CLI::Range(4u, 128u))
        ->capture_default_str();
    fit->add_option("--textures", o.fit.maxTextures,
                    "Most textures to bake (clusters share them beyond; a scene holds 64)")
        ->check(CLI::Range(1u, uint32_t(VKH_MAX_HAIR_TEXTURES)))
        ->capture_default_str();
    fit->add_option("--axis-error", o.fit.cluster.axisError,
                    "How closely each cluster's axis follows its strands' mean, as a fraction of "
                    "their RMS spread about it (fewer control points when larger)")
        ->check(CLI::Range(0.01, 10.0))
        ->capture_default_str();
    // --strand-width, as `vkhair render MODEL` names the same thing; --width
    // stays as its first name was.
    fit->add_option("--strand-width,--width", o.width,
                    "Every strand's width in model units (needed for .data, which has none; "
                    "default: the .hair file's thickness)")
        ->check(moreThanZero());
    fit->add_option("--seed", o.fit.seed, "Seed of the grouping: the same seed, the same bytes")
        ->capture_default_str();
    fit->add_option("--threads", o.fit.threads, "Worker threads (0: all)")
        ->check(CLI::Range(0, 256))
        ->capture_default_str();
    fit->add_option("--strands-scene", o.strandsScene,
                    "Also write the same scene with the model drawn as strands (to compare)");
    fit->add_flag("-q,--quiet", o.quiet, "No progress or summary on stderr");
    return fit;
}

int runFit(const FitCommandOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    if (extensionOf(o.output) != ".json")
        return usage("-o " + o.output + ": the scene must be a .json file");
    if (!o.strandsScene.empty() && extensionOf(o.strandsScene) != ".json")
        return usage("--strands-scene " + o.strandsScene + ": the scene must be a .json file");
    if (auto w = checkWritableFolder(o.output, "-o"); !w)
        return fail(w.error().message);
    if (!o.strandsScene.empty())
        if (auto w = checkWritableFolder(o.strandsScene, "--strands-scene"); !w)
            return fail(w.error().message);
    const std::string ext = extensionOf(o.model);
    if (ext == ".data" && !(o.width > 0.0))
        return usage(o.model +
                     ": a .data model has no strand widths: give --strand-width (model units, "
                     "e.g. 0.0001 for 0.1 mm hair in metres)");
    auto model = readStrandFile(o.model);
    if (!model)
        return fail(model.error().message);
    std::shared_ptr<const MeshDistance> head;
    if (!o.mesh.empty()) {
        auto mesh = loadGltf(o.mesh);
        if (!mesh)
            return fail(mesh.error().message);
        auto d = MeshDistance::build(mesh->primitives);
        if (!d)
            return fail(o.mesh + ": " + d.error().message);
        head = *d;
    }
    fit::HairFitOptions options = o.fit;
    if (o.width > 0.0)
        options.width = o.width;
    options.progress = !o.quiet;
    const std::string name = fs::path(o.model).filename().string();
    auto fit = fit::fitHair(*model, options, head.get(), name);
    if (!fit)
        return fail(fit.error().message);

    // Textures beside the scene, then the scene; all renamed at the end.
    fit::FittedSceneFiles files;
    files.scene = o.output;
    files.mesh = o.mesh;
    files.model = o.model;
    files.strandWidth = o.width;
    files.source = "vkhair fit " + name + ": " + std::to_string(fit->clusters.size()) +
                   " clusters, " + std::to_string(fit->textures.size()) + " textures, seed " +
                   std::to_string(o.fit.seed);
    const fs::path out(o.output);
    std::vector<AtomicOutput> outs;
    for (size_t t = 0; t < fit->textures.size(); ++t) {
        const fs::path tex =
            out.parent_path() / (out.stem().string() + ".fit" + std::to_string(t) + ".fzt");
        files.textures.push_back(tex.string());
        outs.emplace_back(tex.string());
        if (auto w =
                writeFileAtomic(outs.back().tempPath(), texelgen::serializeFzt(fit->textures[t]));
            !w)
            return fail(w.error().message);
    }
    auto writeText = [&](const std::string& path, const std::string& text) -> Status {
        outs.emplace_back(path);
        return writeFileAtomic(outs.back().tempPath(),
                               {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
    };
    if (auto w = writeText(o.output,
                           fit::fittedSceneText(*fit, files, fit::FittedSceneContent::kClusters));
        !w)
        return fail(w.error().message);
    if (!o.strandsScene.empty()) {
        fit::FittedSceneFiles sf = files;
        sf.scene = o.strandsScene;
        sf.source = "the strands of " + name + ", framed as " + out.filename().string() + " is";
        if (auto w = writeText(o.strandsScene,
                               fit::fittedSceneText(*fit, sf, fit::FittedSceneContent::kStrands));
            !w)
            return fail(w.error().message);
    }
    for (auto& f : outs)
        if (auto c = f.commit(); !c)
            return fail(c.error().message);
    if (!fit->stats.errorMet)
        std::fprintf(stderr,
                     "vkhair fit: warning: --max-error %g needs more than %zu clusters (the most a "
                     "fit makes, or a lock of 4 strands each); the widest lock spreads %.3g\n",
                     options.maxError, fit->clusters.size(), fit->stats.widestSpread);
    if (!o.quiet) {
        const fit::HairFitStats& st = fit->stats;
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr,
                     "vkhair fit: %zu strands (%zu skipped: under 2 points or no length) → %zu "
                     "clusters, %zu textures %ux%ux%u, in %.1f s (grouping %.1f s, %d iterations; "
                     "cylinders %.1f s; textures %.1f s)\n",
                     st.strandsUsed, st.strandsSkipped, fit->clusters.size(), fit->textures.size(),
                     options.textureResolution, options.textureResolution,
                     4 * options.textureResolution, secs, st.clusterSeconds,
                     st.clusteringIterations, st.fitSeconds, st.bakeSeconds);
        const double all = double(st.pointsInside + st.pointsPulledIn + st.pointsCut);
        std::fprintf(stderr,
                     "vkhair fit: points inside their cluster %.1f%%, pulled in onto its contour "
                     "%.1f%%, cut past its tip %.1f%%; %zu strands left out (no two points inside "
                     "their cluster); %zu cluster axes pushed out of the mesh\n",
                     100.0 * double(st.pointsInside) / all, 100.0 * double(st.pointsPulledIn) / all,
                     100.0 * double(st.pointsCut) / all, st.strandsDropped, st.clustersPushedOut);
        if (options.maxError > 0.0)
            std::fprintf(stderr,
                         "vkhair fit: --max-error %g took %zu clusters (the widest lock spreads "
                         "%.3g)\n",
                         options.maxError, fit->clusters.size(), st.widestSpread);
        std::fprintf(stderr, "vkhair fit: wrote %s\n", o.output.c_str());
    }
    return 0;
}

} // namespace vkh
