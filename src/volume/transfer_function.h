#pragma once
// Transfer functions: piecewise-linear colour and opacity over data values,
// constant beyond the first and last points. Opacity is that of one
// voxel-length of material (VolumeGrid::voxel_length), so a function means the
// same whatever the sampling step; TransferTable bakes it for a step.
#include <string>
#include <string_view>
#include <vector>

#include "core/vec.h"

namespace deflect {

struct ColorPoint {
  double value = 0;
  Vec3 color;  // linear RGB, as material colours
};
struct OpacityPoint {
  double value = 0;
  double alpha = 0;  // in [0, 1]
};

class TransferFunction {
 public:
  TransferFunction() = default;
  // Points are sorted by value here; both lists need at least one point.
  // Throws std::invalid_argument on an empty list, a non-finite value or an
  // opacity outside [0, 1].
  TransferFunction(std::vector<ColorPoint> colors, std::vector<OpacityPoint> opacities);

  Vec3 color(double value) const;
  double opacity(double value) const;
  const std::vector<ColorPoint>& color_points() const { return colors_; }
  const std::vector<OpacityPoint>& opacity_points() const { return opacities_; }
  // The values every point lies in: beyond them the function is constant.
  double lowest() const;
  double highest() const;

 private:
  std::vector<ColorPoint> colors_{{0.0, {{1, 1, 1}}}};
  std::vector<OpacityPoint> opacities_{{0.0, 1.0}};
};

// The shapes of the presets, over `lo`..`hi` (the data's range by default):
//   grey: black to white, opacity rising linearly from 0 to 1;
//   skin: a flesh tone, opacity rising from 0 at lo to 0.3 at hi (a soft skin);
//   bone: ivory, opacity rising from 0 at lo to 0.95 at hi (a hard surface).
// Returns false for an unknown name.
bool transfer_preset(std::string_view name, double lo, double hi, TransferFunction& out);
inline constexpr const char* kTransferPresets[] = {"grey", "skin", "bone"};

// sRGB-encoded component to linear light (colour maps are written in sRGB).
double srgb_to_linear(double c);

// A ParaView colour-map preset file ("Save Preset" / ParaView's JSON list):
// the entry called `name` (the first when empty). "RGBPoints" give the colours
// (sRGB, converted to linear); "Points" (x, opacity, midpoint, sharpness), when
// present, the opacities, of which midpoint and sharpness are ignored.
// Throws std::invalid_argument with a message saying what is wrong.
struct ParaViewColorMap {
  std::string name;
  std::vector<ColorPoint> colors;
  std::vector<OpacityPoint> opacities;  // empty when the file has none
};
ParaViewColorMap parse_paraview_colormap(const std::string& json_text, const std::string& name);

}  // namespace deflect
