#pragma once
// Colours between the points of a ParaView colour map, as ParaView blends
// them: in the map's "ColorSpace", on its display (sRGB) values. The importer
// samples each segment this way, so that the piecewise-linear function the
// renderer keeps (in linear light) shows ParaView's colours between the
// points too, not only at them.
#include <optional>
#include <string_view>

#include "core/vec.h"

namespace deflect {

enum class ParaViewColorSpace {
  Rgb,        // the display values blended as they are (ParaView's default)
  Lab,        // CIE L*a*b* (also for "Lab/CIEDE2000")
  Diverging,  // Moreland's Msh blend, white between two saturated ends ("Cool to Warm")
  Hsv,        // hue the short way round
  Step,       // the left point's colour up to the next point
};

// The space a map's "ColorSpace" names (case as ParaView writes it, any case accepted).
std::optional<ParaViewColorSpace> paraview_color_space(std::string_view name);

// The display colour a fraction f in [0, 1] of the way from display colour a to b.
Vec3 blend_display_colors(ParaViewColorSpace space, const Vec3& a, const Vec3& b, double f);

}  // namespace deflect
