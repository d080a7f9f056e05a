// Files are written atomically: to a temporary name in the same folder, then renamed over the
// target, so a reader (or a crash) never sees half a file and a good file is never replaced by a
// broken one.
#pragma once
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace pfsph::io {

/// Calls write(stream) on a temporary file next to `path`, flushes, then renames it to `path`.
/// Throws std::runtime_error naming the path when any step fails (the temporary is removed).
void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

}  // namespace pfsph::io
