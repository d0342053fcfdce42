#pragma once
// URI escapes, as glTF writes file names.
#include <string>

namespace deflect {

// "%20" and the like decoded; a '%' not followed by two hex digits is kept as it is.
std::string percent_decoded(const std::string& uri);

}  // namespace deflect
