#pragma once
// The paper's chains (Section 3): a polyline from an attachment point on an
// object out to a tip becomes deflectors ordered tip first, each gravity sending
// its centre to the next, so a sight ray near the tip is handed down the chain
// into the object and an arm appears pulled out of it. In 3-D for scenes, in
// 2-D (pixels) for image warps.
#include <vector>

#include "core/deflector.h"

namespace deflect {

template <std::size_t N>
struct ChainSpecN {
  std::vector<Vec<N>> points;  // attachment point first, tip last
  double radius = 0.5;
  double spacing = 0.5;      // centre spacing as a fraction of the radius (< 0.6495)
  std::size_t max_deflectors = 1'000'000;  // refuse longer chains before allocating
};
using ChainSpec = ChainSpecN<3>;

// Throws std::invalid_argument when the polyline is degenerate or spacing is out of range.
template <std::size_t N>
std::vector<DeflectorN<N>> build_chain(const ChainSpecN<N>& spec);

extern template std::vector<DeflectorN<2>> build_chain(const ChainSpecN<2>&);
extern template std::vector<DeflectorN<3>> build_chain(const ChainSpecN<3>&);

}  // namespace deflect
