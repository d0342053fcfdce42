#include "scene/chain.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace deflect {

template <std::size_t N>
std::vector<DeflectorN<N>> build_chain(const ChainSpecN<N>& spec) {
  if (spec.points.size() < 2) throw std::invalid_argument("a chain needs at least two points");
  if (!(spec.radius > 0)) throw std::invalid_argument("a chain's radius must be positive");
  if (!(spec.spacing > 0 && spec.spacing < kFoldoverBound))
    throw std::invalid_argument("a chain's spacing must lie in (0, 0.6495) of its radius");

  // Walk the polyline from the tip back to the attachment point.
  std::vector<Vec<N>> path(spec.points.rbegin(), spec.points.rend());
  double total = 0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) total += length(path[k + 1] - path[k]);
  if (!(total > 0)) throw std::invalid_argument("a chain's points must not all coincide");

  const double count = std::ceil(total / (spec.spacing * spec.radius));
  if (!(count + 1 <= static_cast<double>(spec.max_deflectors)))  // steps + 1 centres
    throw std::invalid_argument(
        fmt::format("the chain would need more than {} deflectors; enlarge its radius or shorten it",
                    spec.max_deflectors));
  const auto steps = static_cast<std::size_t>(count);
  const double step = total / static_cast<double>(steps);
  std::vector<Vec<N>> centers;
  std::size_t segment = 0;
  double segment_start = 0;  // arc length where `segment` begins
  for (std::size_t k = 0; k <= steps; ++k) {
    const double s = k == steps ? total : step * static_cast<double>(k);
    while (segment + 2 < path.size() &&
           segment_start + length(path[segment + 1] - path[segment]) < s) {
      segment_start += length(path[segment + 1] - path[segment]);
      ++segment;
    }
    const Vec<N> a = path[segment], b = path[segment + 1];
    const double len = length(b - a);
    const double f = len > 0 ? std::clamp((s - segment_start) / len, 0.0, 1.0) : 0.0;
    centers.push_back(a + (b - a) * f);
  }

  std::vector<DeflectorN<N>> chain;
  for (std::size_t k = 0; k < centers.size(); ++k) {
    // The last deflector sits at the attachment point and points into the object,
    // continuing the chain's final direction.
    const Vec<N> gravity = k + 1 < centers.size()
                             ? centers[k + 1] - centers[k]
                             : normalize(centers[k] - centers[k - 1]) * step;
    chain.push_back({centers[k], gravity, spec.radius});
  }
  return chain;
}

template std::vector<DeflectorN<2>> build_chain(const ChainSpecN<2>&);
template std::vector<DeflectorN<3>> build_chain(const ChainSpecN<3>&);

}  // namespace deflect
