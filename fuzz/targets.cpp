#include "fuzz/targets.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "io/scene.hpp"

namespace pfsph::fuzz {

namespace {

constexpr std::size_t kMaxBuild = 20000;  // particles built per accepted scene (keeps an input under ~10 ms)

template <class F>
Outcome guarded(F&& f) {
  Outcome o;
  try {
    f();
    o.accepted = true;
  } catch (const std::exception& e) {
    o.message = e.what();
    o.empty_message = o.message.empty();  // the regression test and the fuzz driver fail on it
  }
  return o;
}

}  // namespace

Outcome scene(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return guarded([&] {
    io::Scene s = io::parse_scene(text, "fuzz.toml", {}, std::filesystem::temp_directory_path());
    s.max_particles = kMaxBuild;
    for (const auto& g : s.generators)
      if (g.type == "csv") return;
    io::build_particles(s);
  });
}

Outcome csv(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  return guarded([&] { io::parse_particles_csv(in, "fuzz.csv"); });
}

Outcome checkpoint(const std::uint8_t* data, std::size_t size) {
  // a fresh file of our own (mkstemp: no predictable name in the shared temporary folder)
  std::string name = (std::filesystem::temp_directory_path() / "pfsph_fuzz_XXXXXX").string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw std::runtime_error("fuzz checkpoint: cannot create a temporary file");
  for (std::size_t done = 0; done < size;) {
    const auto w = ::write(fd, data + done, size - done);
    if (w <= 0) break;
    done += static_cast<std::size_t>(w);
  }
  ::close(fd);
  Outcome o = guarded([&] { io::read_checkpoint(name); });
  std::error_code ec;
  std::filesystem::remove(name, ec);
  return o;
}

}  // namespace pfsph::fuzz
