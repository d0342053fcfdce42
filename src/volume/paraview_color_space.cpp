#include "volume/paraview_color_space.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/ascii_lower.h"

namespace deflect {
namespace {

constexpr double kPi = std::numbers::pi;

// sRGB's transfer curve, both ways, on one channel.
double to_linear(double c) { return c > 0.04045 ? std::pow((c + 0.055) / 1.055, 2.4) : c / 12.92; }
double to_display(double c) { return c > 0.0031308 ? 1.055 * std::pow(c, 1 / 2.4) - 0.055 : 12.92 * c; }

// CIE L*a*b* of a display sRGB colour, D65 white (0.9505, 1, 1.089).
constexpr double kWhite[3] = {0.9505, 1.0, 1.089};
double lab_f(double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; }
double lab_f_inverse(double f) { return f * f * f > 0.008856 ? f * f * f : (f - 16.0 / 116.0) / 7.787; }

Vec3 display_to_lab(const Vec3& display) {
  const double r = to_linear(display[0]), g = to_linear(display[1]), b = to_linear(display[2]);
  const double xyz[3] = {0.4124 * r + 0.3576 * g + 0.1805 * b, 0.2126 * r + 0.7152 * g + 0.0722 * b,
                         0.0193 * r + 0.1192 * g + 0.9505 * b};
  const double fx = lab_f(xyz[0] / kWhite[0]), fy = lab_f(xyz[1] / kWhite[1]), fz = lab_f(xyz[2] / kWhite[2]);
  return {{116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)}};
}

Vec3 lab_to_display(const Vec3& lab) {
  const double fy = (lab[0] + 16) / 116, fx = lab[1] / 500 + fy, fz = fy - lab[2] / 200;
  const double x = kWhite[0] * lab_f_inverse(fx), y = kWhite[1] * lab_f_inverse(fy), z = kWhite[2] * lab_f_inverse(fz);
  const double rgb[3] = {3.2406 * x - 1.5372 * y - 0.4986 * z, -0.9689 * x + 1.8758 * y + 0.0415 * z,
                         0.0557 * x - 0.2040 * y + 1.0570 * z};
  Vec3 out;
  for (int c = 0; c < 3; ++c) out[c] = std::clamp(to_display(std::max(rgb[c], 0.0)), 0.0, 1.0);
  return out;
}

// Moreland's Msh: the Lab vector's length M, its angle s from the L axis
// (saturation), and its hue h around it ("Diverging Color Maps for
// Scientific Visualization", 2009).
Vec3 lab_to_msh(const Vec3& lab) {
  const double m = length(lab);
  return {{m, m > 0 ? std::acos(std::clamp(lab[0] / m, -1.0, 1.0)) : 0.0, std::atan2(lab[2], lab[1])}};
}
Vec3 msh_to_lab(const Vec3& msh) {
  return {{msh[0] * std::cos(msh[1]), msh[0] * std::sin(msh[1]) * std::cos(msh[2]),
           msh[0] * std::sin(msh[1]) * std::sin(msh[2])}};
}

// The hue an unsaturated end (magnitude m) takes towards a saturated one, so
// the blend between them turns as little as the paper's spin allows.
double adjusted_hue(const Vec3& saturated, double m) {
  if (saturated[0] >= m - 0.1) return saturated[2];
  const double spin = saturated[1] * std::sqrt(m * m - saturated[0] * saturated[0]) /
                      (saturated[0] * std::sin(saturated[1]));
  return saturated[2] > -kPi / 3 ? saturated[2] + spin : saturated[2] - spin;
}

Vec3 blend_diverging(const Vec3& a, const Vec3& b, double f) {
  Vec3 m1 = lab_to_msh(display_to_lab(a)), m2 = lab_to_msh(display_to_lab(b));
  constexpr double kSaturated = 0.05;
  double turn = std::abs(m1[2] - m2[2]);
  if (turn > kPi) turn = 2 * kPi - turn;
  // Two distinct saturated ends: white (at least L 88) in the middle.
  if (m1[1] > kSaturated && m2[1] > kSaturated && turn > kPi / 3) {
    const double middle = std::max({m1[0], m2[0], 88.0});
    if (f < 0.5) {
      m2 = {{middle, 0, 0}};
      f = 2 * f;
    } else {
      m1 = {{middle, 0, 0}};
      f = 2 * f - 1;
    }
  }
  if (m1[1] < kSaturated && m2[1] > kSaturated) m1[2] = adjusted_hue(m2, m1[0]);
  else if (m2[1] < kSaturated && m1[1] > kSaturated) m2[2] = adjusted_hue(m1, m2[0]);
  return lab_to_display(msh_to_lab(m1 * (1 - f) + m2 * f));
}

// Hue, saturation, value in [0, 1] each.
Vec3 display_to_hsv(const Vec3& c) {
  const double hi = std::max({c[0], c[1], c[2]}), lo = std::min({c[0], c[1], c[2]}), d = hi - lo;
  double h = 0;
  if (d > 0) {
    if (hi == c[0]) h = (c[1] - c[2]) / d / 6;
    else if (hi == c[1]) h = ((c[2] - c[0]) / d + 2) / 6;
    else h = ((c[0] - c[1]) / d + 4) / 6;
    if (h < 0) h += 1;
  }
  return {{h, hi > 0 ? d / hi : 0.0, hi}};
}

Vec3 hsv_to_display(const Vec3& hsv) {
  const double h6 = std::fmod(hsv[0], 1.0) * 6, s = hsv[1], v = hsv[2];
  const int sector = static_cast<int>(h6) % 6;
  const double f = h6 - std::floor(h6), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (sector) {
    case 0: return {{v, t, p}};
    case 1: return {{q, v, p}};
    case 2: return {{p, v, t}};
    case 3: return {{p, q, v}};
    case 4: return {{t, p, v}};
    default: return {{v, p, q}};
  }
}

Vec3 blend_hsv(const Vec3& a, const Vec3& b, double f) {
  Vec3 h1 = display_to_hsv(a), h2 = display_to_hsv(b);
  if (h2[0] - h1[0] > 0.5) h1[0] += 1;  // the short way round the hue circle
  else if (h1[0] - h2[0] > 0.5) h2[0] += 1;
  return hsv_to_display(h1 * (1 - f) + h2 * f);
}

}  // namespace

std::optional<ParaViewColorSpace> paraview_color_space(std::string_view name) {
  const std::string n = ascii_lower(std::string(name));
  if (n == "rgb") return ParaViewColorSpace::Rgb;
  if (n == "lab" || n == "cielab" || n == "lab/ciede2000") return ParaViewColorSpace::Lab;
  if (n == "diverging") return ParaViewColorSpace::Diverging;
  if (n == "hsv") return ParaViewColorSpace::Hsv;
  if (n == "step") return ParaViewColorSpace::Step;
  return std::nullopt;
}

Vec3 blend_display_colors(ParaViewColorSpace space, const Vec3& a, const Vec3& b, double f) {
  switch (space) {
    case ParaViewColorSpace::Rgb: return a * (1 - f) + b * f;
    case ParaViewColorSpace::Lab: return lab_to_display(display_to_lab(a) * (1 - f) + display_to_lab(b) * f);
    case ParaViewColorSpace::Diverging: return blend_diverging(a, b, f);
    case ParaViewColorSpace::Hsv: return blend_hsv(a, b, f);
    case ParaViewColorSpace::Step: return f < 1 ? a : b;
  }
  return a;
}

}  // namespace deflect
