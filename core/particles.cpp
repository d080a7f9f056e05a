#include "core/particles.hpp"

#include <algorithm>

namespace pfsph {

std::size_t ParticleSet::count(Kind k) const {
  return static_cast<std::size_t>(std::count(kind.begin(), kind.end(), k));
}

void ParticleSet::add(Kind k, const Vec3& pos, const Vec3& vel) {
  id.push_back(static_cast<std::uint32_t>(id.size()));
  kind.push_back(k);
  x.push_back(pos);
  v.push_back(vel);
  a.push_back(Vec3::Zero());
  rho.push_back(0.0);
  P.push_back(0.0);
  image.push_back({0, 0, 0});
}

void ParticleSet::resize_fields() {
  const std::size_t n = x.size();
  v.resize(n, Vec3::Zero());
  a.resize(n, Vec3::Zero());
  rho.resize(n, 0.0);
  P.resize(n, 0.0);
  image.resize(n, {0, 0, 0});
}

}  // namespace pfsph
