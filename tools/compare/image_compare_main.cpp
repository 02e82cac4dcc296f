// vkhair-compare: compares an image against a reference under a tolerance
// file, for golden tests. Exit 0 within tolerance, 1 outside (writing a diff
// image), 2 on bad input.
//   vkhair-compare ACTUAL.png REFERENCE.png --tolerance REF.tolerance.json --diff DIFF.png
#include "common/cli_value_names.h"
#include "common/json_doc.h"
#include "engine/reference/cpu_reference.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

using namespace vkh;

int main(int argc, char** argv) {
    std::string actual, reference, tolerancePath, diffPath;
    CLI::App app{"vkhair-compare: compare an image with its reference under a tolerance",
                 "vkhair-compare"};
    app.formatter(std::make_shared<ValueNames>());
    app.add_option("actual", actual, "Image to check (PNG)")->required()->check(CLI::ExistingFile);
    app.add_option("reference", reference, "Reference image (PNG)")->required();
    auto* tol = app.add_option("--tolerance", tolerancePath,
                               "JSON with maxRmse, maxError, maxFailFraction, failThreshold");
    bool likeness = false;
    app.add_flag("--likeness", likeness,
                 "Print how alike the two renders are instead (docs/fitting.md): silhouette IoU "
                 "(alpha > 0.1, dilated a pixel) and RMS of RGB over the pixels either covers; "
                 "EXR for linear premultiplied")
        ->excludes(tol);
    std::string barePath;
    app.add_option("--over-hair", barePath,
                   "With --likeness, also the RMS of RGB over the hair only: the pixels where "
                   "either image differs from this one, the same view rendered without hair "
                   "(e.g. --density-scale 0)");
    app.add_option("--diff", diffPath, "Write a diff image here when outside tolerance");
    try {
        app.parse(argc, argv);
        if (!likeness && tolerancePath.empty())
            throw CLI::RequiredError("--tolerance (or --likeness)");
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    if (likeness) {
        auto a = readImage(actual);
        auto b = readImage(reference);
        if (!a || !b) {
            std::fprintf(stderr, "vkhair-compare: %s\n", (!a ? a : b).error().message.c_str());
            return 2;
        }
        if (a->width != b->width || a->height != b->height) {
            std::fprintf(stderr, "vkhair-compare: the images differ in size (%ux%u, %ux%u)\n",
                         a->width, a->height, b->width, b->height);
            return 2;
        }
        const Likeness l = compareLikeness(*a, *b);
        std::printf("iou %.4f rms %.4f (covered %zu and %zu pixels, %zu either)\n", l.iou, l.rms,
                    l.coveredA, l.coveredB, l.union_);
        if (!barePath.empty()) {
            auto bare = readImage(barePath);
            if (!bare) {
                std::fprintf(stderr, "vkhair-compare: %s\n", bare.error().message.c_str());
                return 2;
            }
            if (bare->width != a->width || bare->height != a->height) {
                std::fprintf(stderr, "vkhair-compare: %s is %ux%u, the images %ux%u\n",
                             barePath.c_str(), bare->width, bare->height, a->width, a->height);
                return 2;
            }
            const RegionRms r = compareOverHair(*a, *b, *bare);
            std::printf("over hair: rms %.4f (%zu pixels), mean actual - reference %+.4f %+.4f "
                        "%+.4f\n",
                        r.rms, r.pixels, r.bias[0], r.bias[1], r.bias[2]);
        }
        return 0;
    }
    auto doc = JsonDoc::load(tolerancePath);
    if (!doc) {
        std::fprintf(stderr, "vkhair-compare: %s\n", doc.error().message.c_str());
        return 2;
    }
    JsonFields f(*doc, doc->root(), "");
    double maxRmse = 0, maxError = 0, maxFail = 0, threshold = 0;
    std::string note;
    Status st = f.number("maxRmse", maxRmse, {0.0, 1.0});
    if (st)
        st = f.number("maxError", maxError, {0.0, 1.0});
    if (st)
        st = f.number("maxFailFraction", maxFail, {0.0, 1.0});
    if (st)
        st = f.number("failThreshold", threshold, {0.0, 1.0});
    if (st)
        st = f.string("note", note);
    if (st)
        st = f.rejectUnknown();
    if (!st) {
        std::fprintf(stderr, "vkhair-compare: %s\n", st.error().message.c_str());
        return 2;
    }
    auto a = readImage(actual);
    auto b = readImage(reference);
    if (!a || !b) {
        std::fprintf(stderr, "vkhair-compare: %s\n", (!a ? a : b).error().message.c_str());
        return 2;
    }
    ImageDiff d = compareImages(*a, *b, threshold);
    bool ok = d.rmse <= maxRmse && d.maxError <= maxError && d.failFraction <= maxFail;
    std::printf("%s: rmse %.5f (max %.5f), largest error %.4f (max %.4f), failing pixels %.4f%% "
                "(max %.4f%%, threshold %.3f): %s\n",
                actual.c_str(), d.rmse, maxRmse, d.maxError, maxError, d.failFraction * 100,
                maxFail * 100, threshold, ok ? "ok" : "OUTSIDE TOLERANCE");
    if (!ok && !diffPath.empty()) {
        if (auto w = writeImage(diffPath, diffImage(*a, *b)); !w)
            std::fprintf(stderr, "vkhair-compare: %s\n", w.error().message.c_str());
        else
            std::printf("diff written to %s\n", diffPath.c_str());
    }
    return ok ? 0 : 1;
}
