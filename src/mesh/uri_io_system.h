#pragma once
// glTF names its buffers by URI, so a buffer file "my data.bin" is written
// "my%20data.bin" (RFC 3986); assimp 5.2 opens the name as written and did
// not find it. This file system opens a name as written first, and, where no
// such file exists, as decoded.
#include <assimp/DefaultIOSystem.h>

namespace deflect {

class UriDecodingIoSystem : public Assimp::DefaultIOSystem {
 public:
  bool Exists(const char* file) const override;
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override;
};

}  // namespace deflect
