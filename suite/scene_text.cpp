#include "suite/scene_text.hpp"

#include <sstream>

#include "suite/runner.hpp"

namespace pfsph::verify {

namespace {
std::string vec(const std::array<double, 3>& v) { return toml(Vec3(v[0], v[1], v[2])); }
std::string quoted(const std::string& s) { return "\"" + s + "\""; }
}  // namespace

std::string toml(const Vec3& v) {
  std::ostringstream o;  // (not operator+ chains: GCC 12 -Wrestrict false positive)
  o << "[" << toml(v[0]) << ", " << toml(v[1]) << ", " << toml(v[2]) << "]";
  return o.str();
}

SceneText& SceneText::set(const std::string& key, double value) { return set(key, toml(value)); }

SceneText& SceneText::set_string(const std::string& key, const std::string& value) { return set(key, quoted(value)); }

SceneText& SceneText::set_eos(const std::string& key, double value) {
  eos.emplace_back(key, toml(value));
  return *this;
}

SceneText& SceneText::domain(const Vec3& lo_, const Vec3& hi_, std::array<bool, 3> periodic_) {
  lo = {lo_[0], lo_[1], lo_[2]};
  hi = {hi_[0], hi_[1], hi_[2]};
  periodic = periodic_;
  return *this;
}

std::string SceneText::str() const {
  std::ostringstream o;
  o << "[scene]\nname = " << quoted(name) << "\nseed = " << seed << "\n[domain]\nlo = " << vec(lo)
    << "\nhi = " << vec(hi) << "\nperiodic = [" << (periodic[0] ? "true" : "false") << ", "
    << (periodic[1] ? "true" : "false") << ", " << (periodic[2] ? "true" : "false") << "]\n[physics]\neffects = [";
  for (std::size_t i = 0; i < effects.size(); ++i) o << (i ? ", " : "") << quoted(effects[i]);
  o << "]\n";
  for (const auto& [k, v] : physics) o << k << " = " << v << "\n";
  if (!eos.empty()) {
    o << "[eos]\n";
    for (const auto& [k, v] : eos) o << k << " = " << v << "\n";
  }
  o << "[integrator]\ndt = " << toml(dt) << "\nforce = " << (force ? "true" : "false") << "\n";
  if (settle > 0 || damping) {
    o << "[settle]\nsteps = " << settle << "\n";
    if (damping) o << "damping = " << toml(*damping) << "\n";
  }
  o << "[run]\nsteps = " << steps << "\n" << run_extra << "[output]\nvtu = false\n" << schedules << particles;
  return o.str();
}

SceneText plate_scene(const std::string& name, int nx, int ny, double top) {
  SceneText s;
  s.name = name;
  const double a = fcc_cell();
  s.lo = {0.0, 0.0, -1.5};
  s.hi = {nx * a, ny * a, top};
  s.periodic = {true, true, false};
  s.effects = {"pressure", "viscosity", "cohesion", "adhesion", "gravity"};
  s.set_string("wall_pressure", kWallPressure);
  s.particles = plate(0.0);
  return s;
}

std::string drop(const Vec3& centre, double radius, const Vec3& velocity) {
  std::ostringstream o;
  o << "[[particles]]\ntype = \"drop\"\ncentre = " << toml(centre) << "\nradius = " << toml(radius)
    << "\nvelocity = " << toml(velocity) << "\n";
  return o.str();
}

std::string cap(double surface, const Vec3& centre, double radius, double angle_deg) {
  std::ostringstream o;
  o << "[[particles]]\ntype = \"cap\"\nsurface = " << toml(surface) << "\ncentre = [" << toml(centre[0]) << ", "
    << toml(centre[1]) << "]\nradius = " << toml(radius) << "\nangle = " << toml(angle_deg) << "\n";
  return o.str();
}

std::string block(const Vec3& lo, const Vec3& hi, const std::string& kind) {
  std::ostringstream o;
  o << "[[particles]]\ntype = \"block\"\n";
  if (!kind.empty()) o << "kind = " << quoted(kind) << "\n";
  o << "lo = " << toml(lo) << "\nhi = " << toml(hi) << "\n";
  return o.str();
}

std::string plate(double surface, const std::string& side, const std::optional<Vec3>& velocity) {
  std::ostringstream o;
  o << "[[particles]]\ntype = \"plate\"\nsurface = " << toml(surface) << "\n";
  if (!side.empty()) o << "side = " << quoted(side) << "\n";
  if (velocity) o << "velocity = " << toml(*velocity) << "\n";
  return o.str();
}

std::string ramp(const std::string& parameter, std::uint64_t start, std::uint64_t end, double from, double to) {
  std::ostringstream o;
  o << "[[schedule]]\nparameter = " << quoted(parameter) << "\nkind = \"ramp\"\nstart = " << start << "\nend = " << end
    << "\nfrom = " << toml(from) << "\nto = " << toml(to) << "\n";
  return o.str();
}

std::string stepped(const std::string& parameter, std::uint64_t start, std::uint64_t every, double from, double by,
                    double limit) {
  std::ostringstream o;
  o << "[[schedule]]\nparameter = " << quoted(parameter) << "\nkind = \"steps\"\nstart = " << start
    << "\nevery = " << every << "\nfrom = " << toml(from) << "\nby = " << toml(by) << "\nlimit = " << toml(limit)
    << "\n";
  return o.str();
}

}  // namespace pfsph::verify
