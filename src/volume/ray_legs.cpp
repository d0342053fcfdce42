#include "volume/ray_legs.h"

#include <limits>

namespace deflect {

namespace {

// dt/ds along a leg: 1 on a straight one (there s and t are the same length).
double rate_of(const RayLeg& leg) {
  return leg.curved ? (leg.length > 0 ? (leg.t1 - leg.t0) / leg.length : 0.0) : 1.0;
}

}  // namespace

double t_at_arc_length(const std::vector<RayLeg>& legs, std::size_t j, double s) {
  while (j > 0 && s < legs[j].s0) --j;
  while (j + 1 < legs.size() && s > legs[j].s0 + legs[j].length) ++j;
  return legs[j].t0 + (s - legs[j].s0) * rate_of(legs[j]);
}

double ray_length_of_cell(const std::vector<RayLeg>& legs, std::size_t j, double s, double h) {
  return ray_length_of_span(legs, j, s - 0.5 * h, s + 0.5 * h);
}

double ray_length_of_span(const std::vector<RayLeg>& legs, std::size_t j, double s_lo, double s_hi) {
  return t_at_arc_length(legs, j, s_hi) - t_at_arc_length(legs, j, s_lo);
}

RayLegStats build_ray_legs(const DeflectorField& field, const Ray& ray, double t_end, const Tolerance& tolerance,
                           std::size_t max_pieces, RayLegScratch& scratch, std::vector<RayLeg>& out,
                           bool straight) {
  out.clear();
  RayLegStats stats;
  if (straight || field.empty()) {
    out.push_back({0.0, t_end, {}, {}, 0.0, t_end, false});
    return stats;
  }
  const CurvedRay curved(field, ray, {0.0, t_end}, scratch.curved);
  double s = 0;
  PieceBudget budget{max_pieces};  // one budget for the whole ray, as for surfaces
  for (const RayPart& part : curved.parts()) {
    if (!part.curved) {
      const double length = part.range.hi - part.range.lo;
      out.push_back({part.range.lo, part.range.hi, {}, {}, s, length, false});
      s += length;
      continue;
    }
    auto& poly = scratch.polyline;
    poly.clear();
    budget.spend(curved.flatten(part, tolerance, budget.grant(), poly));
    for (std::size_t k = 0; k + 1 < poly.size(); ++k) {
      const double length = deflect::length(poly[k + 1].q - poly[k].q);
      out.push_back({poly[k].t, poly[k + 1].t, poly[k].q, poly[k + 1].q, s, length, true});
      s += length;
    }
  }
  stats.truncated = budget.exhausted;
  return stats;
}

}  // namespace deflect
