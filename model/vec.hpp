// Vector type used throughout pfsph: Eigen's fixed-size 3-vector of doubles.
// Vector3d is not a "fixed-size vectorizable" Eigen type, so it needs no aligned allocator
// and can live in std::vector directly (structure of arrays, one vector per field).
#pragma once
#include <Eigen/Core>

namespace pfsph {
using Vec3 = Eigen::Vector3d;
}  // namespace pfsph
