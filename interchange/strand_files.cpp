#include "interchange/strand_files.h"

#include "common/atomic_file.h"
#include "common/check.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace vkh {

std::vector<size_t> StrandModel::firstPoints() const {
    std::vector<size_t> first(counts.size());
    size_t at = 0;
    for (size_t i = 0; i < counts.size(); ++i) {
        first[i] = at;
        at += counts[i];
    }
    return first;
}

namespace {

// Little-endian writing and bounds-checked reading.
struct Writer {
    std::vector<uint8_t> bytes;
    template <class T> void put(T v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const size_t at = bytes.size();
        bytes.resize(at + sizeof v);
        std::memcpy(bytes.data() + at, &v, sizeof v);
    }
    void vec(glm::vec3 v) {
        put(v.x);
        put(v.y);
        put(v.z);
    }
};

struct Reader {
    const uint8_t* data;
    size_t size;
    const std::string& name;
    size_t at = 0;
    Error fail(size_t offset, const std::string& what) const {
        return makeError(name, ": byte ", offset, ": ", what);
    }
    template <class T> T get() {
        T v;
        std::memcpy(&v, data + at, sizeof v); // callers check the room first
        at += sizeof v;
        return v;
    }
    bool room(uint64_t bytes) const { return bytes <= size - at; }
    Status finite(glm::vec3 v, size_t offset, const char* what) const {
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
            return fail(offset, std::string(what) + " is not a finite number");
        return {};
    }
};

Status checkModel(const StrandModel& m) {
    uint64_t total = 0;
    for (uint32_t c : m.counts)
        total += c;
    if (total != m.points.size())
        return makeError("strand model: the counts add up to ", total, " points, there are ",
                         m.points.size());
    for (const auto* a : {&m.thickness, &m.transparency})
        if (!a->empty() && a->size() != m.points.size())
            return makeError("strand model: a per-point array has ", a->size(), " entries for ",
                             m.points.size(), " points");
    if (!m.color.empty() && m.color.size() != m.points.size())
        return makeError("strand model: ", m.color.size(), " colours for ", m.points.size(),
                         " points");
    return {};
}

} // namespace

std::vector<uint8_t> serializeCyHair(const StrandModel& m) {
    VKH_ASSERT(checkModel(m));
    Writer w;
    w.bytes.insert(w.bytes.end(), {'H', 'A', 'I', 'R'});
    w.put(uint32_t(m.strands()));
    w.put(uint32_t(m.points.size()));
    uint32_t flags = kCyHairSegmentsBit | kCyHairPointsBit;
    if (!m.thickness.empty())
        flags |= kCyHairThicknessBit;
    if (!m.transparency.empty())
        flags |= kCyHairTransparencyBit;
    if (!m.color.empty())
        flags |= kCyHairColorBit;
    w.put(flags);
    w.put(uint32_t(m.counts.empty() ? 0 : m.counts[0] - 1)); // default segments (unused)
    w.put(m.defaultThickness);
    w.put(m.defaultTransparency);
    w.vec(m.defaultColor);
    char info[88] = {};
    std::memcpy(info, m.info.data(), std::min<size_t>(m.info.size(), sizeof info));
    w.bytes.insert(w.bytes.end(), info, info + sizeof info);
    for (uint32_t c : m.counts) {
        VKH_ASSERT(c >= 1 && c <= 65536);
        w.put(uint16_t(c - 1));
    }
    for (glm::vec3 p : m.points)
        w.vec(p);
    for (float t : m.thickness)
        w.put(t);
    for (float t : m.transparency)
        w.put(t);
    for (glm::vec3 c : m.color)
        w.vec(c);
    return std::move(w.bytes);
}

Result<StrandModel> parseCyHair(const uint8_t* data, size_t size, const std::string& name) {
    Reader r{data, size, name};
    if (size < kCyHairHeaderBytes)
        return r.fail(size, "truncated: file has " + std::to_string(size) +
                                " bytes, the header alone needs 128");
    if (std::memcmp(data, "HAIR", 4) != 0)
        return r.fail(0, "bad magic: not a .hair file (expected \"HAIR\")");
    r.at = 4;
    const uint32_t strands = r.get<uint32_t>(), points = r.get<uint32_t>(),
                   flags = r.get<uint32_t>(), defaultSegments = r.get<uint32_t>();
    StrandModel m;
    m.defaultThickness = r.get<float>();
    m.defaultTransparency = r.get<float>();
    m.defaultColor.x = r.get<float>();
    m.defaultColor.y = r.get<float>();
    m.defaultColor.z = r.get<float>();
    const char* info = reinterpret_cast<const char*>(data + 40);
    m.info.assign(info, strnlen(info, 88));
    if (flags & ~uint32_t(31))
        return r.fail(12, "unknown flag bits " + std::to_string(flags & ~uint32_t(31)) +
                              " (only segments 1, points 2, thickness 4, transparency 8 and "
                              "colour 16 exist)");
    if (!(flags & kCyHairPointsBit))
        return r.fail(12, "the flags say the file has no points array");
    if (!std::isfinite(m.defaultThickness) || m.defaultThickness < 0.0f)
        return r.fail(20, "the default thickness is negative or not finite");
    if (!std::isfinite(m.defaultTransparency) || m.defaultTransparency < 0.0f ||
        m.defaultTransparency > 1.0f)
        return r.fail(24, "the default transparency is not in [0, 1]");
    VKH_TRY(r.finite(m.defaultColor, 28, "the default colour"));
    // Sizes against the file before anything is allocated (64-bit: no wrap).
    const bool segs = flags & kCyHairSegmentsBit;
    const uint64_t need = kCyHairHeaderBytes + (segs ? 2ull * strands : 0) + 12ull * points +
                          ((flags & kCyHairThicknessBit) ? 4ull * points : 0) +
                          ((flags & kCyHairTransparencyBit) ? 4ull * points : 0) +
                          ((flags & kCyHairColorBit) ? 12ull * points : 0);
    if (need > size)
        return r.fail(size, "truncated: the header describes " + std::to_string(strands) +
                                " strands and " + std::to_string(points) + " points in " +
                                std::to_string(need) + " bytes, the file has " +
                                std::to_string(size));
    if (need < size)
        return r.fail(need, std::to_string(size - need) + " unexpected bytes after the arrays");
    r.at = kCyHairHeaderBytes;
    // Without a segments array the strand count is not in the size above:
    // check that it agrees with the points before it sizes anything.
    if (!segs && uint64_t(strands) * (uint64_t(defaultSegments) + 1) != points)
        return r.fail(16, "the default segment count makes " +
                              std::to_string(uint64_t(strands) * (uint64_t(defaultSegments) + 1)) +
                              " points, the header says " + std::to_string(points));
    m.counts.resize(strands);
    uint64_t total = 0;
    if (segs) {
        for (uint32_t i = 0; i < strands; ++i) {
            m.counts[i] = uint32_t(r.get<uint16_t>()) + 1;
            total += m.counts[i];
        }
        if (total != points)
            return r.fail(kCyHairHeaderBytes,
                          "the strands' segments make " + std::to_string(total) +
                              " points, the header says " + std::to_string(points));
    } else {
        std::fill(m.counts.begin(), m.counts.end(), defaultSegments + 1);
    }
    m.points.resize(points);
    for (glm::vec3& p : m.points) {
        const size_t at = r.at;
        p = {r.get<float>(), r.get<float>(), r.get<float>()};
        VKH_TRY(r.finite(p, at, "a point"));
    }
    auto floats = [&](uint32_t bit, std::vector<float>& out, const char* what, float hi) -> Status {
        if (!(flags & bit))
            return {};
        out.resize(points);
        for (float& v : out) {
            const size_t at = r.at;
            v = r.get<float>();
            if (!std::isfinite(v) || v < 0.0f || v > hi)
                return r.fail(at, std::string(what) + " " + formatNumber(v) + " is out of range");
        }
        return {};
    };
    VKH_TRY(floats(kCyHairThicknessBit, m.thickness, "a thickness", 3.4e38f));
    VKH_TRY(floats(kCyHairTransparencyBit, m.transparency, "a transparency", 1.0f));
    if (flags & kCyHairColorBit) {
        m.color.resize(points);
        for (glm::vec3& c : m.color) {
            const size_t at = r.at;
            c = {r.get<float>(), r.get<float>(), r.get<float>()};
            VKH_TRY(r.finite(c, at, "a colour"));
        }
    }
    return m;
}

std::vector<uint8_t> serializeHairSalon(const StrandModel& m) {
    VKH_ASSERT(checkModel(m));
    Writer w;
    w.put(int32_t(m.strands()));
    size_t at = 0;
    for (uint32_t c : m.counts) {
        w.put(int32_t(c));
        for (uint32_t k = 0; k < c; ++k)
            w.vec(m.points[at + k]);
        at += c;
    }
    return std::move(w.bytes);
}

Result<StrandModel> parseHairSalon(const uint8_t* data, size_t size, const std::string& name) {
    Reader r{data, size, name};
    if (size < 4)
        return r.fail(size, "truncated: file has " + std::to_string(size) +
                                " bytes, the strand count needs 4");
    const int32_t strands = r.get<int32_t>();
    if (strands < 0)
        return r.fail(0, "negative strand count " + std::to_string(strands));
    // Each strand takes 4 bytes at least: a count beyond that is a lie, and
    // must not size an allocation.
    if (uint64_t(strands) * 4 > size - 4)
        return r.fail(0, "the file says " + std::to_string(strands) + " strands; " +
                             std::to_string(size) + " bytes hold at most " +
                             std::to_string((size - 4) / 4));
    StrandModel m;
    m.counts.reserve(size_t(strands));
    for (int32_t i = 0; i < strands; ++i) {
        const size_t at = r.at;
        if (!r.room(4))
            return r.fail(size, "truncated in strand " + std::to_string(i) + " of " +
                                    std::to_string(strands) + ": no point count");
        const int32_t n = r.get<int32_t>();
        if (n < 0)
            return r.fail(at, "strand " + std::to_string(i) + ": negative point count " +
                                  std::to_string(n));
        // Named at the count that asks too much, not at the end of the file.
        if (!r.room(12ull * uint64_t(n)))
            return r.fail(at, "strand " + std::to_string(i) + "'s point count " +
                                  std::to_string(n) + " needs " +
                                  std::to_string(12ull * uint64_t(n)) + " bytes; the file is " +
                                  "truncated: " + std::to_string(size - r.at) + " are left");
        if (n == 0)
            continue; // a root without hair: nothing to keep
        m.counts.push_back(uint32_t(n));
        for (int32_t k = 0; k < n; ++k) {
            const size_t pat = r.at;
            glm::vec3 p{r.get<float>(), r.get<float>(), r.get<float>()};
            VKH_TRY(r.finite(p, pat, "a point"));
            m.points.push_back(p);
        }
    }
    if (r.at != size)
        return r.fail(r.at,
                      std::to_string(size - r.at) + " unexpected bytes after the last strand");
    return m;
}

Status writeCyHair(const std::string& path, const StrandModel& m) {
    VKH_TRY(checkModel(m));
    for (uint32_t c : m.counts)
        if (c < 1 || c > 65536)
            return makeError(path, ": a .hair strand has 1 to 65536 points, one has ", c);
    if (m.strands() > UINT32_MAX || m.points.size() > UINT32_MAX)
        return makeError(path, ": too many strands or points for a .hair file");
    return writeFileAtomic(path, serializeCyHair(m));
}

Status writeHairSalon(const std::string& path, const StrandModel& m) {
    VKH_TRY(checkModel(m));
    if (m.strands() > INT32_MAX)
        return makeError(path, ": too many strands for a .data file");
    for (uint32_t c : m.counts)
        if (c > INT32_MAX)
            return makeError(path, ": a strand has too many points for a .data file");
    return writeFileAtomic(path, serializeHairSalon(m));
}

namespace {

// How many bytes the file's own counts say it holds, read from the file
// piece by piece before it is read whole: a header that describes less than
// the file (a sparse file of zeros after a valid header) is refused without
// reading gigabytes. 0 where the counts are malformed: the whole-file parser
// then names what is wrong.
uint64_t describedBytes(const std::string& path, bool cyHair, uint64_t fileSize) {
    std::ifstream in(path, std::ios::binary);
    auto read = [&](void* out, size_t n) {
        return bool(in.read(reinterpret_cast<char*>(out), std::streamsize(n)));
    };
    if (cyHair) {
        uint8_t h[kCyHairHeaderBytes];
        if (fileSize < kCyHairHeaderBytes || !read(h, sizeof h) || std::memcmp(h, "HAIR", 4) != 0)
            return 0;
        uint32_t strands, points, flags;
        std::memcpy(&strands, h + 4, 4), std::memcpy(&points, h + 8, 4),
            std::memcpy(&flags, h + 12, 4);
        return kCyHairHeaderBytes + ((flags & kCyHairSegmentsBit) ? 2ull * strands : 0) +
               12ull * points + ((flags & kCyHairThicknessBit) ? 4ull * points : 0) +
               ((flags & kCyHairTransparencyBit) ? 4ull * points : 0) +
               ((flags & kCyHairColorBit) ? 12ull * points : 0);
    }
    int32_t strands = 0;
    if (!read(&strands, 4) || strands < 0 || uint64_t(strands) * 4 > fileSize - 4)
        return 0;
    uint64_t at = 4;
    for (int32_t i = 0; i < strands; ++i) {
        int32_t n = 0;
        if (!read(&n, 4) || n < 0 || at + 4 + 12ull * uint64_t(n) > fileSize)
            return 0;
        at += 4 + 12ull * uint64_t(n);
        if (n > 0 && !in.seekg(std::streamoff(at)))
            return 0;
    }
    return at;
}

} // namespace

Result<StrandModel> readStrandFile(const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext != ".hair" && ext != ".data")
        return makeError(path, ": unknown strand file type '", ext, "' (.hair or .data)");
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) {
        const uint64_t size = std::filesystem::file_size(path, ec);
        const uint64_t described = ec ? 0 : describedBytes(path, ext == ".hair", size);
        if (described > 0 && described < size)
            return makeError(path, ": byte ", described, ": ", size - described,
                             ext == ".hair" ? " unexpected bytes after the arrays"
                                            : " unexpected bytes after the last strand");
    }
    // .hair counts are 32-bit: 128 + 2·2³² + 32·2³² bytes at most; .data the same order.
    auto bytes = readFileBytes(path, uint64_t(146) << 30, "strand file");
    if (!bytes)
        return bytes.error();
    return ext == ".hair" ? parseCyHair(bytes->data(), bytes->size(), path)
                          : parseHairSalon(bytes->data(), bytes->size(), path);
}

} // namespace vkh
