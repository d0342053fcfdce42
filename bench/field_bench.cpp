// The composite T_all = T_n o ... o T_0 of a field, per point, for 10 and 10,000
// deflectors scattered over the same 20 x 20 x 20 box at the same density (the
// fields' volumes sum to the box's, so a point meets about one field, and 0-3
// nearly always). The BVH walk (DeflectorField::transform) should cost about
// the same for both; the brute-force reference applies every deflector in turn
// (outside its ball each is the identity), which is what the BVH saves.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include "bench_util.h"
#include "core/deflector_field.h"

namespace deflect::bench {
namespace {

constexpr std::size_t kPoints = 4096;  // a power of two: the index wraps with a mask

ScatterSpec field_region() { return {{{0, 0, 0}}, {{20, 20, 20}}, 1.0, 0.3}; }

struct FieldCase {
  DeflectorField field;
  std::vector<Vec3> points;
  double fields_per_point = 0;  // mean number of deflectors acting on a point
};

// Built once per size and kept: building the 10,000-deflector field is not timed.
const FieldCase& field_case(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<FieldCase>> cache;
  auto& slot = cache[n];
  if (!slot) {
    slot = std::make_unique<FieldCase>();
    const ScatterSpec spec = field_region();
    slot->field = DeflectorField(scatter_deflectors(n, spec, 42 + n));
    Rng rng(7);
    slot->points.resize(kPoints);
    std::size_t acting = 0;
    for (auto& p : slot->points) {
      p = uniform_in_box<3>(rng, spec.lo, spec.hi);
      slot->field.walk(p, [&](std::uint32_t, const Vec3&) { ++acting; });
    }
    slot->fields_per_point = static_cast<double>(acting) / kPoints;
  }
  return *slot;
}

// The reference: every deflector in index order, no acceleration structure.
Vec3 brute_force_transform(const std::vector<Deflector>& deflectors, Vec3 p) {
  for (const Deflector& d : deflectors) p = d.transform(p);
  return p;
}

void add_counters(benchmark::State& state, const FieldCase& c) {
  state.SetItemsProcessed(state.iterations());
  state.counters["fields/pt"] = c.fields_per_point;
  state.counters["radius"] = c.field.deflectors().front().radius;
}

void BM_FieldTransform(benchmark::State& state) {
  const FieldCase& c = field_case(static_cast<std::size_t>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.field.transform(c.points[i]));
    i = (i + 1) & (kPoints - 1);
  }
  add_counters(state, c);
}

void BM_FieldTransformBruteForce(benchmark::State& state) {
  const FieldCase& c = field_case(static_cast<std::size_t>(state.range(0)));
  const auto& deflectors = c.field.deflectors();
  // Both must compute the same map (checked outside the timed loop).
  double worst = 0.0;
  for (const auto& p : c.points)
    worst = std::max(worst, length(brute_force_transform(deflectors, p) - c.field.transform(p)));
  if (worst > 1e-12) {
    state.SkipWithError("BVH walk and brute force disagree");
    return;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(brute_force_transform(deflectors, c.points[i]));
    i = (i + 1) & (kPoints - 1);
  }
  add_counters(state, c);
}

BENCHMARK(BM_FieldTransform)->ArgName("deflectors")->Arg(10)->Arg(10000);
BENCHMARK(BM_FieldTransformBruteForce)->ArgName("deflectors")->Arg(10)->Arg(10000);

}  // namespace
}  // namespace deflect::bench
