#pragma once
// What the commands of `vkhair` share: the two failure exits (1 for bad input
// or failed work, 2 for bad usage, as CLI11's own errors), the check of what
// to draw, a device and renderer opened on it, the frame fitted to the
// device, the statistics printed, and the process's running time.
//
//   auto session = openSession(flags, &settings);   // Result<Session>
//   if (!session) return fail(session.error().message);
#include "common/result.h"
#include "engine/cli/render_flags.h"
#include "engine/hair/hair_renderer.h"
#include "engine/vk/device.h"
#include "texelgen/fuzzy_texture.h"

#include <cstdio>
#include <memory>
#include <string>

namespace vkh {

// Where a session's start-up went, wall seconds: loading the scene (files,
// bakes, growth, the light grid), opening the device and compiling the
// pipelines (beside the loading), and handing the scene to the GPU.
struct StartupTimes {
    double load = 0.0, device = 0.0, upload = 0.0;
};

// A device, the renderer on it with the content loaded, and the first
// texture (the benchmark's fill baseline samples it).
struct Session {
    std::unique_ptr<Device> device;
    std::unique_ptr<HairRenderer> renderer;
    texelgen::FuzzyTexture firstTexture;
    // What was loaded, kept where the command draws it again (a render's
    // frames: flags.frameRange); null otherwise.
    std::shared_ptr<PreparedScene> content;
    StartupTimes startup;
};
// Loads what `flags` names into `settings` and opens a device and renderer
// that can hold it.
Result<Session> openSession(const RenderFlags& flags, RenderSettings* settings);

// "vkhair: MSG" on stderr; returns 1.
int fail(const std::string& msg);
// "vkhair: MSG (see vkhair COMMAND --help)" on stderr; returns 2.
int usage(const std::string& msg, const char* command);
// What to draw, named once: a scene or strand model, or --fzt; the flags
// that only apply to one of them.
Status checkContentFlags(const RenderFlags& flags);
// Whether the frame fits the device. A default antialiasing level that does
// not fit is lowered, with a warning; one the user asked for is an error.
Status fitFrame(const HairRenderer& r, const RenderFlags& flags, RenderSettings& rs);
void printStats(const FrameStats& st, const RenderSettings& r, FILE* f);
// "start-up: scene … ms, device and pipelines … ms (beside it), upload … ms".
void printStartup(const StartupTimes& t, FILE* f);
// Seconds since the process started.
double processSeconds();

} // namespace vkh
