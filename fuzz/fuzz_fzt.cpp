// libFuzzer harness: the .fzt reader (texelgen/fzt_file.h) on arbitrary bytes.
#include "texelgen/fzt_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    (void)vkh::texelgen::parseFzt(data, size, "fuzz.fzt");
    return 0;
}
