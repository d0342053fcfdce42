#include "geometry/csg.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace deflect {
namespace {

// Restart a child's search just past its last hit. The gap must exceed the
// children's root accuracy (1e-10 for sphere tracing) or the same hit comes back,
// and grow with t because the rounding of ray.at(t) does.
double just_past(double t) { return t + 1e-9 * std::max(1.0, std::abs(t)); }

// Every accepted or rejected candidate consumes one child hit; real rays meet a
// handful, so this only stops pathological children that keep reporting hits.
constexpr int kMaxCandidates = 4096;

}  // namespace

Csg::Csg(CsgOp op, ShapePtr a, ShapePtr b) : op_(op), a_(std::move(a)), b_(std::move(b)) {
  if (!a_ || !b_) throw std::invalid_argument("Csg needs two child shapes");
  bounds_ = combined_bounds();
}

bool Csg::accepts(bool from_a, const Vec3& p) const {
  const Shape& other = from_a ? *b_ : *a_;
  switch (op_) {
    case CsgOp::Union:
      return !other.inside(p);
    case CsgOp::Intersection:
      return other.inside(p);
    case CsgOp::Difference:
      return from_a ? !other.inside(p) : other.inside(p);
  }
  return false;
}

std::optional<double> Csg::intersect(const Ray& ray, Interval range) const {
  // The combined surface is made of child surface pieces: walk both children's
  // hits in order and return the first one the other child lets through. Only
  // the child whose hit was consumed is queried again.
  // The box only rejects misses early; children get the full range, so that a hit
  // on the box face is not lost to the rounding of the slab test.
  if (bounds_.is_empty() || bounds_.clip(ray, range).empty()) return std::nullopt;
  std::optional<double> ha = a_->intersect(ray, range);
  std::optional<double> hb = b_->intersect(ray, range);
  for (int i = 0; i < kMaxCandidates && (ha || hb); ++i) {
    const bool from_a = ha && (!hb || *ha <= *hb);
    const double t = from_a ? *ha : *hb;
    if (accepts(from_a, ray.at(t))) return t;
    const Interval rest{just_past(t), range.hi};
    auto& h = from_a ? ha : hb;
    h = rest.empty() ? std::nullopt : (from_a ? *a_ : *b_).intersect(ray, rest);
  }
  return std::nullopt;
}

Vec3 Csg::normal(const Vec3& p) const {
  // p lies on the child whose surface is nearer; nothing from intersect() is kept.
  const bool on_a = std::abs(a_->signed_distance(p)) <= std::abs(b_->signed_distance(p));
  if (on_a) return a_->normal(p);
  return op_ == CsgOp::Difference ? -b_->normal(p) : b_->normal(p);
}

bool Csg::inside(const Vec3& p) const {
  switch (op_) {
    case CsgOp::Union:
      return a_->inside(p) || b_->inside(p);
    case CsgOp::Intersection:
      return a_->inside(p) && b_->inside(p);
    case CsgOp::Difference:
      return a_->inside(p) && !b_->inside(p);
  }
  return false;
}

Bounds Csg::bounds() const { return bounds_; }

Bounds Csg::combined_bounds() const {
  const Bounds ba = a_->bounds(), bb = b_->bounds();
  switch (op_) {
    case CsgOp::Union: {
      Bounds u = ba;
      u.extend(bb);
      return u;
    }
    case CsgOp::Intersection:
      return {max(ba.lo, bb.lo), min(ba.hi, bb.hi)};
    case CsgOp::Difference:
      return ba;
  }
  return ba;
}

double Csg::signed_distance(const Vec3& p) const {
  const double da = a_->signed_distance(p), db = b_->signed_distance(p);
  switch (op_) {
    case CsgOp::Union:
      return std::min(da, db);
    case CsgOp::Intersection:
      return std::max(da, db);
    case CsgOp::Difference:
      return std::max(da, -db);
  }
  return da;
}

}  // namespace deflect
