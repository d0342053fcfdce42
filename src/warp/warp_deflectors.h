#pragma once
// Where a warp's deflectors come from: `--deflector CX,CY,GX,GY,R` texts and
// scene files {"deflectors": [{"center": [x, y], "gravity": [gx, gy],
// "radius": r}, {"type": "chain", "points": [[x, y], ...], "radius": r}]},
// both in pixels (origin at the image's top-left corner, y
// down). Errors in a --deflector text are usage errors (exit 2); errors in a
// scene file are input errors naming file:line:col (exit 1), as is breaking
// the foldover bound from either source.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/deflector_field.h"

namespace deflect::warp {

// A mistake on the command line itself (exit 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WarpDeflector {
  Deflector2 deflector;
  std::string name;      // for messages: "--deflector #2 '10,20,5,0,40'" or "/deflectors/3"
  std::string location;  // "scene.json:4:17" for scene entries, empty for --deflector
};

// "CX,CY,GX,GY,R": five finite numbers, R > 0. `index` counts from 1, for
// messages. Throws UsageError.
WarpDeflector parse_deflector_arg(const std::string& text, int index);

// The "deflectors" list of a warp scene file (comments allowed, unknown keys
// refused). Throws InputError "file:line:col: error: /json/path: ...".
std::vector<WarpDeflector> load_warp_scene(const std::filesystem::path& file);

// Refuses (InputError) a deflector with |G| >= 0.6495 R, naming it, its |G|/R
// and the bound, unless `allow`; then returns one warning per such deflector.
std::vector<std::string> check_foldover(const std::vector<WarpDeflector>& deflectors, bool allow);

// The field with every gravity multiplied by `factor` (animation frames).
DeflectorField2 scaled_field(const std::vector<WarpDeflector>& deflectors, double factor);

}  // namespace deflect::warp
