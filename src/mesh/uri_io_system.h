#pragma once
// glTF names its buffers by URI, so a buffer file "my data.bin" is written
// "my%20data.bin" (RFC 3986); assimp 5.2 opens the name as written and did
// not find it. This file system opens a name as written first, and, where no
// such file exists, with the part after the model's own folder decoded (the
// folder is a path, not a URI: "renders/100%25/" stays as it is).
#include <assimp/DefaultIOSystem.h>

#include <filesystem>
#include <optional>
#include <string>

namespace deflect {

class UriDecodingIoSystem : public Assimp::DefaultIOSystem {
 public:
  // `model`: the file being imported; the names it refers to are decoded below its folder.
  explicit UriDecodingIoSystem(const std::filesystem::path& model);
  bool Exists(const char* file) const override;
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override;

 private:
  // `file` with its part after the folder decoded, when that changes it
  // (and decodes to no NUL, which no file name holds).
  std::optional<std::string> decoded(const char* file) const;
  std::string folder_;  // with its trailing separator
};

}  // namespace deflect
