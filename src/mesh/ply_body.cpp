#include "mesh/ply_body.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <fstream>
#include <optional>

#include "mesh/data_lines.h"
#include "mesh/mesh_import.h"

namespace deflect {

PlyType PlyType::named(const std::string& name) {
  struct Named {
    const char* name;
    PlyType type;
  };
  static const Named kTypes[] = {
      {"char", {1, true, false}},    {"int8", {1, true, false}},     {"uchar", {1, false, false}},
      {"uint8", {1, false, false}},  {"short", {2, true, false}},    {"int16", {2, true, false}},
      {"ushort", {2, false, false}}, {"uint16", {2, false, false}},  {"int", {4, true, false}},
      {"int32", {4, true, false}},   {"uint", {4, false, false}},    {"uint32", {4, false, false}},
      {"float", {4, true, true}},    {"float32", {4, true, true}},   {"double", {8, true, true}},
      {"float64", {8, true, true}}};
  for (const Named& t : kTypes)
    if (name == t.name) return t.type;
  return {};
}

namespace {

// Where the walk is, for the messages: "face element 7".
struct Place {
  const PlyElement* element = nullptr;
  unsigned long long index = 0;  // 0-based
  bool known = true;             // false: somewhere among the element's instances
  std::string text() const {
    return known ? fmt::format("{} element {}", element->name, index + 1) : fmt::format("the {} elements", element->name);
  }
};

bool is_face_indices(const PlyElement& e, const PlyProperty& p) {
  return e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

class Walk {
 public:
  Walk(const std::filesystem::path& file, const std::vector<PlyElement>& elements) : file_(file), elements_(elements) {
    for (const PlyElement& e : elements)
      if (e.name == "vertex") vertices_ = e.count;
  }

  [[noreturn]] void truncated(const Place& at) const {
    std::string what;
    for (const PlyElement& e : elements_)
      what += fmt::format("{}{} {} element{}", what.empty() ? "" : " and ", e.count, e.name, e.count == 1 ? "" : "s");
    throw MeshImportError(fmt::format("mesh file '{}' declares {} but its data end within {} (truncated)",
                                      file_.string(), what, at.text()));
  }
  [[noreturn]] void bad(const Place& at, const std::string& what) const {
    throw MeshImportError(fmt::format("mesh file '{}': {} {}", file_.string(), at.text(), what));
  }
  void check_vertex(const Place& at, long double index) const {
    if (!(index >= 0 && index < static_cast<long double>(vertices_)) || index != static_cast<long long>(index))
      throw stray_vertex_error(file_, at.index + 1, static_cast<double>(index), vertices_);
  }
  const std::vector<PlyElement>& elements() const { return elements_; }

 private:
  const std::filesystem::path& file_;
  const std::vector<PlyElement>& elements_;
  unsigned long long vertices_ = 0;
};

// The file's bytes from an offset, through a 1 MiB buffer.
class ByteReader {
 public:
  ByteReader(const std::filesystem::path& file, std::uint64_t offset) : in_(file, std::ios::binary) {
    in_.seekg(static_cast<std::streamoff>(offset));
  }
  bool read(unsigned char* out, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      if (pos_ == end_ && !fill()) return false;
      out[k] = static_cast<unsigned char>(buffer_[pos_++]);
    }
    return true;
  }
  bool skip(std::uint64_t n) {
    while (n > 0) {
      if (pos_ == end_ && !fill()) return false;
      const auto step = static_cast<std::size_t>(std::min<std::uint64_t>(n, end_ - pos_));
      pos_ += step, n -= step;
    }
    return true;
  }

 private:
  bool fill() {
    if (!in_) return false;
    in_.read(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    end_ = static_cast<std::size_t>(in_.gcount()), pos_ = 0;
    return end_ > 0;
  }
  std::ifstream in_;
  std::vector<char> buffer_ = std::vector<char>(std::size_t{1} << 20);
  std::size_t pos_ = 0, end_ = 0;
};

// One binary value of `type`, as a number (integers exactly up to 2^64).
std::optional<long double> read_value(ByteReader& in, const PlyType& type, bool big_endian) {
  unsigned char b[8];
  if (!in.read(b, type.bytes)) return std::nullopt;
  if (big_endian) std::reverse(b, b + type.bytes);
  std::uint64_t bits = 0;
  for (unsigned k = 0; k < type.bytes; ++k) bits |= std::uint64_t{b[k]} << (8 * k);
  if (type.is_float) {
    if (type.bytes == 4) {
      float f;
      const auto u = static_cast<std::uint32_t>(bits);
      std::memcpy(&f, &u, 4);
      return f;
    }
    double d;
    std::memcpy(&d, &bits, 8);
    return d;
  }
  if (type.is_signed && type.bytes < 8 && (bits >> (8 * type.bytes - 1)) != 0) bits |= ~std::uint64_t{0} << (8 * type.bytes);
  return type.is_signed ? static_cast<long double>(static_cast<std::int64_t>(bits)) : static_cast<long double>(bits);
}

void walk_binary(const Walk& walk, const std::filesystem::path& file, std::uint64_t offset, bool big_endian) {
  ByteReader in(file, offset);
  for (const PlyElement& e : walk.elements()) {
    Place at{&e, 0};
    // An element of scalars only is skipped whole.
    unsigned long long fixed = 0;
    bool lists = false;
    for (const PlyProperty& p : e.properties) lists |= p.list, fixed += p.type.bytes;
    if (!lists) {
      // Counts were checked against the file's size, so this does not overflow.
      if (!in.skip(fixed * e.count)) {
        at.known = false;
        walk.truncated(at);
      }
      continue;
    }
    for (at.index = 0; at.index < e.count; ++at.index) {
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          if (!in.skip(p.type.bytes)) walk.truncated(at);
          continue;
        }
        const auto n = read_value(in, p.count_type, big_endian);
        if (!n) walk.truncated(at);
        if (!(*n >= 0) || *n != static_cast<long double>(static_cast<std::uint64_t>(*n)))
          walk.bad(at, fmt::format("has a list of {} entries", static_cast<double>(*n)));
        const auto count = static_cast<std::uint64_t>(*n);
        if (!is_face_indices(e, p)) {
          if (!in.skip(count * p.type.bytes)) walk.truncated(at);
          continue;
        }
        for (std::uint64_t k = 0; k < count; ++k) {
          const auto index = read_value(in, p.type, big_endian);
          if (!index) walk.truncated(at);
          walk.check_vertex(at, *index);
        }
      }
    }
  }
}

// One ASCII element's line against its properties.
void check_ascii_element(const Walk& walk, const Place& at, const std::string& line) {
  const char* c = line.data();
  const char* const end = c + line.size();
  const auto token = [&]() -> std::string_view {
    while (c < end && (*c == ' ' || *c == '\t' || *c == '\r')) ++c;
    const char* start = c;
    while (c < end && *c != ' ' && *c != '\t' && *c != '\r') ++c;
    return {start, static_cast<std::size_t>(c - start)};
  };
  const auto cut_short = [&] {
    walk.bad(at, fmt::format("is cut short (it reads \"{}\")", line.size() > 60 ? line.substr(0, 60) + "..." : line));
  };
  const auto integer = [&](std::string_view t, long long& value) {
    const auto [stop, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    return ec == std::errc() && stop == t.data() + t.size();
  };
  for (const PlyProperty& p : at.element->properties) {
    const std::string_view first = token();
    if (first.empty()) cut_short();
    if (!p.list) continue;
    long long n = 0;
    if (!integer(first, n) || n < 0) walk.bad(at, fmt::format("has a list of \"{}\" entries", first));
    for (long long k = 0; k < n; ++k) {
      const std::string_view item = token();
      if (item.empty()) cut_short();
      if (!is_face_indices(*at.element, p)) continue;
      long long index = 0;
      if (!integer(item, index)) walk.bad(at, fmt::format("has the vertex index \"{}\"", item));
      walk.check_vertex(at, static_cast<long double>(index));
    }
  }
}

// ASCII: one element a line, its properties' values in order.
void walk_ascii(const Walk& walk, const std::filesystem::path& file, std::uint64_t offset) {
  const std::vector<PlyElement>& elements = walk.elements();
  Place at{elements.empty() ? nullptr : &elements[0], 0};
  std::size_t e = 0;  // the element the next line belongs to
  const auto skip_empty = [&] {
    while (e < elements.size() && at.index >= elements[e].count) ++e, at = {e < elements.size() ? &elements[e] : nullptr, 0};
  };
  skip_empty();
  if (e == elements.size()) return;
  visit_data_lines(file, offset, false, [&](const std::string& line, bool cut) {
    if (!cut) check_ascii_element(walk, at, line);  // a line longer than is kept is counted, not read
    ++at.index;
    skip_empty();
    return e < elements.size();
  });
  if (e < elements.size()) walk.truncated(at);
}

}  // namespace

void check_ply_body(const std::filesystem::path& file, std::uint64_t offset, PlyFormat format,
                    const std::vector<PlyElement>& elements) {
  for (const PlyElement& e : elements)
    for (const PlyProperty& p : e.properties)
      if (p.type.bytes == 0 || (p.list && (p.count_type.bytes == 0 || p.count_type.is_float))) return;  // assimp will say
  const Walk walk(file, elements);
  if (format == PlyFormat::Ascii) walk_ascii(walk, file, offset);
  else walk_binary(walk, file, offset, format == PlyFormat::BinaryBigEndian);
}

}  // namespace deflect
