#include "warp/band_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace deflect::warp {
namespace {

// Input rows beyond a sample position that its filter reads.
int filter_margin(Filter f) {
  switch (f) {
    case Filter::Bilinear: return 1;
    case Filter::Bicubic: return 2;
    case Filter::Supersample: return 2;  // bilinear taps around points up to half a pixel off the centre
  }
  return 2;
}

// Deflectors that can act on a point of rows [y0, y1): those whose disc meets
// the rows, then, transitively, the later ones that meet one of those.
std::vector<std::uint32_t> acting_on_rows(const DeflectorField2& field, int y0, int y1) {
  std::vector<std::uint32_t> ids;
  const double huge = 1e300;
  field.bvh().for_each_overlapping_box(Vec2{{-huge, static_cast<double>(y0)}},
                                       Vec2{{huge, static_cast<double>(y1)}}, [&](std::uint32_t i) {
                                         const auto& d = field.deflectors()[i];
                                         if (d.center[1] + d.radius >= y0 && d.center[1] - d.radius <= y1)
                                           ids.push_back(i);
                                       });
  std::vector<char> seen(field.size(), 0);
  for (auto i : ids) seen[i] = 1;
  for (std::size_t k = 0; k < ids.size(); ++k)
    for (std::uint32_t j : field.later_overlaps(ids[k]))
      if (!seen[j]) {
        seen[j] = 1;
        ids.push_back(j);
      }
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace

// Why the band's own field gives the same T_all as the whole one, bit for bit:
// walk() starts at the smallest index whose disc holds p; every disc holding a
// point of the band meets its rows, so it is in the band's field and the start
// is the same. Each step then applies the same deflector (same numbers) and
// looks for the first later overlapping disc holding the new point; the band's
// field holds every later overlap of its members (the closure above), in the
// same order, so it finds the same one. The containment and overlap tests are
// the same expressions on the same numbers.
std::vector<Band> plan_bands(const DeflectorField2& field, int width, int height, const WarpOptions& options,
                             int band_rows) {
  std::vector<Band> bands;
  const int margin = filter_margin(options.filter);
  std::vector<std::uint32_t> previous;
  std::shared_ptr<const DeflectorField2> previous_field;
  for (int y0 = 0; y0 < height; y0 += band_rows) {
    Band b;
    b.y0 = y0;
    b.y1 = std::min(height, y0 + band_rows);
    b.rows_needed = std::min(height, b.y1 + margin);
    std::vector<std::uint32_t> ids = acting_on_rows(field, b.y0, b.y1);
    if (!ids.empty()) {
      if (ids == previous) {
        b.field = previous_field;
      } else {
        std::vector<Deflector2> ds;
        for (auto i : ids) ds.push_back(field.deflectors()[i]);
        b.field = std::make_shared<const DeflectorField2>(std::move(ds));
        previous = std::move(ids);
        previous_field = b.field;
      }
      // A step of T moves a point by at most |G| (and under the foldover bound
      // keeps it in the disc), so samples stay within R + |G| of a centre.
      bool leaves_image = false;
      for (const auto& d : b.field->deflectors()) {
        const double reach = d.radius + length(d.gravity) + margin;
        const double bottom = std::ceil(d.center[1] + reach);
        b.rows_needed = std::max(b.rows_needed, static_cast<int>(std::min<double>(height, bottom)));
        leaves_image = leaves_image || d.center[0] - reach < 0 || d.center[1] - reach < 0 ||
                       d.center[0] + reach > width || d.center[1] + reach > height;
      }
      // Wrapped samples can come from the far side: wait for the whole image.
      if (leaves_image && options.border == Border::Wrap) b.rows_needed = height;
    }
    bands.push_back(std::move(b));
  }
  return bands;
}

// A span made of one disc's chord, when that disc overlaps no later one: the
// walk can only start at that disc (any other disc holding a pixel of the
// span would have its chord merged in) and stops after it (no later overlap),
// so T_all(p) = T_d(p) inside the disc. Outside it, at the span's slack
// pixels, T_d(p) = p + G * 0 = p, which is T_all(p) too. Bit for bit, then.
void row_spans(const DeflectorField2& field, int y, int width, double reach, std::vector<Span>& spans) {
  spans.clear();
  const double py = y + 0.5;
  for (std::uint32_t i = 0; i < field.size(); ++i) {
    const auto& d = field.deflectors()[i];
    const double dy = std::max(0.0, std::abs(py - d.center[1]) - reach);  // nearest point of the row's extent
    const double h2 = d.radius * d.radius - dy * dy;
    if (h2 < 0) continue;
    const double half = std::sqrt(h2);
    // Pixel i is inside when |i + 0.5 - cx| <= half; one pixel of slack each
    // side absorbs rounding in the square root and the half pixel a
    // supersample can lie off the centre (T is the identity there).
    const double lo = std::floor(d.center[0] - half - 0.5) - 1;
    const double hi = std::ceil(d.center[0] + half - 0.5) + 2;
    const int x0 = static_cast<int>(std::clamp(lo, 0.0, static_cast<double>(width)));
    const int x1 = static_cast<int>(std::clamp(hi, 0.0, static_cast<double>(width)));
    if (x0 < x1) spans.push_back({x0, x1, field.later_overlaps(i).empty() ? static_cast<int>(i) : -1});
  }
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.x0 < b.x0; });
  std::size_t n = 0;
  for (const Span& s : spans) {
    if (n > 0 && s.x0 <= spans[n - 1].x1) {
      spans[n - 1].x1 = std::max(spans[n - 1].x1, s.x1);
      spans[n - 1].only = -1;  // two discs meet here: the general walk
    } else {
      spans[n++] = s;
    }
  }
  spans.resize(n);
}

}  // namespace deflect::warp
