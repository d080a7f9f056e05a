// Every file the program reads whole is read through read_input_file: before a byte is read it is checked
// to be a regular file (a directory, a device such as /dev/zero, a FIFO or a socket is refused by name),
// to be no larger than the limit for its kind, and to begin with its magic number when its format has one;
// only then is it read (docs/input-bounds.md lists the limits).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

namespace pfsph::io {

/// What kind of file is read, for the messages ("scene file", "checkpoint"), its size limit in bytes and
/// the bytes it must start with ("" when the format has no magic number).
struct InputKind {
  std::string what;
  std::uint64_t max_bytes = 0;
  std::string magic;
  std::string not_this = "";  ///< the refusal of a bad magic number ("" : "not a WHAT (bad magic or too short)")
};

inline constexpr std::uint64_t kMiB = 1024ull * 1024ull;
inline constexpr std::uint64_t kMaxTextBytes = 64 * kMiB;  ///< scene and sweep files, run.toml, spec files

/// The whole file, after the checks above. Throws std::runtime_error "FILE: ..." naming what is wrong:
/// "cannot open", "is a directory, not a WHAT", "is not a regular file (a device, FIFO or socket), not a
/// WHAT", "is N bytes, more than the M a WHAT may have", "not a WHAT (bad magic or too short)".
std::string read_input_file(const std::filesystem::path& file, const InputKind& kind);

/// The limit a file whose content is held in memory must stay under: the machine's memory (physical_memory,
/// io/scene.hpp) divided by `share`, or `fallback` when it is unknown.
std::uint64_t memory_share(std::uint64_t share, std::uint64_t fallback);

}  // namespace pfsph::io
