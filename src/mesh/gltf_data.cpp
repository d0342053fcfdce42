#include "mesh/gltf_data.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/ascii_lower.h"
#include "core/uri.h"
#include "core/utf8.h"
#include "mesh/large_stack.h"
#include "mesh/mesh_import.h"
#include "scene/json/json_nesting.h"

namespace deflect {
namespace {

using nlohmann::json;
using u64 = std::uint64_t;

constexpr u64 kGlbMagic = 0x46546C67;   // "glTF"
constexpr u64 kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr u64 kBinChunk = 0x004E4942;   // "BIN\0"

// A .glb's chunks have 32-bit lengths; no real buffer is larger.
constexpr u64 kLargestBuffer = u64{1} << 32;

// Thrown inside the walk for what it does not understand: assimp judges those.
struct LeaveToAssimp {};

// A node tree deeper than kMaxMeshFileDepth, or nodes that are not a forest
// (glTF 2.0, 3.5.2: no node is the child of two, so no cycle), which assimp
// would follow round and round; what it says is wrong, or nothing.
std::optional<std::string> node_tree_fault(const json& doc) {
  const auto nodes = doc.find("nodes");
  if (nodes == doc.end() || !nodes->is_array()) return std::nullopt;
  const std::size_t n = nodes->size();
  std::vector<std::vector<std::size_t>> children(n);
  std::vector<char> has_parent(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const json& node = (*nodes)[i];
    if (!node.is_object()) continue;
    const auto list = node.find("children");
    if (list == node.end() || !list->is_array()) continue;
    for (const json& c : *list) {
      if (!c.is_number_unsigned() || c.get<u64>() >= n) continue;  // assimp refuses those itself
      const auto child = static_cast<std::size_t>(c.get<u64>());
      if (has_parent[child] || child == i)
        return fmt::format("node {} is the child of more than one node (or of itself)", child);
      has_parent[child] = 1;
      children[i].push_back(child);
    }
  }
  // Every node is reached from a root exactly once in a forest; one that is
  // not lies on a cycle.
  std::vector<char> reached(n, 0);
  std::vector<std::pair<std::size_t, std::size_t>> stack;  // node, its depth
  for (std::size_t root = 0; root < n; ++root) {
    if (has_parent[root]) continue;
    stack.push_back({root, 1});
    while (!stack.empty()) {
      const auto [i, depth] = stack.back();
      stack.pop_back();
      reached[i] = 1;
      if (depth > kMaxMeshFileDepth) return fmt::format("its node tree is more than {} deep", kMaxMeshFileDepth);
      for (const std::size_t c : children[i]) stack.push_back({c, depth + 1});
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!reached[i]) return fmt::format("node {} is its own descendant (the nodes form a cycle)", i);
  return std::nullopt;
}

// The whole of a regular file (the .gltf or .glb itself); nullopt when it
// cannot be read, which assimp will then report.
std::optional<std::string> read_all(const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  std::string data(static_cast<std::size_t>(size), '\0');
  if (!in.read(data.data(), static_cast<std::streamsize>(size))) return std::nullopt;
  return data;
}

u64 little_endian(const char* p, unsigned bytes) {
  u64 v = 0;
  for (unsigned i = bytes; i-- > 0;) v = v << 8 | static_cast<unsigned char>(p[i]);
  return v;
}

// A non-negative integer member; `fallback` when absent; anything else is not ours to judge.
u64 count_at(const json& object, const char* key, std::optional<u64> fallback = std::nullopt) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (fallback) return *fallback;
    throw LeaveToAssimp{};
  }
  if (!it->is_number_unsigned()) throw LeaveToAssimp{};
  return it->get<u64>();
}

const json& element(const json& doc, const char* array, u64 index) {
  const auto it = doc.find(array);
  if (it == doc.end() || !it->is_array() || index >= it->size() || !(*it)[index].is_object()) throw LeaveToAssimp{};
  return (*it)[index];
}

// a + b * c, or nullopt on overflow.
std::optional<u64> add_product(u64 a, u64 b, u64 c) {
  u64 product = 0, sum = 0;
  if (__builtin_mul_overflow(b, c, &product) || __builtin_add_overflow(a, product, &sum)) return std::nullopt;
  return sum;
}

std::optional<std::string> decode_base64(const std::string& text, std::size_t from) {
  std::string out;
  unsigned bits = 0, value = 0;
  for (std::size_t i = from; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '=') break;
    int d = c >= 'A' && c <= 'Z'   ? c - 'A'
            : c >= 'a' && c <= 'z' ? c - 'a' + 26
            : c >= '0' && c <= '9' ? c - '0' + 52
            : c == '+'             ? 62
            : c == '/'             ? 63
                                   : -1;
    if (d < 0) return std::nullopt;
    value = (value << 6 | static_cast<unsigned>(d)) & 0xFFFFFF;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>(value >> bits & 0xFF));
    }
  }
  return out;
}


// Where an accessor's elements lie in a buffer's bytes.
struct AccessorData {
  const std::string* bytes;
  u64 offset, stride, component_bytes;
};

class GltfWalk {
 public:
  // `sanitized`: the JSON had bytes that are not UTF-8, read as '?'.
  GltfWalk(const std::filesystem::path& file, json doc, std::optional<std::string> bin, bool sanitized)
      : file_(file), doc_(std::move(doc)), bin_(std::move(bin)), sanitized_(sanitized) {}

  void run() {
    const auto meshes = doc_.find("meshes");
    if (meshes == doc_.end() || !meshes->is_array()) return;
    for (std::size_t m = 0; m < meshes->size(); ++m) {
      const json& mesh = (*meshes)[m];
      const auto primitives = mesh.find("primitives");
      if (!mesh.is_object() || primitives == mesh.end() || !primitives->is_array()) continue;
      const auto name = mesh.find("name");
      const std::string mesh_name =
          name != mesh.end() && name->is_string() ? fmt::format("'{}'", name->get<std::string>()) : std::to_string(m);
      for (std::size_t p = 0; p < primitives->size(); ++p) {
        try {
          check_primitive((*primitives)[p], fmt::format("mesh {} (primitive {})", mesh_name, p));
        } catch (const LeaveToAssimp&) {
        }
      }
    }
  }

 private:
  [[noreturn]] void refuse(const std::string& what) const {
    throw MeshImportError(fmt::format("mesh file '{}': {}", file_.string(), what));
  }

  void check_primitive(const json& primitive, const std::string& where) {
    if (!primitive.is_object()) return;
    // Points and lines are dropped after reading, but assimp reads them
    // first: a line strip of no vertices made it ask for 64 GB (0 - 1 lines).
    const u64 mode = count_at(primitive, "mode", 4);
    if (mode > 6) refuse(fmt::format("{}: mode {} is not a glTF primitive mode (0 to 6)", where, mode));
    if (primitive.contains("extensions")) return;  // compressed (Draco) data are not read here
    const auto attributes = primitive.find("attributes");
    if (attributes == primitive.end() || !attributes->is_object()) refuse(fmt::format("{} has no attributes", where));
    if (!attributes->contains("POSITION")) refuse(fmt::format("{} has no POSITION attribute", where));
    const u64 position = count_at(*attributes, "POSITION");
    const u64 vertices = count_at(element(doc_, "accessors", position), "count");
    for (const auto& [attribute, index] : attributes->items()) {
      if (!index.is_number_unsigned()) return;
      const u64 a = index.get<u64>();
      const u64 count = count_at(element(doc_, "accessors", a), "count");
      if (count != vertices)
        refuse(fmt::format("{}: attribute {} has {} elements but POSITION has {}", where, attribute, count, vertices));
      data_of(a, where);
    }
    u64 corners = vertices;
    const char* what = "vertices";
    if (primitive.contains("indices")) {
      const u64 a = count_at(primitive, "indices");
      const json& accessor = element(doc_, "accessors", a);
      corners = count_at(accessor, "count");
      what = "indices";
      const u64 type = count_at(accessor, "componentType");
      if (type != 5121 && type != 5123 && type != 5125)
        refuse(fmt::format("{}: its indices (accessor {}) are not unsigned bytes, shorts or ints", where, a));
      if (const auto data = data_of(a, where)) {
        for (u64 k = 0; k < corners; ++k) {
          const u64 v = little_endian(data->bytes->data() + data->offset + k * data->stride,
                                      static_cast<unsigned>(data->component_bytes));
          if (v >= vertices)
            refuse(fmt::format("{}: index {} (of {}) refers to vertex {}, but POSITION has {} vertices{}", where, k,
                               corners, v, vertices, vertices > 0 ? fmt::format(" (0 to {})", vertices - 1) : ""));
        }
      }
    }
    // The fewest corners a mode's first element needs, and how many each
    // element of a list takes.
    static constexpr u64 kFewest[7] = {1, 2, 2, 2, 3, 3, 3};
    static constexpr u64 kPer[7] = {1, 2, 1, 1, 3, 1, 1};
    static constexpr const char* kElements[7] = {"points", "lines", "a line loop", "a line strip",
                                                 "triangles", "a triangle strip", "a triangle fan"};
    if (corners < kFewest[mode])
      refuse(fmt::format("{}: its {} {} are too few for {} ({} at least)", where, corners, what, kElements[mode],
                         kFewest[mode]));
    if (corners % kPer[mode] != 0)
      refuse(fmt::format("{}: its {} {} are not a whole number of {} (a multiple of {})", where, corners, what,
                         kElements[mode], kPer[mode]));
  }

  // Checks that accessor `a`'s elements lie within its buffer view and
  // buffer, and says where they are; nullopt for elements stored nowhere
  // (no buffer view: all zeros) or sparsely (not walked here).
  std::optional<AccessorData> data_of(u64 a, const std::string& where) {
    const json& accessor = element(doc_, "accessors", a);
    if (accessor.contains("sparse") || !accessor.contains("bufferView")) return std::nullopt;
    static const std::map<u64, u64> kComponentBytes{{5120, 1}, {5121, 1}, {5122, 2}, {5123, 2}, {5125, 4}, {5126, 4}};
    static const std::map<std::string, u64> kComponents{{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                        {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
    const u64 component_type = count_at(accessor, "componentType");
    const auto component = kComponentBytes.find(component_type);
    if (component == kComponentBytes.end())
      refuse(fmt::format("{}: accessor {} has componentType {}, which glTF does not have", where, a, component_type));
    const auto type = accessor.find("type");
    if (type == accessor.end() || !type->is_string()) throw LeaveToAssimp{};
    const auto components = kComponents.find(type->get<std::string>());
    if (components == kComponents.end())
      refuse(fmt::format("{}: accessor {} has type \"{}\", which glTF does not have", where, a,
                         type->get<std::string>()));
    const u64 bytes_per_element = component->second * components->second;
    const u64 count = count_at(accessor, "count");
    const u64 accessor_offset = count_at(accessor, "byteOffset", 0);
    const u64 v = count_at(accessor, "bufferView");
    const json& view = element(doc_, "bufferViews", v);
    const u64 view_offset = count_at(view, "byteOffset", 0), view_length = count_at(view, "byteLength");
    const u64 stride = count_at(view, "byteStride", bytes_per_element);
    if (count > 0) {
      u64 first_end = 0;
      const bool overflow = __builtin_add_overflow(accessor_offset, bytes_per_element, &first_end);
      const auto end = overflow ? std::nullopt : add_product(first_end, stride, count - 1);
      if (!end || *end > view_length)
        refuse(
            fmt::format("{}: accessor {} ({} elements of {} bytes, {} apart, from byte {}) runs past the end of "
                        "buffer view {} ({} bytes)",
                        where, a, count, bytes_per_element, stride, accessor_offset, v, view_length));
    }
    const u64 b = count_at(view, "buffer");
    const u64 declared = count_at(element(doc_, "buffers", b), "byteLength");
    if (view_offset > declared || view_length > declared - view_offset)
      refuse(fmt::format("{}: buffer view {} ({} bytes from byte {}) runs past the end of buffer {} ({} bytes)", where,
                         v, view_length, view_offset, b, declared));
    return AccessorData{&buffer(b, declared), view_offset + accessor_offset, stride, component->second};
  }

  // Buffer b's bytes, loaded once; it must hold the bytes it declares.
  const std::string& buffer(u64 b, u64 declared) {
    auto& slot = buffers_[b];
    if (slot) return *slot;
    const json& entry = element(doc_, "buffers", b);
    const auto uri = entry.find("uri");
    std::string data, source;
    if (uri == entry.end()) {
      if (!bin_ || b != 0) refuse(fmt::format("buffer {} has no uri, and only a .glb's first buffer may lack one", b));
      data = std::move(*bin_), source = "the binary chunk";  // read once: the slot keeps it
    } else if (!uri->is_string()) {
      throw LeaveToAssimp{};
    } else if (const std::string text = uri->get<std::string>(); text.rfind("data:", 0) == 0) {
      const std::size_t marker = text.find(";base64,");
      if (marker == std::string::npos) throw LeaveToAssimp{};
      const auto decoded = decode_base64(text, marker + 8);
      if (!decoded) refuse(fmt::format("buffer {}'s data URI is not base64", b));
      data = *decoded, source = "its data URI";
    } else {
      // Only the bytes the buffer declares are read, and only from a regular
      // file: a uri naming /dev/zero or a huge file must not be read whole.
      // A file name with a byte that is not UTF-8 reads '?' here: assimp's to find.
      if (sanitized_ && text.find('?') != std::string::npos) throw LeaveToAssimp{};
      const std::string name = percent_decoded(text);
      if (name.find('\0') != std::string::npos) refuse(fmt::format("buffer {}'s uri names a NUL character (%00)", b));
      const std::filesystem::path path = file_.parent_path() / name;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec))
        refuse(fmt::format("buffer {}'s file '{}' {}", b, path.string(),
                           std::filesystem::exists(path, ec) ? "is not a regular file" : "does not exist"));
      const std::uintmax_t size = std::filesystem::file_size(path, ec);
      if (ec) refuse(fmt::format("buffer {}'s file '{}' cannot be read", b, path.string()));
      source = fmt::format("its file '{}'", path.string());
      if (declared > kLargestBuffer)
        refuse(fmt::format("buffer {} declares {} bytes, more than the 4 GiB a buffer may hold here", b, declared));
      if (size < declared)
        refuse(fmt::format("buffer {} declares {} bytes, but {} holds only {}", b, declared, source, size));
      std::ifstream in(path, std::ios::binary);
      data.resize(static_cast<std::size_t>(declared));
      if (!in.read(data.data(), static_cast<std::streamsize>(declared)))
        refuse(fmt::format("buffer {}'s file '{}' cannot be read", b, path.string()));
    }
    if (data.size() < declared)
      refuse(fmt::format("buffer {} declares {} bytes, but {} holds only {}", b, declared, source, data.size()));
    slot = std::move(data);
    return *slot;
  }

  std::filesystem::path file_;
  json doc_;
  std::optional<std::string> bin_;  // a .glb's binary chunk
  bool sanitized_ = false;
  std::map<u64, std::optional<std::string>> buffers_;
};

}  // namespace

std::optional<std::size_t> check_gltf_data(const std::filesystem::path& file) {
  std::ifstream probe(file, std::ios::binary);
  char magic[4] = {};
  probe.read(magic, 4);
  const bool glb = probe.gcount() == 4 && little_endian(magic, 4) == kGlbMagic;
  probe.close();
  if (!glb && ascii_lower(file.extension().string()) != ".gltf") return std::nullopt;
  const auto data = read_all(file);
  if (!data) return std::nullopt;  // assimp will say what is wrong
  const auto refuse = [&](const std::string& what) {
    throw MeshImportError(fmt::format("mesh file '{}': {}", file.string(), what));
  };
  std::string text;
  std::optional<std::string> bin;
  if (glb) {
    if (data->size() < 20 || little_endian(data->data() + 4, 4) != 2)
      return std::nullopt;  // glTF 1.0's binary form, or too short for assimp too
    const u64 length = little_endian(data->data() + 8, 4);
    if (length < 20) refuse(fmt::format("its header declares {} bytes, too few for a .glb (20 at least)", length));
    if (length > data->size())
      refuse(fmt::format("its header declares {} bytes, but the file is only {} bytes long", length, data->size()));
    const u64 json_length = little_endian(data->data() + 12, 4);
    if (little_endian(data->data() + 16, 4) != kJsonChunk) return std::nullopt;
    if (json_length > length - 20)
      refuse(fmt::format("its JSON chunk ({} bytes) runs past the end of the file ({} bytes)", json_length, length));
    text = data->substr(20, json_length);
    const u64 next = 20 + json_length;
    if (next + 8 <= length && little_endian(data->data() + next + 4, 4) == kBinChunk) {
      const u64 bin_length = little_endian(data->data() + next, 4);
      if (bin_length > length - next - 8)
        refuse(fmt::format("its binary chunk ({} bytes) runs past the end of the file ({} bytes)", bin_length, length));
      bin = data->substr(next + 8, bin_length);
    }
  } else {
    text = *data;
  }
  // assimp's JSON reader takes strings that are not UTF-8 (a name with a
  // stray byte), ours would refuse the whole file and leave it unchecked:
  // the walk reads the text with such bytes as '?', which no key it reads has.
  const std::string utf8 = valid_utf8(text);
  if (first_bracket_deeper_than(utf8, kMaxMeshFileDepth) != std::string_view::npos)  // assimp's JSON reader recurses (large_stack.h)
    refuse(fmt::format("its JSON nests more than {} deep", kMaxMeshFileDepth));
  json doc = json::parse(utf8, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object()) return std::nullopt;  // assimp will say what is wrong
  const auto asset = doc.find("asset");
  if (asset == doc.end() || !asset->is_object()) return std::nullopt;
  const auto version = asset->find("version");
  if (version == asset->end() || !version->is_string() || version->get<std::string>().rfind("2", 0) != 0)
    return std::nullopt;
  if (const auto fault = node_tree_fault(doc)) refuse(*fault);
  const auto materials = doc.find("materials");
  const std::size_t material_count = materials != doc.end() && materials->is_array() ? materials->size() : 0;
  GltfWalk(file, std::move(doc), std::move(bin), utf8 != text).run();
  return material_count;
}

}  // namespace deflect
