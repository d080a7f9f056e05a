#include "fuzz/targets.hpp"

#include <unistd.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>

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
    if (o.message.empty()) o.message = "(an exception without a message)";  // the regression test fails on it
  }
  return o;
}

}  // namespace

Outcome scene(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return guarded([&] {
    io::Scene s = io::parse_scene(text, "fuzz.toml", {}, std::filesystem::temp_directory_path());
    s.max_particles = kMaxBuild;
    io::build_particles(s);
  });
}

Outcome csv(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  return guarded([&] { io::parse_particles_csv(in, "fuzz.csv"); });
}

Outcome checkpoint(const std::uint8_t* data, std::size_t size) {
  const auto file = std::filesystem::temp_directory_path() / ("pfsph_fuzz_" + std::to_string(::getpid()) + ".pfc");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  Outcome o = guarded([&] { io::read_checkpoint(file); });
  std::error_code ec;
  std::filesystem::remove(file, ec);
  return o;
}

}  // namespace pfsph::fuzz
