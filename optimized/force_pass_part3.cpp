// Part 3 of the optimised backend's force loops (optimized/force_pass.hpp says why they are split).
#include "optimized/force_pass.hpp"

namespace pfsph {

template void OptimizedBackend::force_pass_part<3>(ForcePass* table);

}  // namespace pfsph
