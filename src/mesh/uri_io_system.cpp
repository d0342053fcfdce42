#include "mesh/uri_io_system.h"

#include "core/uri.h"

namespace deflect {

UriDecodingIoSystem::UriDecodingIoSystem(const std::filesystem::path& model)
    : folder_(model.parent_path().string()) {
  if (!folder_.empty() && folder_.back() != '/') folder_ += '/';
}

std::optional<std::string> UriDecodingIoSystem::decoded(const char* file) const {
  const std::string name = file;
  if (name.size() <= folder_.size() || name.compare(0, folder_.size(), folder_) != 0) return std::nullopt;
  const std::string rest = percent_decoded(name.substr(folder_.size()));
  if (rest == name.substr(folder_.size()) || rest.find('\0') != std::string::npos) return std::nullopt;
  return folder_ + rest;
}

bool UriDecodingIoSystem::Exists(const char* file) const {
  if (DefaultIOSystem::Exists(file)) return true;
  const auto name = decoded(file);
  return name && DefaultIOSystem::Exists(name->c_str());
}

Assimp::IOStream* UriDecodingIoSystem::Open(const char* file, const char* mode) {
  if (Assimp::IOStream* stream = DefaultIOSystem::Open(file, mode)) return stream;
  const auto name = decoded(file);
  return name ? DefaultIOSystem::Open(name->c_str(), mode) : nullptr;
}

}  // namespace deflect
