#include "common/png_file.h"

#include "common/atomic_file.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stb_image.h>
#include <stb_image_write.h>

namespace vkh {

namespace {

void appendBytes(void* context, void* data, int size) {
    auto* out = static_cast<std::vector<uint8_t>*>(context);
    const auto* bytes = static_cast<const uint8_t*>(data);
    out->insert(out->end(), bytes, bytes + size);
}

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};

} // namespace

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

Status writePng(const std::string& path, uint32_t width, uint32_t height, int channels,
                std::span<const uint8_t> pixels) {
    if (channels < 1 || channels > 4 || width == 0 || height == 0 ||
        pixels.size() != size_t(width) * height * size_t(channels))
        return makeError(path, ": cannot write a PNG of ", width, "x", height, "x", channels,
                         " from ", pixels.size(), " bytes");
    // Encoded in memory, then written atomically: a failed write leaves nothing.
    std::vector<uint8_t> bytes;
    if (!stbi_write_png_to_func(appendBytes, &bytes, int(width), int(height), channels,
                                pixels.data(), int(width) * channels))
        return makeError(path, ": encoding the PNG failed");
    return writeFileAtomic(path, bytes);
}

Result<Png8> readPng(const std::string& path) {
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
    if (!file)
        return makeError(path, ": cannot read image: ", std::strerror(errno));
    // The signature and the IHDR chunk's size first, so a file that claims a
    // huge image allocates nothing (stb would refuse it only as "unknown").
    static constexpr uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    uint8_t head[24] = {};
    const size_t got = std::fread(head, 1, sizeof head, file.get());
    if (got < 8 || std::memcmp(head, kSignature, 8) != 0)
        return makeError(path, ": not a PNG file (byte 0: no PNG signature); vkhair reads PNG "
                               "and EXR images");
    if (got < 24 || std::memcmp(head + 12, "IHDR", 4) != 0)
        return makeError(path, ": byte 8: the PNG has no IHDR header (a cut or broken file)");
    auto bigEndian = [&](int at) {
        return uint32_t(head[at]) << 24 | uint32_t(head[at + 1]) << 16 |
               uint32_t(head[at + 2]) << 8 | uint32_t(head[at + 3]);
    };
    const uint32_t w = bigEndian(16), h = bigEndian(20);
    if (w == 0 || h == 0 || uint64_t(w) * h > kMaxImagePixels)
        return makeError(path, ": byte 16: a ", w, "x", h,
                         " PNG is larger than vkhair reads (at most ", kMaxImagePixels, " pixels)");
    std::rewind(file.get());
    int dw = 0, dh = 0, channels = 0;
    uint8_t* data = stbi_load_from_file(file.get(), &dw, &dh, &channels, 4);
    if (!data)
        // (stb leaves no reason for some broken files: a null string.)
        return makeError(path, ": cannot decode the PNG (",
                         stbi_failure_reason() ? stbi_failure_reason() : "no reason given",
                         "): the file is corrupt or cut short");
    Png8 png;
    png.width = uint32_t(dw);
    png.height = uint32_t(dh);
    png.rgba.assign(data, data + size_t(dw) * size_t(dh) * 4);
    stbi_image_free(data);
    return png;
}

} // namespace vkh
