#pragma once
// How a warp samples the input: the filter, and what samples outside the
// image see. Names are the command line's (--filter, --border).
#include <optional>
#include <string>
#include <string_view>

namespace deflect::warp {

enum class Filter {
  Bilinear,     // plain bilinear at T_all(p), nothing else: exact, fast
  Bicubic,      // Catmull-Rom (Keys, a = -1/2) at T_all(p), 4x4 taps
  Supersample,  // antialiased: a grid of bilinear samples sized by the Jacobian
};

enum class Border {
  Clamp,        // repeat the edge pixels
  Transparent,  // taps outside are 0 in every channel (alpha 0)
  Wrap,         // the image tiles the plane
};

struct WarpOptions {
  Filter filter = Filter::Bilinear;
  Border border = Border::Clamp;
};

// "bilinear", "bicubic", "supersample" (or "aa"); nullopt for anything else.
std::optional<Filter> parse_filter(std::string_view name);
std::optional<Border> parse_border(std::string_view name);
std::string filter_name(Filter f);
std::string border_name(Border b);

}  // namespace deflect::warp
