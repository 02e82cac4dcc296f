#pragma once
// Output files appear whole or not at all: data goes to a temporary file in the
// same directory, which is renamed over the target only once fully written.
//
//   AtomicOutput out("bake.fzt");            // picks "bake.fzt.tmp-1234-0.fzt"
//   writeSomething(out.tempPath());          // any writer that takes a path
//   VKH_TRY(out.commit());                   // rename; the destructor removes
//                                            // the temp file if never committed
#include "common/result.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vkh {

// `message` with AtomicOutput's temporary names (NAME.tmp-PID-N.EXT) turned
// back into the names the user asked for: what every tool prints.
std::string withoutTemporaryNames(const std::string& message);

class AtomicOutput {
  public:
    explicit AtomicOutput(std::string finalPath);
    ~AtomicOutput();
    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;
    AtomicOutput(AtomicOutput&& o) noexcept;
    AtomicOutput& operator=(AtomicOutput&&) = delete;

    // The temporary path keeps the final extension, so format-by-extension
    // writers (OpenEXR, by its own rules) see the right format.
    const std::string& tempPath() const { return m_temp; }
    const std::string& finalPath() const { return m_final; }
    Status commit();

  private:
    std::string m_final;
    std::string m_temp;
    bool m_done = false;
};

// Whether `path` can be written: its folder exists and takes files. Checked
// before long work, so a typo in -o fails at once, not at the end. `flag`
// (e.g. "-o") starts the message.
Status checkWritableFolder(const std::string& path, const std::string& flag);

// Writes bytes to path atomically.
Status writeFileAtomic(const std::string& path, std::span<const uint8_t> bytes);

// Reads a whole file; the error names the file and the OS reason.
Result<std::string> readFileText(const std::string& path);
// Reads a whole binary file of at most maxBytes (a larger one is an error
// naming `what`, before anything is allocated).
Result<std::vector<uint8_t>> readFileBytes(const std::string& path, uint64_t maxBytes,
                                           const char* what);

} // namespace vkh
