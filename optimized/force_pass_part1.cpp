// Part 1 of the optimised backend's force loops (optimized/force_pass.hpp says why they are split).
#include "optimized/force_pass.hpp"

namespace pfsph {

template void OptimizedBackend::force_pass_part<1>(ForcePass* table);

}  // namespace pfsph
