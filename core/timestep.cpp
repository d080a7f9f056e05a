#include "core/timestep.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pfsph {

double DtBounds::min() const { return std::min({sound, viscous, acceleration, wall}); }

std::string DtBounds::limiting() const {
  std::ostringstream s;
  const double m = min();
  if (m == sound)
    s << "sound-speed bound 0.25 h_M/c = " << sound << " (c = " << c << ", h_M = h/3)";
  else if (m == viscous)
    s << "viscous bound 0.125 h_M^2 rho/mu = " << viscous << " (rho = " << rho_min << ", mu = " << mu << ")";
  else if (m == wall)
    s << "wall-repulsion bound 0.25/sqrt(K/m) = " << wall << " (K/m = " << wall_k << ")";
  else
    s << "acceleration bound 0.25 sqrt(h_M/|a|max) = " << acceleration << " (|a|max = " << a_max << ")";
  return s.str();
}

std::string DtBounds::describe() const {
  std::ostringstream s;
  s << "sound " << sound << ", viscous " << viscous << ", acceleration " << acceleration;
  if (wall_k > 0.0) s << ", wall repulsion " << wall;
  s << " (model.md §9)";
  return s.str();
}

DtBounds compute_dt_bounds(double h, double c_sq, double rho_min, double mu, double a_max, double wall_k) {
  DtBounds b;
  const double hM = h / 3.0;
  b.c = std::sqrt(std::max(c_sq, 0.0));
  b.rho_min = rho_min;
  b.mu = mu;
  b.a_max = a_max;
  if (b.c > 0.0) b.sound = 0.25 * hM / b.c;
  if (mu > 0.0 && rho_min > 0.0) b.viscous = 0.125 * hM * hM * rho_min / mu;
  if (a_max > 0.0) b.acceleration = 0.25 * std::sqrt(hM / a_max);
  b.wall_k = wall_k;
  if (wall_k > 0.0) b.wall = 0.25 / std::sqrt(wall_k);
  return b;
}

}  // namespace pfsph
