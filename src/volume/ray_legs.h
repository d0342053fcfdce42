#pragma once
// A sight ray as a volume sees it: a chain of straight legs in the volume's
// (undeformed) space. A straight part of the ray is one leg, q = L(t); a
// curved part is its flattened polyline, one leg per chord, along which q and
// t both move linearly. Each leg knows the arc length s of q from the start of
// the ray, so samples can sit at equal distances along the whole curve.
#include <vector>

#include "core/curved_ray.h"

namespace deflect {

struct RayLeg {
  double t0 = 0, t1 = 0;  // sight-ray parameters at the leg's ends
  Vec3 q0, q1;            // the points shown there (curved legs; straight legs use L(t))
  double s0 = 0;          // arc length of q from the ray's start to q0
  double length = 0;      // arc length of the leg (t1 - t0 for a straight leg; may be infinite)
  bool curved = false;
};

struct RayLegScratch {
  CurvedRayScratch curved;
  std::vector<PolylineVertex> polyline;
};

struct RayLegStats {
  bool truncated = false;  // a curved part ran out of flattening pieces
};

// The sight-ray length that a sample at arc length `s` on legs[j] stands
// for: the t that its cell of the lattice, [s - h/2, s + h/2] in arc length,
// covers along the chain (deflectors.md: the length between one sample and
// the next). The cells tile the chain, so the lengths of a ray's samples add
// up to the t it runs through, however short its chords are against h.
// Beyond the chain's ends the end legs' rates go on.
double ray_length_of_cell(const std::vector<RayLeg>& legs, std::size_t j, double s, double h);
// The sight-ray length of the arc lengths [s_lo, s_hi], the search starting at legs[j].
double ray_length_of_span(const std::vector<RayLeg>& legs, std::size_t j, double s_lo, double s_hi);
// The sight-ray parameter t at arc length s, the search for its leg starting
// at legs[j] (beyond the chain's ends the end legs' rates go on).
double t_at_arc_length(const std::vector<RayLeg>& legs, std::size_t j, double s);

// The legs of `ray` (unit direction) over [0, t_end). Curved parts are
// flattened within `tolerance`, at most `max_pieces` chords for the whole ray.
// `straight`: the caller knows the ray crosses no deflector's ball (a tile the
// renderer's cone test cleared), so its one leg is made without a CurvedRay.
RayLegStats build_ray_legs(const DeflectorField& field, const Ray& ray, double t_end, const Tolerance& tolerance,
                           std::size_t max_pieces, RayLegScratch& scratch, std::vector<RayLeg>& out,
                           bool straight = false);

}  // namespace deflect
