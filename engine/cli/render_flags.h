#pragma once
// The flags `vkhair render`, `bench` and `view` share, parsed by CLI11 into
// RenderFlags, then checked and turned into RenderSettings (errors name the
// flag and the value), merged over a scene's own settings (what is given
// overrides), and the content to draw loaded: a scene or a bare texture.
//
//   RenderFlags f;  addRenderOptions(app.add_subcommand("render", ...), f);
//   app.parse(argc, argv);  f.given = namesOfGivenOptions(...);
//   auto settings = toRenderSettings(f);               // Result
//   auto content = loadContent(f, *settings);          // Result<PreparedScene>
#include "common/result.h"
#include "engine/frame/render_settings.h"
#include "engine/scene/scene_setup.h"

#include <set>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace vkh {

struct RenderFlags {
    std::string scene;
    std::string fzt;
    std::set<std::string> given; // flags given on the command line (they override a scene)
    std::string output;
    std::string size = "512x512";
    uint32_t antialias = 2;
    float azimuth = 30.0f, elevation = 20.0f, distance = 2.2f;
    std::string eye, target = "0,0,0", up = "0,1,0";
    float fov = 40.0f;
    std::vector<std::string> lights;
    std::string hairColor;
    // Shading's own defaults; applied where given (`given`), as every flag.
    float ambient = Shading{}.ambient, kd = Shading{}.kd, ks = Shading{}.ks,
          exponent = Shading{}.exponent, densityScale = Shading{}.densityScale;
    std::string hairModel;
    float lobeShift = -7.0f, lobeWidth = 8.0f, transmission = 0.5f;
    float sliceSpacing = 1.0f;
    float alphaCutoff = 1.0f / 1024.0f;
    float meshLodPixels = 0.5f; // RenderSettings keeps 0 (the full mesh) for the library's callers
    float strandLodPixels = 0.5f; // RenderSettings keeps 0 (every strand) for the library's callers
    // Clusters whose texture cells cover more than this many pixels are drawn
    // as their texture's strands (engine/scene/close_up_strands.h); 0: never.
    float clusterStrandPixels = 2.0f;
    double nodePoolMiB = 128;
    std::string background = "transparent";
    bool stats = false, json = false, validate = false, quiet = false;
    std::string device;
    int repeat = 5;
    int frames = 0;
    float spin = 0.0f;
    int spinFrames = -1;
    std::string resizeTo;
    std::string screenshot;
    float sliceDegrees = 5.0f;
    float slicePixels = 4.0f;
    float spanPixels = 0.0f;
    uint32_t mergeSlices = 4;
    std::string shadows = "on";
    uint32_t shadowResolution = 64;
    std::string reference;    // "", "slices" or "fine"
    double strandWidth = 0.0; // a strand model's strands (0: the file's, or from its extent)
    std::string compare;      // view: a second scene, C switches to it
    int switchAtFrame = -1;   // view, scripted: switch once after this many frames
    std::string frameRange;   // render: "A:B", "A" or "all" (render_frames.cpp)
    bool turntable = false;   // render: the camera orbits once over the frames
    bool play = false;        // view: start with the scene's motion playing
};

// "WxH", each side in 1..16384.
Result<std::pair<uint32_t, uint32_t>> parseSize(const std::string& flag, const std::string& text);

void addRenderOptions(CLI::App* command, RenderFlags& flags);
Result<RenderSettings> toRenderSettings(const RenderFlags& flags);
// Scene values first, then whatever the command line names explicitly.
Result<RenderSettings> mergeSceneSettings(const RenderFlags& flags, RenderSettings scene);
// A scene (its settings merged with the flags) or a bare texture, with its
// light through hair when the settings ask for it — a scene's only with
// `sceneShadows` (false: the caller builds it, sceneLight, as openSession
// does beside the upload).
Result<PreparedScene> loadContent(const RenderFlags& flags, const RenderSettings& settings,
                                  bool sceneShadows = true);
// A prepared scene's light through hair, as its settings ask for it (none
// when they turn it off).
ShadowVolume sceneLight(const PreparedScene& scene);

} // namespace vkh
