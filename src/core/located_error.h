#pragma once
// An error whose message is complete and says where it happened
// ("out.png: error: cannot write ...", "scene.json:3:5: error: ..."): the
// command line prints it as it is, where other failures get "deflect: error: ".
#include <stdexcept>

namespace deflect {

class LocatedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace deflect
