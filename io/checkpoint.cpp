#include "io/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/input_file.hpp"

namespace pfsph::io {

namespace {

constexpr char kMagic[8] = {'P', 'F', 'S', 'P', 'H', 'C', 'K', 'P'};
// 2: + the list anchor. 3: the same layout, written by runs whose thermal noise draws from Philox4x32-10
// (model/noise.hpp); versions 1 and 2 were written with the Philox4x64-10 stream and are refused, since a
// restart from them would continue the run with other random numbers (docs/paper-departures.md E9).
constexpr std::uint32_t kVersion = 3;

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    const auto* c = reinterpret_cast<const char*>(&v);
    buf.insert(buf.end(), c, c + sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    buf.insert(buf.end(), s.begin(), s.end());
  }
  std::vector<char> buf;
};

class Reader {
 public:
  Reader(const std::vector<char>& b, std::string name) : buf_(b), name_(std::move(name)) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(buf_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  void need(std::uint64_t n) const {
    if (n > buf_.size() - pos_) throw std::runtime_error(name_ + ": checkpoint is truncated");
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::vector<char>& buf_;
  std::string name_;
  std::size_t pos_ = 0;
};

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  Writer w;
  for (char ch : kMagic) w.put(ch);
  w.put(kVersion);
  const auto& s = c.state;
  const auto& p = s.particles;
  w.put<std::uint64_t>(s.step);
  w.put(s.time);
  w.put(s.dt);
  w.put(s.settle_end_time);
  w.put<std::uint64_t>(c.seed);
  w.put_string(c.scene);
  w.put<std::uint64_t>(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    w.put(p.id[i]);
    w.put(static_cast<std::uint8_t>(p.kind[i]));
    for (const Vec3* f : {&p.x[i], &p.v[i], &p.a[i]})
      for (int d = 0; d < 3; ++d) w.put((*f)[d]);
    w.put(p.rho[i]);
    w.put(p.P[i]);
    for (int d = 0; d < 3; ++d) w.put<std::int32_t>(p.image[i][d]);
  }
  w.put<std::uint64_t>(c.list_anchor.size());
  for (const Vec3& x : c.list_anchor)
    for (int d = 0; d < 3; ++d) w.put(x[d]);
  const std::uint64_t sum = fnv1a(w.buf.data(), w.buf.size());
  w.put(sum);
  write_atomically(path,
                   [&](std::ostream& out) { out.write(w.buf.data(), static_cast<std::streamsize>(w.buf.size())); });
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const std::string name = path.string();
  // kind, size and magic before the file is read whole (/dev/zero, a zero-filled file of gigabytes): a
  // checkpoint is ~110 B per particle, a run of it needs ~2 kB per particle, so one beyond a quarter of
  // the memory could not be run anyway
  const std::string bytes = read_input_file(path, {"checkpoint file", memory_share(4, 1024 * kMiB),
                                                   std::string(kMagic, sizeof kMagic), "not a pfsph checkpoint"});
  const std::vector<char> buf(bytes.begin(), bytes.end());
  if (buf.size() < sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t))
    throw std::runtime_error(name + ": not a pfsph checkpoint (bad magic or too short)");
  std::uint64_t stored = 0;
  std::memcpy(&stored, buf.data() + buf.size() - sizeof stored, sizeof stored);
  Reader r(buf, name);
  for (std::size_t i = 0; i < sizeof kMagic; ++i) r.get<char>();
  const auto version = r.get<std::uint32_t>();
  if (version == 1 || version == 2)
    throw std::runtime_error(name + ": checkpoint format version " + std::to_string(version) +
                             " was written with the old noise generator (Philox4x64-10); this pfsph draws the noise "
                             "from Philox4x32-10 (format " +
                             std::to_string(kVersion) +
                             "), so a restart would continue the run with other random numbers: start the run again "
                             "from its scene");
  if (version != kVersion)
    throw std::runtime_error(name + ": checkpoint format version " + std::to_string(version) +
                             " is not supported (expected " + std::to_string(kVersion) + ")");
  if (fnv1a(buf.data(), buf.size() - sizeof stored) != stored)
    throw std::runtime_error(name + ": checkpoint checksum mismatch: the file is truncated or corrupted");
  Checkpoint c;
  auto& s = c.state;
  s.step = r.get<std::uint64_t>();
  s.time = r.get<double>();
  s.dt = r.get<double>();
  s.settle_end_time = r.get<double>();
  c.seed = r.get<std::uint64_t>();
  c.scene = r.get_string();
  const auto n = r.get<std::uint64_t>();
  constexpr std::size_t per = 4 + 1 + 9 * 8 + 2 * 8 + 3 * 4;
  r.need(n * per);
  auto& p = s.particles;
  for (std::uint64_t i = 0; i < n; ++i) {
    p.id.push_back(r.get<std::uint32_t>());
    const auto k = r.get<std::uint8_t>();
    if (k > 1) throw std::runtime_error(name + ": checkpoint holds an unknown particle kind");
    p.kind.push_back(static_cast<Kind>(k));
    Vec3 f[3];
    for (auto& v : f)
      for (int d = 0; d < 3; ++d) v[d] = r.get<double>();
    p.x.push_back(f[0]);
    p.v.push_back(f[1]);
    p.a.push_back(f[2]);
    p.rho.push_back(r.get<double>());
    p.P.push_back(r.get<double>());
    std::array<int, 3> im{};
    for (int d = 0; d < 3; ++d) im[d] = r.get<std::int32_t>();
    p.image.push_back(im);
  }
  const auto na = r.get<std::uint64_t>();
  if (na != 0 && na != n) throw std::runtime_error(name + ": checkpoint's list anchor does not match its particles");
  r.need(na * 24);
  c.list_anchor.resize(na);
  for (auto& x : c.list_anchor)
    for (int d = 0; d < 3; ++d) x[d] = r.get<double>();
  if (r.pos() + sizeof stored != buf.size()) throw std::runtime_error(name + ": checkpoint has trailing bytes");
  return c;
}

}  // namespace pfsph::io
