#pragma once
// How far a flattened curved ray may stray from the true curve T(L(t)).
// The default grows with distance along the sight ray so that it stays a fixed
// fraction of a pixel's footprint (perspective), or is constant (orthographic).
namespace deflect {

struct Tolerance {
  double absolute = 1e-3;      // world units at t = 0
  double per_distance = 0.0;   // extra world units per unit of ray parameter
  double at(double t) const { return absolute + per_distance * (t > 0 ? t : 0.0); }
};

}  // namespace deflect
