// libFuzzer harness: the image readers (engine/frame/rgba_image.h readImage:
// PNG through stb_image, EXR through OpenEXR) on arbitrary bytes. They read
// files, so each input is written to a scratch file first; its first byte
// picks the extension (even: .png, odd: .exr), the rest is the file. What a
// read accepts must be as large as its header says.
#include "engine/frame/rgba_image.h"

#include <cstdio>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0)
        return 0;
    static const std::string base = "/tmp/vkhair-fuzz-image-" + std::to_string(getpid());
    const std::string path = base + (data[0] & 1 ? ".exr" : ".png");
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data + 1, 1, size - 1, f);
        std::fclose(f);
    } else {
        return 0;
    }
    if (auto img = vkh::readImage(path)) {
        if (img->pixels.size() != size_t(img->width) * img->height)
            __builtin_trap();
    }
    std::remove(path.c_str());
    return 0;
}
