#pragma once
// The point of a triangle closest to p (Ericson, Real-Time Collision Detection,
// 5.1.5): classify p against the triangle's Voronoi regions, corners first,
// then edges, then the face. Used for a mesh's normal(p) and distance, and by
// the baker to find the deflector fields a triangle reaches.
#include "core/vec.h"

namespace deflect {

struct TrianglePoint {
  Vec3 point;
  double u = 0, v = 0;  // point = (1 - u - v) a + u b + v c
};

inline TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {a, 0, 0};
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {b, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double s = d1 / (d1 - d3);
    return {a + ab * s, s, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {c, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double s = d2 / (d2 - d6);
    return {a + ac * s, 0, s};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double s = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + (c - b) * s, 1 - s, s};
  }
  const double denom = va + vb + vc;
  if (!(denom != 0)) return {a, 0, 0};  // degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return {a + ab * v + ac * w, v, w};
}

}  // namespace deflect
