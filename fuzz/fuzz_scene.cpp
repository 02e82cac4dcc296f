// libFuzzer harness: the scene parser (engine/scene/scene.h) on arbitrary text.
// Every input must give a Scene or an Error; never a crash.
// Mutants come from the document mutator in scene_mutator.cpp, which gets
// past the JSON syntax to the rules behind it.
#include "engine/scene/scene.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <json/json.h>
#include <sstream>
#include <string>

namespace {

// With VKHAIR_FUZZ_STATS set, how many inputs got past the parser, printed at
// exit: what the mutator is for (docs/robustness.md has the figures).
struct ParseStats {
    const bool on = std::getenv("VKHAIR_FUZZ_STATS") != nullptr;
    uint64_t inputs = 0, syntax = 0, scenes = 0;
    ~ParseStats() {
        if (on && inputs > 0)
            std::fprintf(stderr,
                         "fuzz_scene: of %llu inputs, %.1f%% failed in the JSON syntax, %.1f%% "
                         "parsed as scenes\n",
                         (unsigned long long)inputs, 100.0 * double(syntax) / double(inputs),
                         100.0 * double(scenes) / double(inputs));
    }
} stats;

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto scene = vkh::parseScene(text, "fuzz.json");
    ++stats.inputs;
    if (stats.on && !scene) {
        Json::Value doc;
        Json::CharReaderBuilder b;
        b["allowComments"] = true;
        std::string errors;
        std::istringstream in(text);
        try {
            stats.syntax += !Json::parseFromStream(b, in, &doc, &errors);
        } catch (const std::exception&) {
            ++stats.syntax;
        }
    }
    if (scene) {
        ++stats.scenes;
        (void)vkh::sceneToJson(*scene); // and what parses writes back
    }
    return 0;
}
