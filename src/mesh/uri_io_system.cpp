#include "mesh/uri_io_system.h"

#include <string>

#include "core/uri.h"

namespace deflect {

bool UriDecodingIoSystem::Exists(const char* file) const {
  if (DefaultIOSystem::Exists(file)) return true;
  const std::string decoded = percent_decoded(file);
  return decoded != file && DefaultIOSystem::Exists(decoded.c_str());
}

Assimp::IOStream* UriDecodingIoSystem::Open(const char* file, const char* mode) {
  if (Assimp::IOStream* stream = DefaultIOSystem::Open(file, mode)) return stream;
  const std::string decoded = percent_decoded(file);
  return decoded != file ? DefaultIOSystem::Open(decoded.c_str(), mode) : nullptr;
}

}  // namespace deflect
