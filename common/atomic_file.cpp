#include "common/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <unistd.h>

namespace vkh {
namespace fs = std::filesystem;

AtomicOutput::AtomicOutput(std::string finalPath) : m_final(std::move(finalPath)) {
    static std::atomic<unsigned> counter{0};
    fs::path p(m_final);
    std::string ext = p.extension().string();
    m_temp = m_final + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ext;
}

AtomicOutput::AtomicOutput(AtomicOutput&& o) noexcept
    : m_final(std::move(o.m_final)), m_temp(std::move(o.m_temp)), m_done(o.m_done) {
    o.m_done = true;
}

AtomicOutput::~AtomicOutput() {
    if (!m_done) {
        std::error_code ec;
        fs::remove(m_temp, ec);
    }
}

std::string withoutTemporaryNames(const std::string& message) {
    static const std::regex temp(R"(\.tmp-[0-9]+-[0-9]+(\.[A-Za-z0-9]+)?)");
    return std::regex_replace(message, temp, "");
}

Status AtomicOutput::commit() {
    std::error_code ec;
    fs::rename(m_temp, m_final, ec);
    if (ec) {
        return makeError(m_final, ": cannot move finished output into place: ", ec.message());
    }
    m_done = true;
    return {};
}

Status writeFileAtomic(const std::string& path, std::span<const uint8_t> bytes) {
    AtomicOutput out(path);
    {
        FILE* f = std::fopen(out.tempPath().c_str(), "wb");
        if (!f) {
            return makeError(path, ": cannot create file: ", std::strerror(errno));
        }
        size_t written = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), f);
        bool flushed = std::fflush(f) == 0 && fsync(fileno(f)) == 0;
        bool closed = std::fclose(f) == 0;
        if (written != bytes.size() || !flushed || !closed) {
            return makeError(path, ": write failed after ", written, " of ", bytes.size(),
                             " bytes: ", std::strerror(errno));
        }
    }
    return out.commit();
}

Result<std::vector<uint8_t>> readFileBytes(const std::string& path, uint64_t maxBytes,
                                           const char* what) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        return makeError(path, fs::exists(path, ec) ? ": not a regular file" : ": no such file");
    const uint64_t size = fs::file_size(path, ec);
    if (ec)
        return makeError(path, ": cannot read size: ", ec.message());
    if (size > maxBytes)
        return makeError(path, ": ", size, " bytes is larger than any valid ", what);
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return makeError(path, ": cannot open: ", std::strerror(errno));
    std::vector<uint8_t> bytes(size);
    if (size && !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
        return makeError(path, ": read failed");
    return bytes;
}

Status checkWritableFolder(const std::string& path, const std::string& flag) {
    const fs::path dir = fs::absolute(fs::path(path)).parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        return makeError(flag, " ", path, ": the folder ", dir.string(),
                         " does not exist (create it first)");
    if (::access(dir.c_str(), W_OK) != 0)
        return makeError(flag, " ", path, ": the folder ", dir.string(), " is not writable");
    return {};
}

Result<std::string> readFileText(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        return makeError(path, ": no such file");
    }
    if (fs::is_directory(path, ec)) {
        return makeError(path, ": is a directory, expected a file");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return makeError(path, ": cannot open: ", std::strerror(errno));
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

} // namespace vkh
