#include "volume/transfer_function.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "volume/paraview_color_space.h"

namespace deflect {
namespace {

// Piecewise-linear interpolation over points sorted by value.
template <typename Point, typename Get>
auto interpolate(const std::vector<Point>& points, double v, Get get) {
  if (v <= points.front().value) return get(points.front());
  if (v >= points.back().value) return get(points.back());
  const auto hi = std::upper_bound(points.begin(), points.end(), v,
                                   [](double x, const Point& p) { return x < p.value; });
  const auto lo = hi - 1;
  const double span = hi->value - lo->value;
  const double f = span > 0 ? (v - lo->value) / span : 1.0;
  return get(*lo) * (1.0 - f) + get(*hi) * f;
}

}  // namespace

TransferFunction::TransferFunction(std::vector<ColorPoint> colors, std::vector<OpacityPoint> opacities)
    : colors_(std::move(colors)), opacities_(std::move(opacities)) {
  if (colors_.empty()) throw std::invalid_argument("needs at least one colour point");
  if (opacities_.empty()) throw std::invalid_argument("needs at least one opacity point");
  for (const ColorPoint& p : colors_) {
    if (!std::isfinite(p.value)) throw std::invalid_argument("a colour point's value is not finite");
    for (int c = 0; c < 3; ++c)
      if (!(p.color[c] >= 0)) throw std::invalid_argument("colour components must not be negative");
  }
  for (const OpacityPoint& p : opacities_) {
    if (!std::isfinite(p.value)) throw std::invalid_argument("an opacity point's value is not finite");
    if (!(p.alpha >= 0 && p.alpha <= 1))
      throw std::invalid_argument(fmt::format("opacity {} lies outside [0, 1]", p.alpha));
  }
  // Stable: equal values keep their order, which makes a step (two points at one value).
  std::stable_sort(colors_.begin(), colors_.end(), [](const auto& a, const auto& b) { return a.value < b.value; });
  std::stable_sort(opacities_.begin(), opacities_.end(),
                   [](const auto& a, const auto& b) { return a.value < b.value; });
}

Vec3 TransferFunction::color(double value) const {
  return interpolate(colors_, value, [](const ColorPoint& p) { return p.color; });
}
double TransferFunction::opacity(double value) const {
  return interpolate(opacities_, value, [](const OpacityPoint& p) { return p.alpha; });
}
double TransferFunction::lowest() const { return std::min(colors_.front().value, opacities_.front().value); }
double TransferFunction::highest() const { return std::max(colors_.back().value, opacities_.back().value); }

bool transfer_preset(std::string_view name, double lo, double hi, TransferFunction& out) {
  const auto at = [&](double f) { return lo + f * (hi - lo); };
  if (name == "grey") {
    out = TransferFunction({{at(0), {{0, 0, 0}}}, {at(1), {{1, 1, 1}}}}, {{at(0), 0.0}, {at(1), 1.0}});
  } else if (name == "skin") {
    out = TransferFunction({{at(0), {{0.80, 0.42, 0.30}}}, {at(1), {{0.95, 0.70, 0.55}}}},
                           {{at(0), 0.0}, {at(1), 0.3}});
  } else if (name == "bone") {
    out = TransferFunction({{at(0), {{0.85, 0.78, 0.62}}}, {at(1), {{1.0, 0.97, 0.90}}}},
                           {{at(0), 0.0}, {at(1), 0.95}});
  } else {
    return false;
  }
  return true;
}

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

ParaViewColorMap parse_paraview_colormap(const std::string& json_text, const std::string& name) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not valid JSON: ") + e.what());
  }
  if (doc.is_object()) doc = nlohmann::json::array({doc});
  if (!doc.is_array() || doc.empty()) throw std::invalid_argument("expected a ParaView preset list (a JSON array)");
  const nlohmann::json* entry = nullptr;
  std::vector<std::string> names;
  for (const auto& e : doc) {
    if (!e.is_object()) continue;
    const std::string n = e.value("Name", std::string());
    names.push_back(n);
    if (!entry && (name.empty() ? e.contains("RGBPoints") : n == name)) entry = &e;
  }
  if (!entry) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "\"" : ", \"") + n + "\"";
    throw std::invalid_argument(name.empty() ? "no entry has \"RGBPoints\""
                                             : fmt::format("no colour map named \"{}\" (the file has {})", name, known));
  }
  const auto numbers = [&](const char* key, std::size_t group) {
    std::vector<double> out;
    const auto it = entry->find(key);
    if (it == entry->end()) return out;
    if (!it->is_array()) throw std::invalid_argument(fmt::format("\"{}\" must be an array of numbers", key));
    for (const auto& x : *it) {
      if (!x.is_number()) throw std::invalid_argument(fmt::format("\"{}\" must hold only numbers", key));
      out.push_back(x.get<double>());
    }
    if (out.size() % group != 0)
      throw std::invalid_argument(fmt::format("\"{}\" must hold groups of {} numbers", key, group));
    return out;
  };
  // In order of value, as ParaView writes them (equal values make a step).
  const auto in_order = [](const std::vector<double>& groups, const char* key) {
    for (std::size_t k = 4; k < groups.size(); k += 4)
      if (groups[k] < groups[k - 4])
        throw std::invalid_argument(fmt::format("\"{}\": value {} (point {}) comes after {}; list the points in order "
                                                "of value",
                                                key, groups[k], k / 4, groups[k - 4]));
  };
  ParaViewColorMap map;
  map.name = entry->value("Name", std::string());
  const std::vector<double> rgb = numbers("RGBPoints", 4);
  if (rgb.empty()) throw std::invalid_argument("the colour map has no \"RGBPoints\" (indexed maps are not supported)");
  in_order(rgb, "RGBPoints");
  // Between its points ParaView blends the display colours in the map's
  // ColorSpace (RGB when it names none). Each segment is sampled that way,
  // 16 pieces, so the linear-light function kept shows the same colours.
  const std::string space_name = entry->contains("ColorSpace") && (*entry)["ColorSpace"].is_string()
                                     ? (*entry)["ColorSpace"].get<std::string>()
                                     : std::string("RGB");
  const std::optional<ParaViewColorSpace> space = paraview_color_space(space_name);
  if (!space)
    throw std::invalid_argument(fmt::format("\"ColorSpace\": \"{}\" is not one deflect knows (RGB, Lab, Diverging, "
                                            "HSV, Step)",
                                            space_name));
  const auto linear = [](const Vec3& display) {
    return Vec3{{srgb_to_linear(display[0]), srgb_to_linear(display[1]), srgb_to_linear(display[2])}};
  };
  constexpr int kPieces = 16;
  for (std::size_t k = 0; k < rgb.size(); k += 4) {
    const Vec3 here{{rgb[k + 1], rgb[k + 2], rgb[k + 3]}};
    map.colors.push_back({rgb[k], linear(here)});
    if (k + 4 >= rgb.size() || !(rgb[k + 4] > rgb[k])) continue;  // the last point, or a step
    const Vec3 next{{rgb[k + 5], rgb[k + 6], rgb[k + 7]}};
    if (*space == ParaViewColorSpace::Step) {
      map.colors.push_back({rgb[k + 4], linear(here)});
      continue;
    }
    for (int j = 1; j < kPieces; ++j) {
      const double f = static_cast<double>(j) / kPieces;
      map.colors.push_back({rgb[k] + (rgb[k + 4] - rgb[k]) * f, linear(blend_display_colors(*space, here, next, f))});
    }
  }
  const std::vector<double> points = numbers("Points", 4);
  in_order(points, "Points");
  for (std::size_t k = 0; k < points.size(); k += 4) map.opacities.push_back({points[k], points[k + 1]});
  return map;
}

}  // namespace deflect
