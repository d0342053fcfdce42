#pragma once
// Walks the samples of one volume along a sight ray's legs: samples sit at arc
// lengths s_k = (k + 1/2) h from the ray's start, h the volume's step, so they
// are equidistant in the volume's own space along straight and curved parts
// alike, and a ray leaving one leg continues the same lattice on the next.
// Straight legs go brick by brick: a brick the caller calls skippable is
// crossed without sampling, any other is sampled in one tight run. Each leg
// is first clipped to `region` (index space, within the grid's extent): the
// part of the volume that can show at all. The chords
// of curved parts are short (a sample or two each), so there each sample just
// checks its brick.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "geometry/bounds.h"
#include "volume/ray_legs.h"
#include "volume/scene_volume.h"

namespace deflect {

struct MarchSample {
  float x, y, z;      // index-space position, inside the grid's extent
  double t;           // sight-ray parameter
  const RayLeg* leg;  // the leg it lies on
};

// Clamped into [0, hi] with one maxss and one minss, written in the
// operand order those instructions take (std::clamp and std::max must keep
// -0 and NaN apart and compile to compare-and-mask sequences); this runs
// three times for every sample.
inline float clamp_to_extent(float v, float hi) {
  const float lo = v > 0.0f ? v : 0.0f;
  return lo < hi ? lo : hi;
}

// std::ceil without the library call baseline x86-64 makes for it (no
// roundsd before SSE4.1); exact for |v| < 2^52, where int64 holds the floor.
inline double ceil_of(double v) {
  if (!(std::abs(v) < 4503599627370496.0)) return std::ceil(v);
  const double t = static_cast<double>(static_cast<std::int64_t>(v));  // towards zero
  return t < v ? t + 1.0 : t;
}

inline bool box_holds(const Bounds& b, const Vec3& p) {
  return p[0] >= b.lo[0] && p[1] >= b.lo[1] && p[2] >= b.lo[2] && p[0] <= b.hi[0] && p[1] <= b.hi[1] && p[2] <= b.hi[2];
}

// Where the chain of legs is inside `box` (index space), in arc length s:
// from where it first enters to where it last leaves (or ends, at a surface).
// Legs are set up and clipped as march_volume does, so the lattice samples it
// takes are those in this range. Empty if the chain never enters the box.
inline Interval arc_lengths_in_box(const Bounds& box, const std::vector<RayLeg>& legs, const Ray& ray,
                                   const Affine3& to_index) {
  const Ray index_ray{to_index.apply(ray.origin), to_index.apply_direction(ray.direction)};
  const auto clipped = [&](const RayLeg& leg) {
    if (!leg.curved) return box.clip({index_ray.at(leg.t0), index_ray.direction}, {0.0, leg.length});
    if (!(leg.length > 0)) return Interval{1.0, 0.0};
    const Vec3 p0 = to_index.apply(leg.q0);
    return box.clip({p0, (to_index.apply(leg.q1) - p0) / leg.length}, {0.0, leg.length});
  };
  Interval out{1.0, 0.0};
  std::size_t first = 0;
  for (; first < legs.size(); ++first) {
    const Interval in = clipped(legs[first]);
    if (in.lo < in.hi) {
      out = {legs[first].s0 + in.lo, legs[first].s0 + in.hi};
      break;
    }
  }
  for (std::size_t j = legs.size(); j-- > first + 1;) {
    const Interval in = clipped(legs[j]);
    if (in.lo < in.hi) {
      out.hi = legs[j].s0 + in.hi;
      break;
    }
  }
  return out;
}

// skip(brick) -> bool; visit(const MarchSample&) -> bool (false stops the march).
template <typename Skip, typename Visit>
void march_volume(const SceneVolume& volume, const Bounds& region, const std::vector<RayLeg>& legs, const Ray& ray,
                  Skip&& skip, Visit&& visit) {
  const VolumeGrid& grid = volume.grid();
  const BrickMap& bricks = volume.bricks();
  const Affine3& to_index = grid.world_to_index();
  const Vec3 extent = grid.index_extent();
  const Bounds& box = region;
  // Nothing can show (an empty box would clip nothing: its slabs are inverted).
  if (box.is_empty()) return;
  const double h = volume.world_step();
  const float ex = static_cast<float>(extent[0]), ey = static_cast<float>(extent[1]), ez = static_cast<float>(extent[2]);
  const Ray index_ray{to_index.apply(ray.origin), to_index.apply_direction(ray.direction)};
  // The index-space end of the previous chord: the next chord starts there.
  const RayLeg* previous = nullptr;
  Vec3 previous_end;

  for (const RayLeg& leg : legs) {
    Vec3 p0, dp;  // index point at the leg's start, and its change per unit of s
    double dt_ds = 1.0;
    if (!leg.curved) {
      p0 = index_ray.at(leg.t0);
      dp = index_ray.direction;
      previous = nullptr;
    } else {
      p0 = previous && previous->t1 == leg.t0 ? previous_end : to_index.apply(leg.q0);
      previous_end = to_index.apply(leg.q1);
      previous = &leg;
      if (!(leg.length > 0)) continue;
      dp = (previous_end - p0) / leg.length;
      dt_ds = (leg.t1 - leg.t0) / leg.length;
    }
    // Chords wholly inside the volume need no clipping.
    Interval inside{0.0, leg.length};
    if (!leg.curved || !box_holds(box, p0) || !box_holds(box, previous_end)) {
      inside = box.clip({p0, dp}, inside);
      if (!(inside.lo < inside.hi)) continue;
    }
    const double u_end = inside.hi;  // arc length into the leg where it leaves the volume
    double k = std::ceil((leg.s0 + inside.lo) / h - 0.5);

    if (leg.curved) {
      for (double u = (k + 0.5) * h - leg.s0; u < u_end; u += h) {
        const float x = clamp_to_extent(static_cast<float>(p0[0] + dp[0] * u), ex);
        const float y = clamp_to_extent(static_cast<float>(p0[1] + dp[1] * u), ey);
        const float z = clamp_to_extent(static_cast<float>(p0[2] + dp[2] * u), ez);
        if (skip(bricks.brick_of(x, y, z))) continue;
        if (!visit(MarchSample{x, y, z, leg.t0 + u * dt_ds, &leg})) return;
      }
      continue;
    }
    // Straight legs: a 3-D DDA over the bricks (Amanatides & Woo), no division per brick.
    Vec3 p = p0 + dp * inside.lo;
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a], 0.0, extent[a]);
    std::array<int, 3> cell = bricks.brick_coords(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]));
    double next[3], delta[3];
    int dir[3];
    for (int a = 0; a < 3; ++a) {
      const double lo = cell[a] * BrickMap::kBrick;
      dir[a] = dp[a] > 0 ? 1 : dp[a] < 0 ? -1 : 0;
      next[a] = dir[a] > 0   ? inside.lo + (lo + BrickMap::kBrick - p[a]) / dp[a]
                : dir[a] < 0 ? inside.lo + (lo - p[a]) / dp[a]
                             : std::numeric_limits<double>::infinity();
      delta[a] = dir[a] != 0 ? BrickMap::kBrick / std::abs(dp[a]) : 0.0;
    }
    const auto& count = bricks.bricks();
    const float step = static_cast<float>(h);
    const float dx = static_cast<float>(dp[0]) * step, dy = static_cast<float>(dp[1]) * step,
                dz = static_cast<float>(dp[2]) * step;
    for (;;) {
      const int axis = next[0] <= next[1] ? (next[0] <= next[2] ? 0 : 2) : (next[1] <= next[2] ? 1 : 2);
      const double u_exit = std::min(next[axis], u_end);
      // The lattice samples before u_exit.
      const double last = ceil_of((leg.s0 + u_exit) / h - 0.5) - 1.0;
      if (k <= last && !skip(bricks.brick_index(cell))) {
        // Float steps within one brick: a run is at most a few dozen samples.
        double u = (k + 0.5) * h - leg.s0;
        float x = static_cast<float>(p0[0] + dp[0] * u), y = static_cast<float>(p0[1] + dp[1] * u),
              z = static_cast<float>(p0[2] + dp[2] * u);
        // A brick a voxel or more clear of the grid's faces needs no clamps.
        const auto run = [&](auto clamp) __attribute__((always_inline)) {
          for (; k <= last; k += 1.0, u += h, x += dx, y += dy, z += dz)
            if (!visit(MarchSample{clamp(x, ex), clamp(y, ey), clamp(z, ez), leg.t0 + u * dt_ds, &leg})) return false;
          return true;
        };
        const bool go_on = bricks.interior(cell) ? run([](float v, float) { return v; })
                                                 : run([](float v, float hi) { return clamp_to_extent(v, hi); });
        if (!go_on) return;
      }
      k = std::max(k, last + 1.0);
      if (!(u_exit < u_end)) break;
      cell[axis] += dir[axis];
      if (cell[axis] < 0 || cell[axis] >= count[axis]) break;
      next[axis] += delta[axis];
    }
  }
}

// The same lattice, handed over in batches: the march tests each sample with
// keep(x, y, z) (for dvr: whether its cell can show at all), gathers the kept
// ones into `batch`, in ray order, and calls flush(batch) when it is full and
// at the end; flush says how large the next batch is, or stops the march.
// Batches let the caller work in passes (the values of all the batch's
// samples, then the few that show), so the loads of neighbouring samples
// overlap instead of each waiting behind the last one's branches; and a sample
// that is not kept costs its position and one bit test, written without a branch.
struct SampleBatch {
  // Small: the values of a batch are fetched before its first sample is
  // composited, and those past the point where the ray turns opaque are waste.
  static constexpr int kSize = 16;
  int count = 0;
  float x[kSize], y[kSize], z[kSize];  // index-space positions, inside the grid's extent
  double t[kSize];                     // sight-ray parameters
  const RayLeg* leg[kSize];            // the legs they lie on
};

// skip(brick) -> bool; keep(x, y, z) -> bool; flush(SampleBatch&) -> int: how
// many samples the next batch is to gather (at most SampleBatch::kSize; 0 stops the march).
// The lattice is march_volume's own, so the samples are the same.
template <typename Skip, typename Keep, typename Flush>
void march_volume_batched(const SceneVolume& volume, const Bounds& region, const std::vector<RayLeg>& legs,
                          const Ray& ray, SampleBatch& batch, Skip&& skip, Keep&& keep, Flush&& flush) {
  // The count lives in a local until a flush: in the batch (thread-local
  // memory) it would be stored and reloaded for every sample.
  int n = 0, size = SampleBatch::kSize;
  // Writes the sample into the next slot and keeps it there only if keep() says so.
  march_volume(volume, region, legs, ray, skip, [&](const MarchSample& s) __attribute__((always_inline)) {
    batch.x[n] = s.x, batch.y[n] = s.y, batch.z[n] = s.z, batch.t[n] = s.t, batch.leg[n] = s.leg;
    n += keep(s.x, s.y, s.z) ? 1 : 0;
    if (n < size) return true;
    batch.count = n;
    n = 0;  // after a stop too: nothing is left to flush below
    size = flush(batch);
    return size > 0;
  });
  batch.count = n;
  if (n > 0) flush(batch);
}

}  // namespace deflect
