// fzt-bake: bakes 3D fuzzy textures (.fzt) from seed strands. Parses flags into
// Settings, calls the texelgen library, returns an exit code.
#include "common/atomic_file.h"
#include "common/cli_checks.h"
#include "common/cli_value_names.h"
#include "common/json_doc.h"
#include "common/tool_main.h"
#include "interchange/lock_fit.h"
#include "interchange/vdb_export.h"
#include "texelgen/baker.h"
#include "texelgen/fzt_file.h"
#include "texelgen/preview.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <zlib.h>

using namespace vkh;
using namespace vkh::texelgen;

namespace {

struct Settings {
    std::string recipePath;
    std::string preset;
    std::string output;
    std::string resolution;
    std::optional<uint64_t> seed;
    std::optional<double> poissonDistance;
    std::string rootMode;
    std::optional<uint32_t> clusters;
    std::optional<double> tension;
    std::optional<double> opacity;
    std::string filter;
    std::optional<double> sigma;
    int threads = 0;
    std::string strandsPath;
    std::string strandsFrom; // a .hair or .data model
    std::string lockStrands; // FIRST:COUNT
    std::string lockNear;    // X,Y,Z
    double lockRadius = 0.0;
    std::string dumpStrandsPath;
    std::string vdbPath;
    std::string infoPath;
    bool json = false;
    std::string previewPath;
    std::string previewAxis = "y";
    bool quiet = false;
};

Result<std::array<uint32_t, 3>> parseResolutionFlag(const std::string& s) {
    std::array<uint32_t, 3> r{};
    unsigned a = 0, b = 0, c = 0;
    char tail = 0;
    int n = std::sscanf(s.c_str(), "%ux%ux%u%c", &a, &b, &c, &tail);
    if (n == 1 && s.find('x') == std::string::npos)
        r = {a, a, a};
    else if (n == 3)
        r = {a, b, c};
    else
        return makeError("--resolution: expected N or NXxNYxNZ (e.g. 64 or 64x64x128), got '", s,
                         "'");
    for (uint32_t v : r)
        if (v < 1 || v > kMaxResolution)
            return makeError("--resolution: each size must be in [1, 512], got '", s, "'");
    return r;
}

Status applyOverrides(const Settings& s, BakeRecipe& r) {
    if (!s.resolution.empty()) {
        auto res = parseResolutionFlag(s.resolution);
        if (!res)
            return res.error();
        r.resolution = *res;
    }
    if (s.seed)
        r.seed = *s.seed;
    if (s.poissonDistance)
        r.roots.minDistance = *s.poissonDistance;
    if (s.rootMode == "darts")
        r.roots.mode = PoissonMode::kDarts;
    else if (s.rootMode == "maximal")
        r.roots.mode = PoissonMode::kMaximal;
    if (s.clusters)
        r.clusters = *s.clusters;
    if (s.tension)
        for (auto& seed : r.seeds)
            seed.tension = *s.tension;
    if (s.opacity)
        r.opacity = *s.opacity;
    if (s.filter == "none")
        r.filter = FilterKind::kNone;
    else if (s.filter == "gaussian")
        r.filter = FilterKind::kGaussian;
    if (s.sigma)
        r.sigma = *s.sigma;
    return validateRecipe(r, "fzt-bake");
}

int printInfo(const Settings& s) {
    auto t = readFzt(s.infoPath);
    if (!t) {
        std::cerr << "fzt-bake: " << t.error().message << "\n";
        return 1;
    }
    TextureStats st = computeStats(*t);
    FztLayout l = fztLayout(t->nx, t->ny, t->nz, t->provenance.size());
    Json::Value prov;
    if (auto doc = JsonDoc::parse(t->provenance, s.infoPath + " (provenance)"))
        prov = doc->root();
    if (s.json) {
        Json::Value j(Json::objectValue);
        j["file"] = s.infoPath;
        j["bytes"] = Json::UInt64(l.fileBytes);
        j["version"] = kFztVersion;
        Json::Value res(Json::arrayValue);
        res.append(t->nx), res.append(t->ny), res.append(t->nz);
        j["resolution"] = res;
        j["densityFormat"] = "R16_SFLOAT";
        j["densityOffset"] = Json::UInt64(l.densityOffset);
        j["tangentFormat"] = "R8G8B8A8_SNORM";
        j["tangentOffset"] = Json::UInt64(l.tangentOffset);
        j["checksums"] = "ok";
        j["cells"] = Json::UInt64(st.cells);
        j["nonEmptyCells"] = Json::UInt64(st.nonEmptyCells);
        j["totalDensity"] = st.totalDensity;
        j["maxDensity"] = st.maxDensity;
        j["meanDensityNonEmpty"] = st.meanDensityNonEmpty;
        j["meanCoherence"] = st.meanCoherence;
        j["provenance"] = prov;
        std::cout << jsonToPrettyString(j) << "\n";
        return 0;
    }
    std::printf("file         %s (%llu bytes)\n", s.infoPath.c_str(),
                (unsigned long long)l.fileBytes);
    std::printf("version      %u\n", kFztVersion);
    std::printf("resolution   %u x %u x %u\n", t->nx, t->ny, t->nz);
    std::printf("density      R16_SFLOAT at byte %llu\n", (unsigned long long)l.densityOffset);
    std::printf("tangent      R8G8B8A8_SNORM at byte %llu\n", (unsigned long long)l.tangentOffset);
    std::printf("checksums    ok\n");
    std::printf("cells        %llu, non-empty %llu (%.1f%%)\n", (unsigned long long)st.cells,
                (unsigned long long)st.nonEmptyCells,
                st.cells ? 100.0 * double(st.nonEmptyCells) / double(st.cells) : 0.0);
    std::printf("density      total %.4g, max %.4g, mean over non-empty %.4g\n", st.totalDensity,
                st.maxDensity, st.meanDensityNonEmpty);
    std::printf("coherence    mean %.3f over non-empty cells\n", st.meanCoherence);
    std::printf("provenance   %s\n", t->provenance.c_str());
    return 0;
}

struct FittedLock {
    LockFit fit;
    Json::Value provenance;
};

// --strands-from: the model read, the lock chosen and fitted into the cube.
Result<FittedLock> lockFromModel(const Settings& s, const BakeRecipe& recipe) {
    auto model = readStrandFile(s.strandsFrom);
    if (!model)
        return model.error();
    LockSelection sel;
    if (!s.lockStrands.empty()) {
        unsigned long long first = 0, count = 0;
        char tail = 0;
        // Digits only: sscanf's %llu would take "-1" as 2⁶⁴ − 1.
        const bool digits = s.lockStrands.find_first_not_of("0123456789:") == std::string::npos;
        if (!digits ||
            std::sscanf(s.lockStrands.c_str(), "%llu:%llu%c", &first, &count, &tail) != 2 ||
            count == 0)
            return makeError("--lock-strands: expected FIRST:COUNT, two whole numbers, COUNT at "
                             "least 1 (e.g. 0:200), got '",
                             s.lockStrands, "'");
        // The range must lie in the model: a range clamped to fit would bake
        // some other lock than the one asked for, and say nothing.
        const size_t strands = model->strands();
        if (first >= strands || count > strands - first)
            return makeError("--lock-strands ", s.lockStrands, ": ", s.strandsFrom, " has ",
                             strands, " strands (0 … ", strands - 1,
                             "), so FIRST:COUNT must lie "
                             "within them");
        sel.first = size_t(first);
        sel.count = size_t(count);
    }
    if (!s.lockNear.empty()) {
        glm::vec3 p;
        char tail = 0;
        if (std::sscanf(s.lockNear.c_str(), "%f,%f,%f%c", &p.x, &p.y, &p.z, &tail) != 3 ||
            !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return makeError("--lock-near: expected X,Y,Z, got '", s.lockNear, "'");
        if (!(s.lockRadius > 0.0))
            return makeError("--lock-near needs --lock-radius above 0");
        sel.near = p;
        sel.radius = float(s.lockRadius);
    }
    auto fit = fitLock(*model, sel, recipe.seeds.front().tension, recipe.opacity);
    if (!fit)
        return makeError(s.strandsFrom, ": ", fit.error().message);
    auto bytes = readFileText(s.strandsFrom);
    if (!bytes)
        return bytes.error();
    Json::Value prov(Json::objectValue);
    prov["generator"] = "fzt-bake";
    prov["strandsFrom"] = std::filesystem::path(s.strandsFrom).filename().string();
    prov["strandsCrc32"] =
        Json::UInt(crc32(0, reinterpret_cast<const Bytef*>(bytes->data()), uInt(bytes->size())));
    prov["lockStrands"] = s.lockStrands;
    prov["lockNear"] = s.lockNear;
    prov["lockRadius"] = s.lockRadius;
    prov["strands"] = Json::UInt64(fit->chosen);
    return FittedLock{std::move(*fit), prov};
}

int run(const Settings& s) {
    if (!s.infoPath.empty())
        return printInfo(s);
    auto fail = [](const std::string& msg) {
        std::cerr << "fzt-bake: " << withoutTemporaryNames(msg) << "\n";
        return 1;
    };
    // Flags that cannot go together, or nothing asked for: bad usage (2).
    auto usage = [](const std::string& msg) {
        std::cerr << "fzt-bake: " << msg << " (see fzt-bake --help)\n";
        return 2;
    };
    if (s.output.empty() && s.previewPath.empty() && s.dumpStrandsPath.empty() && s.vdbPath.empty())
        return usage("nothing to do: give -o OUT.fzt, --preview OUT.png, --vdb OUT.vdb or "
                     "--dump-strands FILE");
    if (!s.recipePath.empty() && !s.preset.empty())
        return usage("give a recipe file or --preset, not both");
    if (!s.strandsPath.empty() && !s.strandsFrom.empty())
        return usage("give --strands or --strands-from, not both");
    if (s.strandsFrom.empty() && (!s.lockStrands.empty() || !s.lockNear.empty()))
        return usage("--lock-strands and --lock-near choose strands of --strands-from");
    if (s.lockRadius != 0.0 && s.lockNear.empty())
        return usage("--lock-radius goes with --lock-near X,Y,Z (the strands rooted within "
                     "that distance of the point)");

    Result<BakeRecipe> recipe = s.recipePath.empty()
                                    ? presetRecipe(s.preset.empty() ? "curly" : s.preset)
                                    : loadRecipe(s.recipePath);
    if (!recipe)
        return fail(recipe.error().message);
    if (auto st = applyOverrides(s, *recipe); !st)
        return fail(st.error().message);

    BakeOptions opt;
    opt.threads = s.threads;
    opt.progress = !s.quiet;
    auto t0 = std::chrono::steady_clock::now();
    BakeResult result;
    bool bake = !s.output.empty() || !s.previewPath.empty() || !s.vdbPath.empty();
    if (!s.strandsFrom.empty()) {
        auto lock = lockFromModel(s, *recipe);
        if (!lock)
            return fail(lock.error().message);
        if (!s.quiet)
            std::fprintf(stderr,
                         "fzt-bake: %zu strands of %s in the lock; its axis (%.3g, %.3g, %.3g), "
                         "%.4g long, is the cube's height\n",
                         lock->fit.chosen, s.strandsFrom.c_str(), lock->fit.axis.x,
                         lock->fit.axis.y, lock->fit.axis.z, lock->fit.length);
        Json::Value res(Json::arrayValue);
        for (uint32_t n : recipe->resolution)
            res.append(n);
        lock->provenance["resolution"] = res;
        lock->provenance["filter"] = filterName(recipe->filter);
        lock->provenance["sigma"] = recipe->sigma;
        if (bake)
            result =
                bakeStrands({recipe->resolution[0], recipe->resolution[1], recipe->resolution[2]},
                            std::move(lock->fit.strands), {recipe->filter, recipe->sigma},
                            jsonToCompactString(lock->provenance), opt);
        else
            result.strands = std::move(lock->fit.strands);
    } else if (!s.strandsPath.empty()) {
        auto strands = loadStrands(s.strandsPath, recipe->seeds.front().tension, recipe->opacity);
        if (!strands)
            return fail(strands.error().message);
        auto text = readFileText(s.strandsPath);
        Json::Value prov(Json::objectValue);
        prov["generator"] = "fzt-bake";
        prov["strandsFile"] = std::filesystem::path(s.strandsPath).filename().string();
        prov["strandsCrc32"] =
            Json::UInt(crc32(0, reinterpret_cast<const Bytef*>(text->data()), uInt(text->size())));
        Json::Value res(Json::arrayValue);
        for (uint32_t n : recipe->resolution)
            res.append(n);
        prov["resolution"] = res;
        prov["filter"] = filterName(recipe->filter);
        prov["sigma"] = recipe->sigma;
        result = bakeStrands({recipe->resolution[0], recipe->resolution[1], recipe->resolution[2]},
                             std::move(*strands), {recipe->filter, recipe->sigma},
                             jsonToCompactString(prov), opt);
    } else if (bake) {
        result = bakeRecipe(*recipe, opt);
    } else {
        result.strands = growStrands(*recipe);
    }
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // Everything goes to temporary files first; only when all succeeded are
    // they moved into place, so a failure leaves no partial output.
    std::vector<AtomicOutput> outs;
    if (!s.output.empty()) {
        outs.emplace_back(s.output);
        if (auto st = writeFileAtomic(outs.back().tempPath(), serializeFzt(result.texture)); !st)
            return fail(st.error().message);
    }
    if (!s.previewPath.empty()) {
        int axis = s.previewAxis == "x" ? 0 : (s.previewAxis == "z" ? 2 : 1);
        outs.emplace_back(s.previewPath);
        if (auto st = writePreview(outs.back().tempPath(), result.texture, axis); !st)
            return fail(st.error().message);
    }
    if (!s.vdbPath.empty()) {
        outs.emplace_back(s.vdbPath);
        if (auto st = writeTextureVdb(outs.back().tempPath(), result.texture, glm::dmat4(1.0)); !st)
            return fail(st.error().message);
    }
    if (!s.dumpStrandsPath.empty()) {
        outs.emplace_back(s.dumpStrandsPath);
        if (auto st = saveStrands(outs.back().tempPath(), result.strands); !st)
            return fail(st.error().message);
    }
    for (auto& o : outs)
        if (auto st = o.commit(); !st)
            return fail(st.error().message);
    if (!s.quiet) {
        const auto& t = result.texture;
        std::fprintf(stderr, "fzt-bake: %zu strands", result.strands.size());
        if (bake)
            std::fprintf(stderr, ", %ux%ux%u, %zu cell visits, %.3f s", t.nx, t.ny, t.nz,
                         result.stats.visits, secs);
        for (auto& o : outs)
            std::fprintf(stderr, "; wrote %s", o.finalPath().c_str());
        std::fprintf(stderr, "\n");
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    Settings s;
    CLI::App app{"fzt-bake: bake a 3D fuzzy texture (.fzt) from seed hair strands.\n"
                 "  fzt-bake RECIPE.json -o OUT.fzt\n"
                 "  fzt-bake --preset curly -o OUT.fzt --preview OUT.png\n"
                 "  fzt-bake --info OUT.fzt [--json]\n"
                 "Recipe format: docs/recipe-format.md; file format: docs/fzt-format.md.\n"
                 "Exit status: 0 success, 1 bad input or failed work, 2 bad usage.",
                 "fzt-bake"};
    app.formatter(std::make_shared<ValueNames>());
    app.set_version_flag("--version", std::string("fzt-bake ") + VKHAIR_VERSION);
    app.add_option("recipe", s.recipePath, "Bake recipe (JSON)")->check(CLI::ExistingFile);
    app.add_option("-o,--output", s.output, "Write the fuzzy texture here (.fzt)");
    std::string presets;
    for (const auto& p : presetNames())
        presets += (presets.empty() ? "" : ", ") + p;
    app.add_option("--preset", s.preset,
                   "Use a built-in seed strand: " + presets + " (default curly)")
        ->check(CLI::IsMember(presetNames()));
    // Defaults come from the recipe structs, so the help cannot drift from
    // what a bake does; a flag given overrides the recipe's field.
    const BakeRecipe d;
    const SeedStrand ds;
    auto num = [](double v) { return formatNumber(v); };
    auto recipeElse = [](const std::string& v) {
        return " (default: the recipe's, else " + v + ")";
    };
    app.add_option("--resolution", s.resolution,
                   "Cells per axis: N or NXxNYxNZ, each 1..512" +
                       recipeElse(std::to_string(d.resolution[0])));
    app.add_option("--seed", s.seed, "Random seed, 0 or more" + recipeElse(std::to_string(d.seed)))
        ->check(zeroOrMore());
    app.add_option("--poisson-distance", s.poissonDistance,
                   "Minimum distance between roots, unit-cube units (the cube is 1 wide), in "
                   "[0.002, 1]" +
                       recipeElse(num(d.roots.minDistance)))
        ->check(CLI::Range(0.002, 1.0));
    app.add_option("--root-mode", s.rootMode,
                   "Root placement: darts (thesis) or maximal" + recipeElse("darts"))
        ->check(CLI::IsMember({"darts", "maximal"}));
    app.add_option("--clusters", s.clusters,
                   "Self-similar clusters, 0 to 4096 (0: no clustering; default: the recipe's, "
                   "else " +
                       std::to_string(d.clusters) + ")")
        ->check(CLI::Range(0u, 4096u));
    app.add_option("--tension", s.tension,
                   "Cardinal spline tension for every seed, in [-1, 1] (default: each seed's, "
                   "else " +
                       num(ds.tension) + ")")
        ->check(CLI::Range(-1.0, 1.0));
    app.add_option("--opacity", s.opacity,
                   "Opacity each strand adds to a cell, in (0, 1]" + recipeElse(num(d.opacity)))
        ->check(CLI::Range(1e-9, 1.0));
    app.add_option("--filter", s.filter,
                   "Antialiasing: gaussian (3x3x3) or none" + recipeElse("gaussian"))
        ->check(CLI::IsMember({"none", "gaussian"}));
    app.add_option("--sigma", s.sigma,
                   "Gaussian sigma, cells, in (0, 4]" + recipeElse(num(d.sigma)))
        ->check(CLI::Range(1e-6, 4.0));
    app.add_option("--threads", s.threads, "Worker threads, 0 to 256 (default 0: all cores)")
        ->check(CLI::Range(0, 256));
    app.add_option("--strands", s.strandsPath, "Bake these strands (JSON) instead of growing any")
        ->check(CLI::ExistingFile);
    app.add_option("--strands-from", s.strandsFrom,
                   "Bake a lock of real strands from a .hair (cyHair) or .data (USC-HairSalon) "
                   "model, fitted into the unit cube (its axis, root to tip, becomes +z)")
        ->check(CLI::ExistingFile);
    app.add_option("--lock-strands", s.lockStrands,
                   "With --strands-from: strands FIRST:COUNT of the model (default: all)");
    app.add_option("--lock-near", s.lockNear,
                   "With --strands-from: strands whose root is within --lock-radius of X,Y,Z "
                   "(model units; default: any)");
    app.add_option("--lock-radius", s.lockRadius,
                   "With --lock-near: the radius, model units (default 0: give one)")
        ->check(moreThanZero());
    app.add_option("--dump-strands", s.dumpStrandsPath,
                   "Write the strands baked (grown, or fitted from --strands-from) as JSON");
    CLI::Option* info = app.add_option("--info", s.infoPath,
                                       "Print a .fzt file's header and statistics, then exit");
    app.add_flag("--json", s.json, "With --info: print JSON")->needs(info);
    app.add_option("--vdb", s.vdbPath,
                   "Also write the texture as OpenVDB: a float grid 'density' and a vec3s grid "
                   "'tangent' over the unit cube (Blender: a Volume object; README)");
    app.add_option("--preview", s.previewPath,
                   "Write a PNG: density projected along an axis, and the middle slice");
    app.add_option("--preview-axis", s.previewAxis,
                   "Projection axis for --preview: x, y or z (default y)")
        ->check(CLI::IsMember({"x", "y", "z"}));
    app.add_flag("-q,--quiet", s.quiet, "No progress or summary on stderr");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2; // --help, --version: 0; bad usage: 2
    }
    return runTool("fzt-bake", "lower --resolution, or bake a model with fewer strands",
                   [&] { return run(s); });
}
