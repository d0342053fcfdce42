#include "warp/warp_deflectors.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "scene/chain_reader.h"
#include "scene/json/input_error.h"
#include "scene/json/json_document.h"
#include "scene/deflector_bounds.h"
#include "scene/json/json_reader.h"
#include "scene/scene_limits.h"

namespace deflect::warp {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

}  // namespace

WarpDeflector parse_deflector_arg(const std::string& text, int index) {
  const std::string name = fmt::format("--deflector #{} '{}'", index, text);
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const auto comma = text.find(',', start);
    fields.push_back(trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (fields.size() != 5)
    throw UsageError(fmt::format("{}: expected 5 numbers CX,CY,GX,GY,R (pixels), got {} field{}", name,
                                 fields.size(), fields.size() == 1 ? "" : "s"));
  static const char* kNames[5] = {"CX", "CY", "GX", "GY", "R"};
  double v[5];
  for (int k = 0; k < 5; ++k) {
    const std::string& f = fields[static_cast<std::size_t>(k)];
    const char* end = f.data() + f.size();
    // A leading '+' is a sign, as for '-' (from_chars takes only the minus).
    const char* first = f.size() > 1 && f[0] == '+' && f[1] != '-' && f[1] != '+' ? f.data() + 1 : f.data();
    const auto [ptr, ec] = std::from_chars(first, end, v[k]);
    if (f.empty() || ec != std::errc() || ptr != end)
      throw UsageError(fmt::format("{}: {} '{}' is not a number", name, kNames[k], f));
    if (!std::isfinite(v[k])) throw UsageError(fmt::format("{}: {} must be finite, got {}", name, kNames[k], f));
  }
  if (!(v[4] > 0)) throw UsageError(fmt::format("{}: the radius R must be positive, got {}", name, fields[4]));
  WarpDeflector d;
  d.deflector.center = Vec2{{v[0], v[1]}};
  d.deflector.gravity = Vec2{{v[2], v[3]}};
  d.deflector.radius = v[4];
  if (const auto problem = deflector_bounds_problem(d.deflector)) throw UsageError(name + ": " + problem->what);
  d.name = name;
  return d;
}

std::vector<WarpDeflector> load_warp_scene(const std::filesystem::path& file) {
  const JsonDocument doc = JsonDocument::load(file);
  ObjectReader root(doc, "");
  (void)root.string("description", "");
  (void)root.required("deflectors");
  root.finish();
  std::vector<WarpDeflector> out;
  const std::size_t n = read_array_size(doc, "/deflectors");
  if (n > kMaxDeflectors)
    fail_at(root.loc("deflectors"), fmt::format("/deflectors: more than {} deflectors", kMaxDeflectors));
  for (std::size_t k = 0; k < n; ++k) {
    const std::string where = fmt::format("/deflectors/{}", k);
    ObjectReader r(doc, where);
    const std::string type = r.string("type", "deflector");
    if (type == "chain") {
      const std::vector<Deflector2> chain = read_chain<2>(r, where, kMaxDeflectors - std::min(kMaxDeflectors, out.size()));
      for (std::size_t j = 0; j < chain.size(); ++j)
        out.push_back({chain[j], fmt::format("{} (deflector {} of the chain)", where, j), r.loc("points").str()});
    } else if (type == "deflector") {
      WarpDeflector d;
      d.deflector.center = r.required_vec2("center");
      d.deflector.gravity = r.required_vec2("gravity");
      d.deflector.radius = r.required_number("radius");
      r.finish();
      if (!(d.deflector.radius > 0)) r.fail("radius", "must be positive");
      if (const auto problem = deflector_bounds_problem(d.deflector)) r.fail(problem->key, problem->what);
      d.name = where;
      d.location = r.loc("gravity").str();
      out.push_back(d);
    } else {
      r.fail("type", fmt::format("unknown deflector type \"{}\" (use \"deflector\" or \"chain\")", type));
    }
    check_deflector_count(out.size(), r);
  }
  return out;
}

std::vector<std::string> check_foldover(const std::vector<WarpDeflector>& deflectors, bool allow) {
  std::vector<std::string> warnings;
  for (const WarpDeflector& d : deflectors) {
    if (!d.deflector.folds_over()) continue;
    const StrengthText text = strength_text(d.deflector.strength());
    const std::string what = fmt::format(
        "{}: |G|/R = {} breaks the bound |G| < (3 sqrt 3 / 8) R = {} R, so space folds over itself", d.name,
        text.strength, text.bound);
    const std::string prefix = d.location.empty() ? "deflect: " : d.location + ": ";
    if (!allow)
      throw InputError(prefix + "error: " + what + "; lower the gravity, enlarge the radius, or pass --allow-foldover");
    warnings.push_back(prefix + "warning: " + what + " (warping anyway: --allow-foldover)");
  }
  return warnings;
}

DeflectorField2 scaled_field(const std::vector<WarpDeflector>& deflectors, double factor) {
  std::vector<Deflector2> ds;
  ds.reserve(deflectors.size());
  for (const WarpDeflector& d : deflectors) {
    Deflector2 s = d.deflector;
    s.gravity = s.gravity * factor;
    ds.push_back(s);
  }
  return DeflectorField2(std::move(ds));
}

}  // namespace deflect::warp
