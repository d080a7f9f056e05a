#include "hardcases/scene_text.hpp"

#include <sstream>

#include "verification/runner.hpp"

namespace pfsph::hard {

using verify::toml;

namespace {
std::string vec(const Vec3& v) {
  std::ostringstream o;  // (not operator+ chains: GCC 12 -Wrestrict false positive)
  o << "[" << toml(v[0]) << ", " << toml(v[1]) << ", " << toml(v[2]) << "]";
  return o.str();
}
std::string vec(const std::array<double, 3>& v) { return vec(Vec3(v[0], v[1], v[2])); }
}  // namespace

std::string SceneText::str() const {
  std::ostringstream o;
  o << "[scene]\nname = \"" << name << "\"\nseed = " << seed << "\n[domain]\nlo = " << vec(lo) << "\nhi = " << vec(hi)
    << "\nperiodic = [" << (periodic[0] ? "true" : "false") << ", " << (periodic[1] ? "true" : "false") << ", "
    << (periodic[2] ? "true" : "false") << "]\n[physics]\neffects = [";
  for (std::size_t i = 0; i < effects.size(); ++i) o << (i ? ", " : "") << '"' << effects[i] << '"';
  o << "]\n";
  for (const auto& [k, v] : physics) o << k << " = " << v << "\n";
  o << "[integrator]\ndt = " << toml(dt) << "\nforce = " << (force ? "true" : "false")
    << "\n[settle]\nsteps = " << settle << "\ndamping = " << toml(damping) << "\n[run]\nsteps = " << steps << "\n"
    << run_extra << "[output]\nvtu = false\n"
    << particles;
  return o.str();
}

SceneText plate_scene(const std::string& name, int nx, int ny, double top) {
  SceneText s;
  s.name = name;
  const double a = verify::fcc_cell();
  s.lo = {0.0, 0.0, -1.5};
  s.hi = {nx * a, ny * a, top};
  s.periodic = {true, true, false};
  s.effects = {"pressure", "viscosity", "cohesion", "adhesion", "gravity"};
  s.set("wall_pressure", "\"summed\"");
  s.particles = "[[particles]]\ntype = \"plate\"\nsurface = 0.0\n";
  return s;
}

std::string drop(const Vec3& centre, double radius, const Vec3& velocity) {
  std::ostringstream o;
  o << "[[particles]]\ntype = \"drop\"\ncentre = " << vec(centre) << "\nradius = " << toml(radius)
    << "\nvelocity = " << vec(velocity) << "\n";
  return o.str();
}

std::string block(const Vec3& lo, const Vec3& hi) {
  std::ostringstream o;
  o << "[[particles]]\ntype = \"block\"\nlo = " << vec(lo) << "\nhi = " << vec(hi) << "\n";
  return o.str();
}

}  // namespace pfsph::hard
