// vkhair-compare: compares an image against a reference, for golden tests
// (under a tolerance file) and for likeness measures (docs/fitting.md). Exit
// 0 within tolerance (or after printing the likeness), 1 outside it (writing
// a diff image when asked), 2 on bad input or any other failure.
//   vkhair-compare ACTUAL.png REFERENCE.png --tolerance REF.tolerance.json --diff DIFF.png
//   vkhair-compare A.exr B.exr --likeness --over-hair BARE.exr
#include "common/cli_value_names.h"
#include "common/json_doc.h"
#include "common/tool_main.h"
#include "engine/reference/cpu_reference.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <optional>

using namespace vkh;

namespace {

constexpr int kOutside = 1;
constexpr int kBadInput = 2;

struct CompareOptions {
    std::string actual, reference;
    std::string tolerancePath; // a golden comparison's tolerance (JSON)
    std::string diffPath;      // where to write the diff image when outside it
    bool likeness = false;     // print IoU and RMS instead
    std::string barePath;      // with likeness: the view without hair, for the RMS over the hair
};

struct Tolerance {
    double maxRmse = 0, maxError = 0, maxFail = 0, threshold = 0;
};

int badInput(const std::string& message) {
    std::fprintf(stderr, "vkhair-compare: %s\n", message.c_str());
    return kBadInput;
}

Result<Tolerance> loadTolerance(const std::string& path) {
    auto doc = JsonDoc::load(path);
    if (!doc)
        return doc.error();
    JsonFields f(*doc, doc->root(), "");
    Tolerance t;
    std::string note;
    VKH_TRY(f.number("maxRmse", t.maxRmse, {0.0, 1.0}));
    VKH_TRY(f.number("maxError", t.maxError, {0.0, 1.0}));
    VKH_TRY(f.number("maxFailFraction", t.maxFail, {0.0, 1.0}));
    VKH_TRY(f.number("failThreshold", t.threshold, {0.0, 1.0}));
    VKH_TRY(f.string("note", note));
    VKH_TRY(f.rejectUnknown());
    return t;
}

// The image at `path`, checked to be as large as `like` (read from likePath).
Result<RgbaImage> readSized(const std::string& path, const RgbaImage& like,
                            const std::string& likePath) {
    auto img = readImage(path);
    if (img && (img->width != like.width || img->height != like.height))
        return makeError("the images differ in size (", likePath, " is ", like.width, "x",
                         like.height, ", ", path, " ", img->width, "x", img->height, ")");
    return img;
}

// Both images, read and checked to be the same size.
Result<std::pair<RgbaImage, RgbaImage>> readPair(const CompareOptions& o) {
    auto a = readImage(o.actual);
    if (!a)
        return a.error();
    auto b = readSized(o.reference, *a, o.actual);
    if (!b)
        return b.error();
    return std::make_pair(std::move(*a), std::move(*b));
}

int printLikeness(const CompareOptions& o) {
    auto pair = readPair(o);
    if (!pair)
        return badInput(pair.error().message);
    const auto& [a, b] = *pair;
    std::optional<RgbaImage> bare;
    if (!o.barePath.empty()) {
        auto read = readSized(o.barePath, a, o.actual);
        if (!read)
            return badInput(read.error().message);
        bare = std::move(*read);
    }
    const Likeness l = compareLikeness(a, b);
    std::printf("iou %.4f rms %.4f (covered %zu and %zu pixels, %zu either)\n", l.iou, l.rms,
                l.coveredA, l.coveredB, l.union_);
    if (bare) {
        const RegionRms r = compareOverHair(a, b, *bare);
        std::printf("over hair: rms %.4f (%zu pixels), mean actual - reference %+.4f %+.4f %+.4f\n",
                    r.rms, r.pixels, r.bias[0], r.bias[1], r.bias[2]);
    }
    return 0;
}

int checkTolerance(const CompareOptions& o) {
    auto tol = loadTolerance(o.tolerancePath);
    if (!tol)
        return badInput(tol.error().message);
    auto pair = readPair(o);
    if (!pair)
        return badInput(pair.error().message);
    const auto& [a, b] = *pair;
    const ImageDiff d = compareImages(a, b, tol->threshold);
    const bool ok =
        d.rmse <= tol->maxRmse && d.maxError <= tol->maxError && d.failFraction <= tol->maxFail;
    std::printf("%s: rmse %.5f (max %.5f), largest error %.4f (max %.4f), failing pixels %.4f%% "
                "(max %.4f%%, threshold %.3f): %s\n",
                o.actual.c_str(), d.rmse, tol->maxRmse, d.maxError, tol->maxError,
                d.failFraction * 100, tol->maxFail * 100, tol->threshold,
                ok ? "ok" : "OUTSIDE TOLERANCE");
    if (!ok && !o.diffPath.empty()) {
        if (auto w = writeImage(o.diffPath, diffImage(a, b)); !w)
            std::fprintf(stderr, "vkhair-compare: %s\n", w.error().message.c_str());
        else
            std::printf("diff written to %s\n", o.diffPath.c_str());
    }
    return ok ? 0 : kOutside;
}

} // namespace

int main(int argc, char** argv) {
    CompareOptions o;
    CLI::App app{"vkhair-compare: compare an image with its reference under a tolerance "
                 "(exit 0 within it, 1 outside, 2 on bad input), or print how alike they are",
                 "vkhair-compare"};
    app.formatter(std::make_shared<ValueNames>());
    app.set_version_flag("--version", std::string("vkhair-compare ") + VKHAIR_VERSION);
    app.add_option("actual", o.actual, "Image to check (PNG, or EXR: linear premultiplied)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("reference", o.reference, "Reference image (PNG or EXR)")
        ->required()
        ->check(CLI::ExistingFile);
    auto* tol = app.add_option("--tolerance", o.tolerancePath,
                               "JSON with maxRmse, maxError, maxFailFraction, failThreshold");
    app.add_flag("--likeness", o.likeness,
                 "Print how alike the two renders are instead (docs/fitting.md): silhouette IoU "
                 "(alpha > 0.1, dilated a pixel) and RMS of RGB over the pixels either covers; "
                 "EXR for linear premultiplied")
        ->excludes(tol);
    app.add_option("--over-hair", o.barePath,
                   "With --likeness, also the RMS of RGB over the hair only: the pixels where "
                   "either image differs from this one, the same view rendered without hair "
                   "(e.g. --density-scale 0)");
    app.add_option("--diff", o.diffPath, "Write a diff image here when outside tolerance");
    try {
        app.parse(argc, argv);
        if (!o.likeness && o.tolerancePath.empty())
            throw CLI::RequiredError("--tolerance (or --likeness)");
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : kBadInput; // --help, --version: 0; bad usage: 2
    }
    return runTool(
        "vkhair-compare", "compare smaller images",
        [&] { return o.likeness ? printLikeness(o) : checkTolerance(o); }, kBadInput);
}
