#pragma once
// An error whose message is complete and says where it happened
// ("out.png: error: cannot write ...", "scene.json:3:5: error: ..."): the
// command line prints it as it is, where other failures get "deflect: error: ".
#include <filesystem>
#include <stdexcept>
#include <string>

namespace deflect {

class LocatedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "path: error: what", for a failure with a whole file (reading or writing an image).
[[noreturn]] inline void fail_with_file(const std::filesystem::path& path, const std::string& what) {
  throw LocatedError(path.string() + ": error: " + what);
}

}  // namespace deflect
