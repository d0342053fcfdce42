#include "scene/chain_reader.h"

#include <fmt/format.h>

#include <stdexcept>

#include "scene/chain.h"
#include "scene/deflector_bounds.h"
#include "scene/json/input_error.h"

namespace deflect {
namespace {

template <std::size_t N>
std::vector<Vec<N>> read_points(ObjectReader& r, const std::string& key) {
  (void)r.required(key);
  std::vector<Vec<N>> out;
  const std::string at = r.pointer(key);
  for (std::size_t k = 0, n = read_array_size(r.document(), at); k < n; ++k) {
    const std::string element = at + "/" + std::to_string(k);
    if constexpr (N == 2) out.push_back(read_vec2(r.document(), element));
    else out.push_back(read_vec3(r.document(), element));
  }
  return out;
}

}  // namespace

template <std::size_t N>
std::vector<DeflectorN<N>> read_chain(ObjectReader& r, const std::string& where, std::size_t max_deflectors) {
  ChainSpecN<N> spec;
  spec.points = read_points<N>(r, "points");
  spec.radius = r.required_number("radius");
  spec.spacing = r.number("spacing", spec.spacing);
  spec.max_deflectors = max_deflectors;
  r.finish();
  if (spec.points.size() < 2) fail_at(r.loc("points"), where + "/points: a chain needs at least two points");
  if (!(spec.radius > 0)) fail_at(r.loc("radius"), where + "/radius: must be positive");
  if (!(spec.spacing > 0 && spec.spacing < kFoldoverBound))
    fail_at(r.loc("spacing"), fmt::format("{}/spacing: must lie in (0, {:.4f}) of the radius", where, kFoldoverBound));
  std::vector<DeflectorN<N>> chain;
  try {
    chain = build_chain(spec);
  } catch (const std::invalid_argument& e) {
    fail_at(r.loc("points"), where + ": " + e.what());
  }
  for (const DeflectorN<N>& d : chain)
    if (const auto problem = deflector_bounds_problem(d))
      fail_at(r.loc(problem->key == std::string("radius") ? "radius" : "points"),
              where + ": a deflector of the chain is out of bounds: its " + problem->what);
  return chain;
}

template std::vector<DeflectorN<2>> read_chain(ObjectReader&, const std::string&, std::size_t);
template std::vector<DeflectorN<3>> read_chain(ObjectReader&, const std::string&, std::size_t);

}  // namespace deflect
