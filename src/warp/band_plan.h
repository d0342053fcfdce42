#pragma once
// The warp works on bands of rows. For each band this finds, once, which
// deflectors can act on its pixels, as a small DeflectorField2 of its own, and
// how many input rows must be decoded before the band can be sampled.
//
// Why a field per band: DeflectorField2::transform looks the primary
// deflector up in the field's BVH for every point. A band meets only a few of
// the discs, so the same walk over a field of just those is much cheaper and,
// as argued at plan_bands(), gives bit-for-bit the same T_all.
#include <memory>
#include <vector>

#include "core/deflector_field.h"
#include "warp/warp_options.h"

namespace deflect::warp {

struct Band {
  int y0 = 0, y1 = 0;  // output rows [y0, y1)
  // Input rows [0, rows_needed) must be ready before the band is warped.
  int rows_needed = 0;
  // The deflectors that can move a point of the band, in their original
  // order; nullptr when none can (the band is a copy).
  std::shared_ptr<const DeflectorField2> field;
};

inline constexpr int kBandRows = 16;

std::vector<Band> plan_bands(const DeflectorField2& field, int width, int height, const WarpOptions& options,
                             int band_rows = kBandRows);

// Output pixels [x0, x1) of a row that some disc may cover; sorted, disjoint,
// clipped to [0, width). Pixels outside every span are not moved by T_all.
// `only` is the index (in `field`) of the one deflector that can act on the
// span, when there is exactly one and no later deflector overlaps it; then
// T_all = that deflector's transform on the whole span (see row_spans()).
struct Span {
  int x0, x1;
  int only = -1;
};
// `reach` widens the row to [y + 0.5 - reach, y + 0.5 + reach]: 0.5 when
// points anywhere in the pixel are transformed (supersampling), else 0.
void row_spans(const DeflectorField2& field, int y, int width, double reach, std::vector<Span>& spans);

}  // namespace deflect::warp
