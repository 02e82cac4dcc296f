// libFuzzer harness: bake recipes and strand files (texelgen/recipe.h,
// texelgen/strand_growth.h) on arbitrary text. The first byte picks which.
#include "texelgen/recipe.h"
#include "texelgen/strand_growth.h"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0)
        return 0;
    const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
    if (data[0] & 1)
        (void)vkh::texelgen::parseStrands(text, "fuzz.json", 0.0, 1.0);
    else
        (void)vkh::texelgen::parseRecipe(text, "fuzz.json");
    return 0;
}
