#include "volume/volume_integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "volume/volume_lighting.h"
#include "volume/volume_march.h"

namespace deflect {
namespace {

// Past this accumulated opacity, what lies behind could change a pixel by at
// most 1/128 of its light (two 8-bit steps). VTK's fixed-point caster stops at
// the same point (remaining opacity under 255/32767), so benchmarks against it
// compare the same work.
constexpr float kOpaque = 1.0f - 1.0f / 128.0f;

// Past this opacity a ray is likely to turn opaque within a few shown
// samples, and the values a full batch fetches beyond that point are waste
// (a sixth of all fetches in the MRI head): smaller batches from here.
constexpr float kNearlyOpaque = 0.5f;
constexpr int kNearlyOpaqueBatch = 8;

// The apparent normal at sight-ray parameter t: J^T grad V (paper 4.4, exactly).
Vec3 apparent_gradient(const Scene& scene, const VolumeGrid& grid, const Vec3& index_point, const Ray& ray, double t,
                       bool curved) {
  const Vec3 g = grid.world_gradient(index_point);
  return curved ? scene.field.jacobian(ray.at(t)).transposed() * g : g;
}

// J at sight-ray parameters along one leg, interpolated between its ends:
// the chord is within the flattening tolerance of the curve, and shading
// needs the Jacobian at many samples per chord but only two exact values.
class LegJacobian {
 public:
  LegJacobian(const DeflectorField& field, const Ray& ray) : field_(field), ray_(ray) {}
  Mat3 at(const RayLeg& leg, double t) {
    if (&leg != leg_) {
      // Consecutive chords share a vertex: reuse the far end's Jacobian.
      j0_ = leg_ && leg_->t1 == leg.t0 ? j1_ : field_.jacobian(ray_.at(leg.t0));
      j1_ = field_.jacobian(ray_.at(leg.t1));
      leg_ = &leg;
    }
    const double f = leg.t1 > leg.t0 ? (t - leg.t0) / (leg.t1 - leg.t0) : 0.0;
    Mat3 j;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) j(r, c) = j0_(r, c) + f * (j1_(r, c) - j0_(r, c));
    return j;
  }

 private:
  const DeflectorField& field_;
  const Ray& ray_;
  const RayLeg* leg_ = nullptr;
  Mat3 j0_, j1_;
};

// kBlend: the transfer table's way of looking values up (TransferTable::blends).
template <bool kBlend>
VolumeLayer integrate_dvr(const Scene& scene, const SceneVolume& volume, const std::vector<RayLeg>& legs,
                          const Ray& ray, SampleBatch& batch) {
  const VolumeGrid& grid = volume.grid();
  const TransferTable& table = volume.table();
  const ShadingVolume* shaded = volume.shading_volume();  // null: unshaded
  // Made at the first shaded sample: most rays never reach one.
  std::optional<VolumeLighting> lighting;
  LegJacobian jacobian(scene.field, ray);
  VolumeLayer out;
  float r = 0, g = 0, b = 0, a = 0;
  const CellMask::View mask = volume.cell_mask().view();
  const bool skip_empty = volume.settings().skip_empty;
  const double h = volume.world_step();
  // Where the ray is inside the volume's box (arc length), found at the
  // first shown sample: most rays never reach one.
  std::optional<Interval> inside_;
  const auto inside = [&]() -> const Interval& {
    if (!inside_) inside_ = arc_lengths_in_box({{}, grid.index_extent()}, legs, ray, grid.world_to_index());
    return *inside_;
  };
  // The sight-ray length a sample stands for, over h. Its cell of the lattice,
  // [s - h/2, s + h/2] in arc length, except at the ends of the stretch
  // inside the box (its faces, or a surface ending the ray there): the first
  // sample stands for all from the entry to its cell's far end, the last for
  // all from its cell's near end to the exit, so a ray's samples stand for
  // exactly the t it runs through the box, wherever the lattice falls (a
  // whole step each, a slab's opacity came out up to 0.03 off). Within the
  // stretch: the leg's dt/ds while the cell lies on one leg, else what the
  // cell covers along the chain (a chord shorter than h, or a straight leg's
  // end beside one).
  const auto length_over_step = [&](const RayLeg& leg, double t) {
    const double rate = leg.curved ? (leg.t1 - leg.t0) / leg.length : 1.0;
    const double u = rate > 0 ? (t - leg.t0) / rate : 0.0;  // arc length into the leg
    const double s_arc = leg.s0 + u;
    const std::size_t j = static_cast<std::size_t>(&leg - legs.data());
    // (The range comes from the same clipping as the samples; should rounding
    // ever leave it empty, the cells alone count.)
    const Interval& box = inside();
    const bool clipped = box.lo < box.hi;
    const bool first = clipped && s_arc - h < box.lo, last = clipped && s_arc + h >= box.hi;
    if (first || last) {
      const double lo = first ? std::min(box.lo, s_arc) : s_arc - 0.5 * h;
      const double hi = last ? std::max(box.hi, s_arc) : s_arc + 0.5 * h;
      return ray_length_of_span(legs, j, lo, hi) / h;
    }
    if (u >= 0.5 * h && u + 0.5 * h <= leg.length) return rate;
    return ray_length_of_cell(legs, j, s_arc, h) / h;
  };
  // A ray of one straight leg (most of them): s is t there, and only the
  // samples within a step of the box's faces stand for other than one step.
  const bool chained = legs.size() > 1;
  const auto at_an_end = [&](double t) { return t - h < inside().lo || t + h >= inside().hi; };
  constexpr int kSize = SampleBatch::kSize;
  // Two passes over a batch of samples in cells that can show: (1) their
  // values and transfer entries, keeping those of non-zero opacity (the list
  // is built without branches: write, then advance by the test's outcome);
  // (2) gradient, shading and compositing, in ray order, up to the opaque point.
  const auto keep = [&](float x, float y, float z) __attribute__((always_inline)) {
    return !skip_empty || mask.visible(x, y, z);
  };
  const auto flush = [&](const SampleBatch& s) {
    int shown[kSize];
    TransferTable::Place place[kSize];
    ShadingVolume::Float4 voxel[kSize];  // shaded: value and gradient of the shown samples
    int n = 0;
    if (shaded) {
      // The value from the shading volume, which holds it beside the gradient:
      // one fetch serves the test and the shading, instead of a fetch from the
      // grid and a second one from here. Bit for bit the grid's trilinear
      // value (the same operations on the same floats, lane by lane).
      for (int q = 0; q < s.count; ++q) {
        const ShadingVolume::Float4 v = shaded->sample(s.x[q], s.y[q], s.z[q]);
        const TransferTable::Place p = table.place_as<kBlend>(v[0]);
        shown[n] = q, place[n] = p, voxel[n] = v;
        n += table.alpha_as<kBlend>(p) > 0 ? 1 : 0;
      }
    } else {
      for (int q = 0; q < s.count; ++q) {
        const TransferTable::Place p = table.place_as<kBlend>(grid.sample(s.x[q], s.y[q], s.z[q]));
        shown[n] = q, place[n] = p;
        n += table.alpha_as<kBlend>(p) > 0 ? 1 : 0;
      }
    }
    // (2) In groups of four: colours and normals gathered into lanes, lit at
    // once, then composited in ray order up to the opaque point (so at most
    // three samples past it are lit for nothing).
    for (int c0 = 0; c0 < n; c0 += 4) {
      const int m = std::min(4, n - c0);
      Float4 cr, cg, cb, nx{}, ny{}, nz{};
      for (int l = 0; l < 4; ++l) {
        const int c = c0 + std::min(l, m - 1);  // spare lanes repeat the last sample
        const TransferTable::Entry e = table.entry_as<kBlend>(place[c]);
        cr[l] = e.r, cg[l] = e.g, cb[l] = e.b;
        if (!shaded) continue;
        const ShadingVolume::Float4& v = voxel[c];
        const RayLeg& leg = *s.leg[shown[c]];
        if (leg.curved && l < m) {
          const Vec3 normal = jacobian.at(leg, s.t[shown[c]]).transposed() * Vec3{{v[1], v[2], v[3]}};  // J^T grad V
          nx[l] = static_cast<float>(normal[0]), ny[l] = static_cast<float>(normal[1]),
          nz[l] = static_cast<float>(normal[2]);
        } else {
          nx[l] = v[1], ny[l] = v[2], nz[l] = v[3];
        }
      }
      if (shaded) {
        if (!lighting) lighting.emplace(scene.lights, volume.settings().shading, volume.specular(), ray.direction);
        if (lighting->four_wide()) {
          lighting->shade_two_sided4(cr, cg, cb, nx, ny, nz);
        } else {
          for (int l = 0; l < m; ++l) {
            float lr = cr[l], lg = cg[l], lb = cb[l];
            lighting->shade(lr, lg, lb, nx[l], ny[l], nz[l], ray, s.t[shown[c0 + l]], true);
            cr[l] = lr, cg[l] = lg, cb[l] = lb;
          }
        }
      }
      for (int l = 0; l < m; ++l) {
        const int q = shown[c0 + l];
        const TransferTable::Place p = place[c0 + l];
        const RayLeg& leg = *s.leg[q];
        // A sample standing for a ray-space length other than one step (paper, 4.3).
        float alpha = table.alpha_as<kBlend>(p);
        if (leg.curved || chained || at_an_end(s.t[q])) {
          const double ratio = length_over_step(leg, s.t[q]);
          if (leg.curved || ratio != 1.0) alpha = -std::expm1(-table.optical_depth_as<kBlend>(p) * static_cast<float>(ratio));
        }
        if (a == 0) out.t_first = s.t[q];
        const float w = (1.0f - a) * alpha;
        r += w * cr[l], g += w * cg[l], b += w * cb[l];
        a += w;
        if (!(a < kOpaque)) return 0;
      }
    }
    return a < kNearlyOpaque ? SampleBatch::kSize : kNearlyOpaqueBatch;
  };
  march_volume_batched(
      volume, volume.region(), legs, ray, batch,
      [&](std::size_t brick) { return skip_empty && !volume.brick_visible(brick); }, keep, flush);
  out.color = {{r, g, b}};
  out.alpha = a;
  return out;
}

VolumeLayer integrate_mip(const SceneVolume& volume, const std::vector<RayLeg>& legs, const Ray& ray) {
  const VolumeGrid& grid = volume.grid();
  const BrickMap& bricks = volume.bricks();
  float best = -std::numeric_limits<float>::infinity();
  double t_best = 0;
  march_volume(
      volume, volume.region(), legs, ray, [&](std::size_t brick) { return bricks.max(brick) <= best; },
      [&](const MarchSample& s) __attribute__((always_inline)) {
        const float v = grid.sample(s.x, s.y, s.z);
        if (v > best) best = v, t_best = s.t;
        return true;
      });
  VolumeLayer out;
  if (!std::isfinite(best)) return out;
  const TransferFunction& tf = volume.settings().transfer;
  out.alpha = tf.opacity(best);
  out.color = tf.color(best) * out.alpha;
  out.t_first = t_best;
  return out;
}

VolumeLayer integrate_iso(const Scene& scene, const SceneVolume& volume, const std::vector<RayLeg>& legs,
                          const Ray& ray, const Tolerance& chord_error) {
  const VolumeGrid& grid = volume.grid();
  const BrickMap& bricks = volume.bricks();
  const float iso = static_cast<float>(volume.settings().iso_value);
  const Vec3 extent = grid.index_extent();
  // The value the ray shows at t, on the true curve T_all(L(t)).
  const auto index_point = [&](double t) {
    Vec3 p = grid.world_to_index().apply(scene.field.transform(ray.at(t)));
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a], 0.0, extent[a]);
    return p;
  };
  // The stretch of the ray inside the box (arc length): the volume covers the
  // box alone, so that is where a crossing can lie, from the entry to the
  // exit (or a surface ending the ray inside it), not only between samples.
  const Interval in_box = arc_lengths_in_box({{}, extent}, legs, ray, grid.world_to_index());
  if (!(in_box.lo < in_box.hi)) return {};
  const double t_entry = t_at_arc_length(legs, 0, in_box.lo);
  const double t_exit = t_at_arc_length(legs, legs.size() - 1, in_box.hi);
  // The side the ray starts on is the value where it enters the box (on its
  // face, or at the eye inside it), not at the first sample: a crossing
  // between the two would be skipped. Outside the box there is no volume, so
  // a face is no iso-surface of its own.
  int side = grid.sample(index_point(t_entry)) >= iso ? 1 : 0;  // 0 below the iso-value, 1 at or above
  double t_prev = t_entry, t_hit = 0;
  bool found = false, curved = false;  // curved: whether to carry the gradient through J^T
  // Whether the curve crosses the iso-value between sight-ray parameters lo
  // and hi (samples on different sides: `now` is hi's), not past `limit`; if
  // so, t_hit is where.
  const auto crossing = [&](double lo, double hi, int now, double limit) {
    // Illinois regula falsi on f(t) = V(q(t)) - iso between the samples.
    const auto f = [&](double t) { return grid.sample(index_point(t)) - iso; };
    double f_lo = f(lo), f_hi = f(hi);
    // On a curved leg the samples lie on its chords, and the curve may
    // cross the iso-value a little before or after them: move the
    // bracket a sample spacing at a time until the curve's own values
    // straddle it. If they never do, the chords crossed where the curve
    // does not: march on.
    const double spacing = hi - lo;
    for (int k = 0; k < 4 && (f_lo >= 0) == (f_hi >= 0); ++k) {
      if ((f_lo >= 0) == (now == 1)) {  // the curve is past the iso-value already at lo
        hi = lo, f_hi = f_lo;
        lo = std::max(t_entry, lo - spacing), f_lo = f(lo);  // no volume before the entry
      } else if (hi < limit) {  // not yet at hi
        lo = hi, f_lo = f_hi;
        hi = std::min(hi + spacing, limit), f_hi = f(hi);
      }
    }
    if ((f_lo >= 0) == (f_hi >= 0)) return false;
    int last = 0;
    for (int it = 0; it < 40 && hi - lo > 1e-7 * (1.0 + hi); ++it) {
      const double m = f_lo == f_hi ? 0.5 * (lo + hi) : (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
      const double mid = m > lo && m < hi ? m : 0.5 * (lo + hi);
      const double f_mid = f(mid);
      if ((f_mid >= 0) == (f_lo >= 0)) {
        lo = mid, f_lo = f_mid;
        if (last == -1) f_hi *= 0.5;
        last = -1;
      } else {
        hi = mid, f_hi = f_mid;
        if (last == 1) f_lo *= 0.5;
        last = 1;
      }
    }
    t_hit = 0.5 * (lo + hi);
    found = true;
    curved = !scene.field.empty();  // J is the identity outside the fields
    return true;
  };
  // Samples on a curved leg lie on its chord, up to chord_error from the
  // curve, and a curve that grazes the surface can cross it where no chord
  // sample does (silhouettes came out as background). The side is the curve's
  // own: a chord sample's value is off from it by at most `slack`, so only a
  // sample that near the iso-value needs the curve's value (T_all at s.t); a
  // brick is skipped only when that holds for all of it. Straight legs are
  // exact.
  const ValueChangeBound& change = volume.value_change();
  const auto slack = [&](double t, std::size_t brick) {
    const double error = chord_error.at(t);
    if (!std::isfinite(error)) return std::numeric_limits<float>::infinity();  // a truncated ray
    // A little over the bound, for the floats the values are sampled in.
    return static_cast<float>(1.001 * change.per_world(brick, error) * error) + 1e-6f * (std::abs(iso) + 1.0f);
  };
  // Only curved legs inside the box need the slack: a field between the
  // camera and the volume leaves its bricks skipped as on a straight ray.
  const bool any_curved = std::any_of(legs.begin(), legs.end(), [&](const RayLeg& l) {
    return l.curved && l.s0 < in_box.hi && l.s0 + l.length > in_box.lo;
  });
  march_volume(
      volume, volume.region(), legs, ray,
      [&](std::size_t brick) {
        const float margin = any_curved ? slack(t_exit, brick) : 0.0f;  // the tolerance grows along the ray
        return side == 0 ? bricks.max(brick) + margin < iso : bricks.min(brick) - margin >= iso;
      },
      [&](const MarchSample& s) __attribute__((always_inline)) {
        const float v = grid.sample(s.x, s.y, s.z);
        int now = v >= iso ? 1 : 0;
        if (s.leg->curved && std::abs(v - iso) <= slack(s.t, bricks.brick_of(s.x, s.y, s.z)))
          now = grid.sample(index_point(s.t)) >= iso ? 1 : 0;
        if (now != side && crossing(t_prev, s.t, now, t_exit)) return false;
        side = now;
        t_prev = s.t;
        return true;
      });
  // The stretch from the last sample to where the ray leaves the box (or
  // meets a surface inside it, which ends the march) is searched too, against
  // the value there: an iso-surface within a step of the far face, or just in
  // front of a surface, shows.
  if (!found && t_exit > t_prev) {
    const int now = grid.sample(index_point(t_exit)) >= iso ? 1 : 0;
    if (now != side) crossing(t_prev, t_exit, now, t_exit);
  }
  VolumeLayer out;
  if (!found) return out;
  const Vec3 albedo = volume.settings().transfer.color(iso);
  const Vec3 normal = apparent_gradient(scene, grid, index_point(t_hit), ray, t_hit, curved);
  const VolumeLighting lighting(scene.lights, volume.settings().shading, volume.specular(), ray.direction);
  float r = static_cast<float>(albedo[0]), g = static_cast<float>(albedo[1]), b = static_cast<float>(albedo[2]);
  lighting.shade(r, g, b, normal, ray, t_hit, false);
  out.color = {{r, g, b}};
  out.alpha = 1.0;
  out.t_first = t_hit;
  return out;
}

}  // namespace

VolumeLayer integrate_volume(const Scene& scene, const SceneVolume& volume, const std::vector<RayLeg>& legs,
                             const Ray& ray, const Tolerance& chord_error) {
  switch (volume.settings().mode) {
    case VolumeMode::Dvr: {
      thread_local SampleBatch batch;  // 700 bytes: kept off the stack of every ray
      return volume.table().blends() ? integrate_dvr<true>(scene, volume, legs, ray, batch)
                                     : integrate_dvr<false>(scene, volume, legs, ray, batch);
    }
    case VolumeMode::Mip: return integrate_mip(volume, legs, ray);
    case VolumeMode::Iso: return integrate_iso(scene, volume, legs, ray, chord_error);
  }
  return {};
}

VolumeLayer integrate_volumes(const Scene& scene, const Ray& ray, double t_end, const Tolerance& tolerance,
                              VolumeScratch& scratch, bool straight) {
  const bool truncated = build_ray_legs(scene.field, ray, t_end, tolerance, scene.max_pieces_per_ray,
                                        scratch.leg_scratch, scratch.legs, straight)
                             .truncated;
  // A ray that ran out of pieces has chords coarser than the tolerance: no
  // bound on how far they stray.
  const Tolerance chord_error =
      truncated ? Tolerance{std::numeric_limits<double>::infinity(), 0.0} : tolerance;
  if (scene.volumes.size() == 1) {
    VolumeLayer layer = integrate_volume(scene, scene.volumes.front(), scratch.legs, ray, chord_error);
    layer.truncated = truncated;
    return layer;
  }
  auto& layers = scratch.layers;
  layers.clear();
  for (const SceneVolume& v : scene.volumes) {
    const VolumeLayer layer = integrate_volume(scene, v, scratch.legs, ray, chord_error);
    if (layer.alpha > 0) layers.push_back(layer);
  }
  std::sort(layers.begin(), layers.end(), [](const auto& x, const auto& y) { return x.t_first < y.t_first; });
  VolumeLayer out;
  for (const VolumeLayer& layer : layers) {
    if (out.alpha == 0) out.t_first = layer.t_first;
    out.color += layer.color * (1.0 - out.alpha);
    out.alpha += layer.alpha * (1.0 - out.alpha);
  }
  out.truncated = truncated;
  return out;
}

}  // namespace deflect
