// libFuzzer harness: the scene parser (engine/scene/scene.h) on arbitrary text.
// Every input must give a Scene or an Error; never a crash.
// Mutants come from the document mutator in scene_mutator.cpp, which gets
// past the JSON syntax to the rules behind it.
#include "engine/scene/scene.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto scene = vkh::parseScene(text, "fuzz.json");
    if (scene)
        (void)vkh::sceneToJson(*scene); // and what parses writes back
    return 0;
}
