#include "io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "io/scene.hpp"

namespace pfsph::io {

namespace {

std::string what_kind(const struct stat& st) {
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::uint64_t memory_share(std::uint64_t share, std::uint64_t fallback) {
  const std::uint64_t m = physical_memory();
  return m == 0 ? fallback : m / share;
}

std::string read_input_file(const std::filesystem::path& file, const InputKind& kind) {
  const std::string name = file.string();
  // O_NONBLOCK: opening a FIFO with no writer must not hang before it is refused
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int err = errno;
    struct stat st {};
    if (::stat(file.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw std::runtime_error(name + ": is a directory, not a " + kind.what);
    throw std::runtime_error(name + ": cannot open the " + kind.what + " (" + std::strerror(err) + ")");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw std::runtime_error(name + ": cannot read the " + kind.what);
  if (S_ISDIR(st.st_mode)) throw std::runtime_error(name + ": is a directory, not a " + kind.what);
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error(name + ": is " + what_kind(st) + ", not a regular file: not read as a " + kind.what);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > kind.max_bytes)
    throw std::runtime_error(name + ": is " + std::to_string(size) + " bytes, more than the " +
                             std::to_string(kind.max_bytes) + " a " + kind.what +
                             " may have (docs/input-bounds.md); refused before reading it");
  const auto read_into = [&](std::string& buf, std::size_t from, std::size_t upto) {  // bytes read
    std::size_t done = from;
    while (done < upto) {
      const ssize_t n = ::read(fd, buf.data() + done, upto - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw std::runtime_error(name + ": cannot read the " + kind.what + " (" + std::strerror(errno) + ")");
      if (n == 0) break;
      done += static_cast<std::size_t>(n);
    }
    return done;
  };
  // the magic number first, into a buffer of its own size: a large file of another kind is refused
  // before the rest is read or any memory of its size is taken
  std::string head(std::min<std::uint64_t>(kind.magic.size(), size), '\0');
  const std::size_t got = read_into(head, 0, head.size());
  if (!kind.magic.empty() && (got < kind.magic.size() || head.compare(0, kind.magic.size(), kind.magic) != 0))
    throw std::runtime_error(name + ": " + (kind.not_this.empty() ? "not a " + kind.what : kind.not_this) +
                             " (bad magic or too short)");
  std::string buf(static_cast<std::size_t>(size), '\0');
  buf.replace(0, got, head, 0, got);
  const std::size_t done = read_into(buf, got, buf.size());
  buf.resize(done);  // a file that shrank while it was read
  return buf;
}

}  // namespace pfsph::io
