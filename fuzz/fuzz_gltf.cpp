// libFuzzer harness: the glTF loader (tinygltf plus vkhair's own checks,
// engine/geometry/gltf_mesh.h) on arbitrary .glb bytes.
#include "engine/geometry/gltf_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    (void)vkh::parseGlb(data, size, "fuzz.glb");
    return 0;
}
