#pragma once
// Shared inputs for the benchmarks: a deterministic random source, deflectors
// scattered over a region at a chosen density, and the box-bump example scene.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "core/deflector.h"
#include "scene/scene_loader.h"

namespace deflect::bench {

// splitmix64: the same numbers on every platform and standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t x = (state_ += 0x9e3779b97f4a7c15ull);
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

template <std::size_t N>
Vec<N> uniform_in_box(Rng& rng, const Vec<N>& lo, const Vec<N>& hi) {
  Vec<N> p;
  for (std::size_t i = 0; i < N; ++i) p[i] = rng.uniform(lo[i], hi[i]);
  return p;
}

// Uniform in the unit ball, by rejection.
template <std::size_t N>
Vec<N> uniform_in_unit_ball(Rng& rng) {
  for (;;) {
    const Vec<N> p = uniform_in_box<N>(rng, splat<N>(-1.0), splat<N>(1.0));
    if (length_squared(p) <= 1.0) return p;
  }
}

// Volume of the unit ball in 2-D or 3-D.
template <std::size_t N>
constexpr double unit_ball_volume() {
  return N == 2 ? std::numbers::pi : 4.0 / 3.0 * std::numbers::pi;
}

// How a set of deflectors fills a region.
struct ScatterSpec {
  Vec3 lo, hi;                // centres lie uniformly in this box
  double mean_overlap = 1.0;  // fields holding a point of the box, on average (nominal)
  double strength = 0.3;      // |G| / R of every deflector, random direction
};

// n deflectors, all of one radius, chosen so that the fields' total volume is
// mean_overlap times the box; centres are uniform in the box. 10 big ones and
// 10,000 small ones cover the region about equally densely (big balls lose more
// of their volume over the box's faces, so 10 come out a little sparser).
inline std::vector<Deflector> scatter_deflectors(std::size_t n, const ScatterSpec& spec, std::uint64_t seed) {
  double volume = 1.0;
  for (std::size_t i = 0; i < 3; ++i) volume *= spec.hi[i] - spec.lo[i];
  const double radius = std::cbrt(spec.mean_overlap * volume / (static_cast<double>(n) * unit_ball_volume<3>()));
  Rng rng(seed);
  std::vector<Deflector> out(n);
  for (Deflector& d : out) {
    d.center = uniform_in_box<3>(rng, spec.lo, spec.hi);
    d.gravity = normalize(uniform_in_unit_ball<3>(rng)) * (spec.strength * radius);
    d.radius = radius;
  }
  return out;
}

// A scene-file override "deflectors=[...]" holding exactly these deflectors.
inline std::string deflectors_override(const std::vector<Deflector>& deflectors) {
  std::string s = "deflectors=[";
  char buf[512];
  for (std::size_t k = 0; k < deflectors.size(); ++k) {
    const Deflector& d = deflectors[k];
    std::snprintf(buf, sizeof buf,
                  "%s{\"center\":[%.17g,%.17g,%.17g],\"gravity\":[%.17g,%.17g,%.17g],\"radius\":%.17g}",
                  k ? "," : "", d.center[0], d.center[1], d.center[2], d.gravity[0], d.gravity[1],
                  d.gravity[2], d.radius);
    s += buf;
  }
  return s + "]";
}

inline std::string example_path(const char* name) { return std::string(DEFLECT_SOURCE_DIR) + "/examples/" + name; }

// The box-bump example at benchmark size: 320x240, one sample per pixel.
inline LoadedScene load_box_bump(std::vector<std::string> extra_overrides = {}) {
  LoadOptions options;
  options.overrides = {"film/width=320", "film/height=240", "film/spp=1"};
  for (auto& o : extra_overrides) options.overrides.push_back(std::move(o));
  return load_scene(example_path("box_bump.json"), options);
}

// Where the frame and flattening benchmarks scatter their extra deflectors:
// a slab over the top of the box, which covers part of the 320x240 image.
inline ScatterSpec box_bump_scatter() { return {{{-1.2, 0.2, -1.2}}, {{1.2, 1.4, 1.2}}, 1.0, 0.3}; }

// The box-bump deflector(s) followed by n scattered ones (n = 0: the example as is).
inline std::vector<Deflector> box_bump_with_extra(std::size_t n) {
  std::vector<Deflector> all = load_box_bump().scene.field.deflectors();
  if (n > 0)
    for (const Deflector& d : scatter_deflectors(n, box_bump_scatter(), 0xb0cb0b + n)) all.push_back(d);
  return all;
}

}  // namespace deflect::bench
