// `vkhair render SCENE --frames A:B -o out/frame_%04d.png`: the frames of a
// moving scene (its head's motion, the hair simulated: scene_animation.h),
// or a turntable of any scene (--turntable). The simulation runs from the
// motion's first key, so frame A is the same picture whichever range holds
// it; a render farm splits a range into pieces and gets the same frames.
#include "engine/cli/render_frames.h"

#include "engine/cli/cli_common.h"
#include "engine/scene/scene_animation.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <unistd.h>

namespace vkh {

namespace fs = std::filesystem;

namespace {

// "A:B", "A" or "all" (every frame of the motion: `count` of them, 0 when
// the scene has none).
Result<std::pair<int, int>> parseFrameRange(const std::string& text, int count) {
    if (text == "all") {
        if (count <= 0)
            return makeError("--frames all: the scene has no motion to take its frames from; "
                             "give the frames, e.g. --frames 0:47");
        return std::pair{0, count - 1};
    }
    auto number = [&](const std::string& t) -> Result<int> {
        if (t.empty() || t.size() > 7 || t.find_first_not_of("0123456789") != std::string::npos)
            return makeError("--frames '", text,
                             "': expected A:B (frame numbers from 0), A, or all");
        return std::stoi(t);
    };
    const size_t colon = text.find(':');
    auto a = number(text.substr(0, colon));
    if (!a)
        return a.error();
    auto b = colon == std::string::npos ? a : number(text.substr(colon + 1));
    if (!b)
        return b.error();
    if (*b < *a)
        return makeError("--frames ", text, ": the last frame comes before the first");
    return std::pair{*a, *b};
}

} // namespace

Result<std::string> framePath(const std::string& pattern, int frame) {
    // One %d or %0Nd (N ≤ 9), as Blender's and ffmpeg's patterns have it.
    const size_t at = pattern.find('%');
    if (at == std::string::npos)
        return makeError("-o ", pattern,
                         ": give the frame number's place, e.g. -o out/frame_%04d.png");
    size_t end = at + 1;
    int width = 0;
    if (end < pattern.size() && pattern[end] == '0' && end + 1 < pattern.size() &&
        std::isdigit(static_cast<unsigned char>(pattern[end + 1])))
        width = pattern[end + 1] - '0', end += 2;
    if (end >= pattern.size() || pattern[end] != 'd' ||
        pattern.find('%', end + 1) != std::string::npos)
        return makeError("-o ", pattern,
                         ": expected one %d or %0Nd for the frame number (N a digit), e.g. "
                         "out/frame_%04d.png");
    std::string n = std::to_string(frame);
    if (int(n.size()) < width)
        n = std::string(size_t(width) - n.size(), '0') + n;
    return pattern.substr(0, at) + n + pattern.substr(end + 1);
}

int runRenderFrames(const RenderFlags& s, RenderSettings rs) {
    if (!s.reference.empty())
        return usage("--frames renders scenes on the GPU; --reference renders one still", "render");
    if (!s.fzt.empty())
        return usage("--frames renders scenes; a bare texture has no motion (use --turntable "
                     "with a scene)",
                     "render");
    // One frame (--frames N) may go to a plain file name; a range needs
    // the frame number's place in it.
    const bool single = s.frameRange.find(':') == std::string::npos && s.frameRange != "all";
    const bool plain = s.output.find('%') == std::string::npos;
    auto pathOf = [&](int frame) {
        return single && plain ? Result<std::string>(s.output) : framePath(s.output, frame);
    };
    auto firstPath = pathOf(0);
    if (!firstPath)
        return usage(firstPath.error().message, "render");
    // The output folder first, before minutes of simulation.
    const fs::path folder = fs::path(*firstPath).parent_path();
    std::error_code ec;
    if (!folder.empty() && !fs::exists(folder, ec))
        fs::create_directories(folder, ec);
    if (ec || (!folder.empty() && !fs::is_directory(folder)))
        return fail("cannot make the output folder " + folder.string() + ": " +
                    (ec ? ec.message() : "a file of that name is in the way"));
    if (::access(folder.empty() ? "." : folder.c_str(), W_OK) != 0)
        return fail("the output folder " + (folder.empty() ? std::string(".") : folder.string()) +
                    " is not writable");

    auto session = openSession(s, &rs);
    if (!session)
        return fail(session.error().message);
    const PreparedScene& rest = *session->content;
    std::unique_ptr<SceneAnimation> anim;
    if (rest.motion) {
        auto a = SceneAnimation::create(rest);
        if (!a)
            return fail(s.scene + ": " + a.error().message);
        anim = std::move(*a);
    } else if (!s.turntable) {
        return usage(s.scene +
                         " has no motion: give its head node a 'motion' (docs/scene-format.md, "
                         "\"motion\"), or add --turntable to orbit the camera round it",
                     "render");
    }
    auto range = parseFrameRange(s.frameRange, anim ? anim->frameCount() : 0);
    if (!range)
        return usage(range.error().message, "render");
    const auto [first, last] = *range;
    if (anim && last >= anim->frameCount())
        std::fprintf(stderr,
                     "vkhair: note: the motion ends at frame %d (%.2f s); later frames hold its "
                     "last pose while the hair settles\n",
                     anim->frameCount() - 1, anim->motion().end());
    if (auto fits = fitFrame(*session->renderer, s, rs); !fits)
        return fail(fits.error().message);
    HairRenderer& r = *session->renderer;
    const Camera camera = rs.camera;
    const int count = last - first + 1;
    for (int f = first; f <= last; ++f) {
        const PreparedScene* frame = &rest;
        if (anim) {
            frame = &anim->frame(f);
            r.setClusters(frame->rings);
            r.moveMeshes(frame->meshes);
            r.setShells(frame->shellVertices);
            r.setShadowVolume(&frame->shadows, frame->settings.lights);
            rs.boundsMin = frame->settings.boundsMin, rs.boundsMax = frame->settings.boundsMax;
        }
        if (s.turntable) {
            // One whole turn about the vertical through the target over the
            // frames asked for, frame `first` where the camera stands.
            const double turn = 2.0 * M_PI * double(f - first) / double(count);
            const glm::dmat4 spin = glm::rotate(glm::dmat4(1.0), turn, glm::dvec3(camera.up));
            rs.camera.eye =
                camera.target +
                glm::vec3(spin * glm::dvec4(glm::dvec3(camera.eye - camera.target), 0.0));
        }
        const std::string path = *pathOf(f);
        FrameStats st;
        RgbaImage img = r.render(rs, VolumePlacement::standing(), &st);
        if (auto w = writeImage(path, img); !w)
            return fail(w.error().message);
        if (!s.quiet)
            std::fprintf(
                stderr, "vkhair: frame %d (%d of %d%s) %s, %.1f s\n", f, f - first + 1, count,
                anim ? (", t = " + std::to_string(anim->timeOf(f)).substr(0, 5) + " s").c_str()
                     : "",
                path.c_str(), processSeconds());
    }
    if (s.validate && session->device->validationMessages() > 0)
        return fail(std::to_string(session->device->validationMessages()) + " validation messages");
    return 0;
}

} // namespace vkh
