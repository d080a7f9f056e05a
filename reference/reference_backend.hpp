// The reference backend: a plain O(N^2) transcription of eq. (1)-(5) and (15)-(16). Serial, no
// neighbour structure, no reordering: every fluid particle i visits every other particle j, and the
// pair terms come from model/pair.hpp. It is the oracle the optimised backend is checked against.
#pragma once
#include "core/backend.hpp"

namespace pfsph {

class ReferenceBackend final : public Backend {
 public:
  std::string name() const override { return "reference"; }
  void compute(const ForceInput& in, ForceOutput& out) override;
};

}  // namespace pfsph
