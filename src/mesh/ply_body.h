#pragma once
// The data of a PLY file, walked element by element against its header before
// assimp reads it. assimp's PLY reader trusts the data: it makes up the
// elements a truncated ASCII file lacks (copies of the last face), and the
// mesh fuzzer found binary files whose garbage list counts made it write past
// its buffers (heap corruption, no error). So every list count must fit in the
// file, the data must hold every element the header declares, and a face's
// vertex indices must name vertices of the file; anything else is refused,
// naming the file and the element.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace deflect {

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

// A PLY scalar type by its size in bytes and kind.
struct PlyType {
  unsigned bytes = 0;  // 0: unknown (the header named a type PLY does not have)
  bool is_signed = false, is_float = false;
  static PlyType named(const std::string& name);
};

struct PlyProperty {
  std::string name;
  bool list = false;
  PlyType count_type;  // lists only
  PlyType type;        // the value's, or for lists each item's
};

struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

// Throws MeshImportError for data that do not match the elements (`offset`:
// where the data start, after "end_header").
void check_ply_body(const std::filesystem::path& file, std::uint64_t offset, PlyFormat format,
                    const std::vector<PlyElement>& elements);

}  // namespace deflect
