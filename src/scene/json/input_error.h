#pragma once
// Errors in what the user gave us (scene files, --set overrides, paths). The
// message is complete ("file:line:col: error: ...") so the command line can
// print it as is and tell these apart from internal failures.
#include <string>
#include <string_view>

#include "core/located_error.h"
#include "scene/json/source_loc.h"

namespace deflect {

class InputError : public LocatedError {
 public:
  using LocatedError::LocatedError;
};

[[noreturn]] inline void fail_at(const SourceLoc& loc, std::string_view message) {
  std::string text = loc.str();
  text += ": error: ";
  text += message;
  throw InputError(text);
}

}  // namespace deflect
