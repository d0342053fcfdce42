// `deflect warp --deflector CX,CY,GX,GY,R ...`: each line is one argument;
// the parsed set then goes through the foldover check and into a field, as
// the warp command does before it touches an image.
#include <string>
#include <vector>

#include "scene/json/input_error.h"
#include "scratch.h"
#include "warp/warp_deflectors.h"

namespace deflect::fuzz {

Outcome deflector_arg(Input data) {
  std::vector<std::string> args(1);
  for (const std::uint8_t c : data) {
    if (c == '\n') args.emplace_back();
    else args.back() += static_cast<char>(c);
  }
  // An odd-length input allows foldover, so both branches of the check run.
  const bool allow = data.size() % 2 == 1;
  try {
    std::vector<warp::WarpDeflector> deflectors;
    for (std::size_t k = 0; k < args.size(); ++k)
      deflectors.push_back(warp::parse_deflector_arg(args[k], static_cast<int>(k + 1)));
    (void)warp::check_foldover(deflectors, allow);
    (void)warp::scaled_field(deflectors, 0.5);
    return Outcome::Accepted;
  } catch (const warp::UsageError&) {
    return Outcome::Refused;
  } catch (const InputError&) {
    return Outcome::Refused;
  }
}

}  // namespace deflect::fuzz
