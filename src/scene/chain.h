#pragma once
// The paper's chains (Section 3): a polyline from an attachment point on an
// object out to a tip becomes deflectors ordered tip first, each gravity sending
// its centre to the next, so a sight ray near the tip is handed down the chain
// into the object and an arm appears pulled out of it.
#include <vector>

#include "core/deflector.h"

namespace deflect {

struct ChainSpec {
  std::vector<Vec3> points;  // attachment point first, tip last
  double radius = 0.5;
  double spacing = 0.5;      // centre spacing as a fraction of the radius (< 0.6495)
  std::size_t max_deflectors = 1'000'000;  // refuse longer chains before allocating
};

// Throws std::invalid_argument when the polyline is degenerate or spacing is out of range.
std::vector<Deflector> build_chain(const ChainSpec& spec);

}  // namespace deflect
