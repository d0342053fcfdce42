#include "warp/warp_options.h"

namespace deflect::warp {

std::optional<Filter> parse_filter(std::string_view name) {
  if (name == "bilinear") return Filter::Bilinear;
  if (name == "bicubic") return Filter::Bicubic;
  if (name == "supersample" || name == "aa") return Filter::Supersample;
  return std::nullopt;
}

std::optional<Border> parse_border(std::string_view name) {
  if (name == "clamp") return Border::Clamp;
  if (name == "transparent") return Border::Transparent;
  if (name == "wrap") return Border::Wrap;
  return std::nullopt;
}

std::string filter_name(Filter f) {
  switch (f) {
    case Filter::Bilinear: return "bilinear";
    case Filter::Bicubic: return "bicubic";
    case Filter::Supersample: return "supersample";
  }
  return "?";
}

std::string border_name(Border b) {
  switch (b) {
    case Border::Clamp: return "clamp";
    case Border::Transparent: return "transparent";
    case Border::Wrap: return "wrap";
  }
  return "?";
}

}  // namespace deflect::warp
