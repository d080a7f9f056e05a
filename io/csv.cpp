#include "io/csv.hpp"

#include "io/input_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "io/scene.hpp"

namespace pfsph::io {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

std::vector<CsvParticle> parse_particles_csv(std::istream& in, const std::string& name) {
  std::vector<CsvParticle> rows;
  std::map<std::string, std::size_t> col;
  std::size_t ncols = 0;
  std::string line;
  std::size_t lineno = 0;
  auto err = [&](const std::string& m) { throw SceneError(name + ":" + std::to_string(lineno) + ": " + m); };
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split(line);
    if (col.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) err("empty column name in the header");
        if (col.count(cells[i])) err("column '" + cells[i] + "' appears twice in the header");
        col[cells[i]] = i;
      }
      for (const char* req : {"x", "y", "z"})
        if (!col.count(req)) err(std::string("the header has no column '") + req + "' (required: x, y, z)");
      ncols = cells.size();
      continue;
    }
    if (cells.size() != ncols)
      err("expected " + std::to_string(ncols) + " columns as in the header, found " + std::to_string(cells.size()));
    auto number = [&](const char* c, double def) {
      auto it = col.find(c);
      if (it == col.end()) return def;
      const std::string& s = cells[it->second];
      double v = 0.0;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
        err(std::string("column '") + c + "': '" + s + "' is not a finite number");
      return v;
    };
    CsvParticle p;
    p.x = Vec3(number("x", 0), number("y", 0), number("z", 0));
    p.v = Vec3(number("vx", 0), number("vy", 0), number("vz", 0));
    if (auto it = col.find("kind"); it != col.end()) {
      const std::string& k = cells[it->second];
      if (k == "fluid" || k == "0")
        p.kind = Kind::fluid;
      else if (k == "solid" || k == "1")
        p.kind = Kind::solid;
      else
        err("column 'kind': '" + k + "' is neither fluid/0 nor solid/1");
      p.kind_given = true;
    }
    rows.push_back(p);
  }
  if (col.empty()) throw SceneError(name + ": no header row (expected a line naming the columns, e.g. x,y,z)");
  if (rows.empty()) throw SceneError(name + ": no particle rows after the header");
  return rows;
}

std::vector<CsvParticle> read_particles_csv(const std::filesystem::path& file) {
  // a row is at least 6 bytes ("0,0,0\n") and costs 56 B as a CsvParticle, and more as a particle of the
  // run: a file beyond 1/64 of the memory could not be run
  std::string text;
  try {
    text = read_input_file(file, {"particle CSV file", memory_share(64, 256 * kMiB), ""});
  } catch (const std::runtime_error& e) {
    throw SceneError(e.what());
  }
  std::istringstream in(std::move(text));
  return parse_particles_csv(in, file.string());
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string r = "\"";
  for (const char c : text) r += c == '"' ? std::string("\"\"") : std::string(1, c);
  return r + "\"";
}

void write_particles_csv(std::ostream& out, const ParticleSet& p, const std::string& provenance) {
  std::istringstream prov(provenance);
  for (std::string l; std::getline(prov, l);) out << "# " << l << "\n";
  out << "id,kind,x,y,z,vx,vy,vz,ax,ay,az,rho,P\n" << std::setprecision(17);
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return p.id[a] < p.id[b]; });
  for (const auto i : order) {
    out << p.id[i] << ',' << (p.is_fluid(i) ? "fluid" : "solid");
    for (const Vec3* f : {&p.x[i], &p.v[i], &p.a[i]}) out << ',' << (*f)[0] << ',' << (*f)[1] << ',' << (*f)[2];
    out << ',' << p.rho[i] << ',' << p.P[i] << '\n';
  }
}

}  // namespace pfsph::io
