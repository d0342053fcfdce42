// NRRD (teem.sourceforge.net/nrrd/format.html): a text header of "field: value"
// lines, then the data after a blank line (.nrrd) or in another file (.nhdr).
// Only what a 3-D scalar volume needs is interpreted; descriptive fields
// (content, kinds, labels, units, ...) are accepted and ignored.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "core/ascii_lower.h"
#include "volume/volume_readers.h"

namespace deflect {
namespace {

struct TypeName {
  const char* name;
  ScalarType type;
};
constexpr TypeName kTypeNames[] = {
    {"uchar", ScalarType::UInt8},          {"unsigned char", ScalarType::UInt8},   {"uint8", ScalarType::UInt8},
    {"uint8_t", ScalarType::UInt8},        {"signed char", ScalarType::Int8},      {"int8", ScalarType::Int8},
    {"int8_t", ScalarType::Int8},          {"short", ScalarType::Int16},           {"short int", ScalarType::Int16},
    {"signed short", ScalarType::Int16},   {"signed short int", ScalarType::Int16}, {"int16", ScalarType::Int16},
    {"int16_t", ScalarType::Int16},        {"ushort", ScalarType::UInt16},         {"unsigned short", ScalarType::UInt16},
    {"unsigned short int", ScalarType::UInt16}, {"uint16", ScalarType::UInt16},    {"uint16_t", ScalarType::UInt16},
    {"int", ScalarType::Int32},            {"signed int", ScalarType::Int32},      {"int32", ScalarType::Int32},
    {"int32_t", ScalarType::Int32},        {"uint", ScalarType::UInt32},           {"unsigned int", ScalarType::UInt32},
    {"uint32", ScalarType::UInt32},        {"uint32_t", ScalarType::UInt32},       {"longlong", ScalarType::Int64},
    {"long long", ScalarType::Int64},      {"long long int", ScalarType::Int64},
    {"signed long long", ScalarType::Int64}, {"signed long long int", ScalarType::Int64},
    {"int64", ScalarType::Int64},          {"int64_t", ScalarType::Int64},
    {"ulonglong", ScalarType::UInt64},     {"unsigned long long", ScalarType::UInt64},
    {"unsigned long long int", ScalarType::UInt64}, {"uint64", ScalarType::UInt64}, {"uint64_t", ScalarType::UInt64},
    {"float", ScalarType::Float32},        {"double", ScalarType::Float64},
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

struct Field {
  std::string value;
  int line = 0;
};

struct ParsedHeader {
  std::map<std::string, Field> fields;
  std::uint64_t data_start = 0;  // byte after the blank line ending the header
  bool ended_by_blank_line = false;
};

// std::getline that stops after `limit` characters: binary data after a
// NRRD magic line may hold no newline for gigabytes.
bool read_line(std::istream& in, std::string& line, std::size_t limit) {
  line.clear();
  for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
    if (c == '\n') return true;
    line.push_back(static_cast<char>(c));
    if (line.size() >= limit) return true;
  }
  return !line.empty();
}

ParsedHeader parse_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_volume(file, "cannot open the file");
  ParsedHeader out;
  std::string line;
  if (!read_line(in, line, 64)) fail_volume(file, "truncated: the file is empty");
  line = trim(line);
  if (line.size() != 8 || line.compare(0, 7, "NRRD000") != 0 || line[7] < '1' || line[7] > '5')
    fail_volume(file, "not a NRRD file: the first line is not \"NRRD0001\"..\"NRRD0005\"");
  constexpr std::size_t kMaxHeader = 1 << 20;  // a header this long is binary data read as text
  // Counted rather than asked of tellg(), which says -1 once a last line
  // without its newline (common at the end of a detached header) reaches EOF.
  std::size_t consumed = 0;
  for (int number = 2; read_line(in, line, kMaxHeader - consumed + 1); ++number) {
    consumed += line.size() + 1;
    if (consumed > kMaxHeader) fail_volume(file, "inconsistent: no blank line ends the header within its first MiB");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) {
      out.ended_by_blank_line = true;
      out.data_start = static_cast<std::uint64_t>(in.tellg());
      return out;
    }
    if (line[0] == '#') continue;
    if (line.find(":=") != std::string::npos && line.find(":=") < line.find(": ")) continue;  // key/value pair
    // Binary bytes here are the data of a header that lacks its blank line.
    if (std::any_of(line.begin(), line.end(),
                    [](char c) { return (static_cast<unsigned char>(c) < 32 && c != '\t') || c == 127; }))
      fail_volume(file, fmt::format("line {}: binary data where a header field was expected (the blank line that "
                                    "ends the header is missing)",
                                    number));
    const auto colon = line.find(": ");
    if (colon == std::string::npos)
      fail_volume(file, fmt::format("line {}: expected \"field: value\" (or the blank line before the data), got \"{}\"", number,
                                    line.size() > 80 ? line.substr(0, 80) + "..." : line));
    std::string key = ascii_lower(line.substr(0, colon));
    // Old spellings are the same fields.
    if (key == "datafile") key = "data file";
    if (key == "lineskip") key = "line skip";
    if (key == "byteskip") key = "byte skip";
    const std::string value = trim(line.substr(colon + 2));
    // teem refuses a field set twice; taking the last copy would guess.
    if (const auto seen = out.fields.find(key); seen != out.fields.end())
      fail_volume(file, fmt::format("line {}: inconsistent: the field \"{}\" is given twice (first on line {})", number,
                                    key, seen->second.line));
    // The names of a LIST follow the header: they are not fields.
    if (key == "data file" && (value == "LIST" || value.rfind("LIST ", 0) == 0))
      fail_volume(file, fmt::format("line {}: unsupported: data split over several files (data file: LIST); use a "
                                    "single data file",
                                    number));
    out.fields[key] = {value, number};
  }
  return out;  // ended by EOF: fine for a detached header
}

class HeaderReader {
 public:
  HeaderReader(const std::filesystem::path& file, const ParsedHeader& h) : file_(file), h_(h) {}

  const Field* find(const std::string& key) const {
    const auto it = h_.fields.find(key);
    return it == h_.fields.end() ? nullptr : &it->second;
  }
  const Field& required(const std::string& key) const {
    if (const Field* f = find(key)) return *f;
    fail_volume(file_, fmt::format("inconsistent: the header lacks the required field \"{}\"", key));
  }
  [[noreturn]] void fail(const Field& f, const std::string& what) const {
    fail_volume(file_, fmt::format("line {}: {}", f.line, what));
  }
  std::vector<double> numbers(const Field& f, std::size_t n, const char* what) const {
    std::istringstream s(f.value);
    std::vector<double> out;
    std::string token;
    while (s >> token) {
      if (token == "nan" || token == "NaN") {
        out.push_back(std::nan(""));
        continue;
      }
      try {
        std::size_t used = 0;
        out.push_back(std::stod(token, &used));
        if (used != token.size()) throw std::invalid_argument(token);
      } catch (const std::exception&) {
        fail(f, fmt::format("{}: \"{}\" is not a number", what, token));
      }
    }
    if (out.size() != n) fail(f, fmt::format("{}: expected {} values, got {}", what, n, out.size()));
    return out;
  }
  // "(a,b,c)" groups, or "none".
  std::vector<Vec3> vectors(const Field& f, std::size_t n, const char* what) const {
    std::vector<Vec3> out;
    std::size_t pos = 0;
    const std::string& v = f.value;
    while ((pos = v.find_first_not_of(" \t", pos)) != std::string::npos) {
      if (v.compare(pos, 4, "none") == 0)
        fail(f, fmt::format("{}: a \"none\" axis is not spatial; only 3-D scalar volumes are supported", what));
      if (v[pos] != '(') fail(f, fmt::format("{}: expected \"(x,y,z)\"", what));
      const auto close = v.find(')', pos);
      if (close == std::string::npos) fail(f, fmt::format("{}: unclosed \"(\"", what));
      std::string inner = v.substr(pos + 1, close - pos - 1);
      for (char& c : inner)
        if (c == ',') c = ' ';
      const std::vector<double> xyz = numbers({inner, f.line}, 3, what);
      out.push_back({{xyz[0], xyz[1], xyz[2]}});
      pos = close + 1;
    }
    if (out.size() != n) fail(f, fmt::format("{}: expected {} vectors, got {}", what, n, out.size()));
    return out;
  }

 private:
  const std::filesystem::path& file_;
  const ParsedHeader& h_;
};

// Sign flips that take a NRRD space to RAS (x right, y anterior, z superior).
Vec3 to_ras(const std::filesystem::path& file, const Field* space, const HeaderReader& r) {
  if (!space) return splat<3>(1.0);
  const std::string s = ascii_lower(space->value);
  if (s == "right-anterior-superior" || s == "ras" || s == "scanner-xyz" || s == "3d-right-handed" ||
      s == "3d-left-handed")
    return splat<3>(1.0);
  if (s == "left-anterior-superior" || s == "las") return {{-1, 1, 1}};
  if (s == "left-posterior-superior" || s == "lps") return {{-1, -1, 1}};
  (void)file;
  r.fail(*space, fmt::format("unsupported space \"{}\" (use a 3-D space: right-anterior-superior, "
                             "left-anterior-superior, left-posterior-superior, scanner-xyz, 3D-right-handed)",
                             space->value));
}

// A NRRD without space directions: per axis, the spacing and the position of
// the first sample. As teem computes them (nrrdOriginCalculate): "spacings"
// where given, else (max - min) over the axis' cells (size for cell-centred
// axes, size - 1 for node-centred ones); the first sample at "axis mins",
// plus half a spacing on a cell-centred axis, whose min is the first cell's
// edge. Teem takes axes of unknown centring as cell-centred. Missing or NaN
// entries leave an axis a unit spacing at 0.
struct PerAxisFrame {
  Vec3 spacing = splat<3>(1.0);
  Vec3 first_sample{};
};

PerAxisFrame per_axis_frame(const HeaderReader& r, const GridSize& size) {
  const auto per_axis = [&](const char* key) {
    std::vector<double> v(3, std::nan(""));
    if (const Field* f = r.find(key)) v = r.numbers(*f, 3, key);
    return v;
  };
  const std::vector<double> spacings = per_axis("spacings"), mins = per_axis("axis mins"),
                            maxs = per_axis("axis maxs");
  std::array<bool, 3> cell{true, true, true};
  const Field* centers = r.find("centers");
  if (!centers) centers = r.find("centerings");
  if (centers) {
    std::istringstream s(centers->value);
    std::string c;
    for (int a = 0; a < 3; ++a) {
      if (!(s >> c)) r.fail(*centers, fmt::format("centers: expected 3 values, got {}", a));
      c = ascii_lower(c);
      if (c != "cell" && c != "node" && c != "???" && c != "none")
        r.fail(*centers, fmt::format("centers: \"{}\" is not cell, node or ???", c));
      cell[a] = c != "node";
    }
  }
  PerAxisFrame out;
  for (int a = 0; a < 3; ++a) {
    const double cells = static_cast<double>(cell[a] ? size[a] : size[a] - 1);
    if (std::isfinite(spacings[a])) {
      out.spacing[a] = spacings[a];
    } else if (std::isfinite(mins[a]) && std::isfinite(maxs[a]) && cells > 0) {
      out.spacing[a] = (maxs[a] - mins[a]) / cells;
    }
    if (std::isfinite(mins[a])) out.first_sample[a] = mins[a] + (cell[a] ? out.spacing[a] / 2 : 0.0);
  }
  return out;
}

// The scale to millimetres of a units field: three quoted names, all alike.
double millimetres_per_unit(const HeaderReader& r, const Field& units) {
  std::vector<std::string> names;
  for (std::size_t pos = 0; (pos = units.value.find('"', pos)) != std::string::npos;) {
    const auto close = units.value.find('"', pos + 1);
    if (close == std::string::npos) r.fail(units, "units: unclosed '\"'");
    names.push_back(ascii_lower(units.value.substr(pos + 1, close - pos - 1)));
    pos = close + 1;
  }
  if (names.empty()) {  // unquoted, as some writers put them
    std::istringstream words(units.value);
    for (std::string w; words >> w;) names.push_back(ascii_lower(w));
  }
  const auto scale = [](const std::string& n) {
    if (n == "m" || n == "meter" || n == "meters" || n == "metre" || n == "metres") return 1000.0;
    if (n == "um" || n == "\u00b5m" || n == "\u03bcm" || n == "micron" || n == "microns" || n == "micrometer" ||
        n == "micrometers")  // with the micro sign or the Greek mu
      return 1e-3;
    if (n == "cm") return 10.0;
    return 1.0;  // mm, or unknown
  };
  if (names.empty()) return 1.0;
  const double first = scale(names[0]);
  for (const std::string& n : names)
    if (scale(n) != first)
      r.fail(units, fmt::format("units: {} mixes units; give every axis the same one", units.value));
  return first;
}

}  // namespace

VolumeGrid read_nrrd(const std::filesystem::path& file, const VolumeReadOptions& options) {
  const ParsedHeader parsed = parse_header(file);
  const HeaderReader r(file, parsed);

  const Field& dimension = r.required("dimension");
  if (dimension.value != "3")
    r.fail(dimension, fmt::format("dimension {}: only 3-D scalar volumes are supported", dimension.value));
  // Every axis must be one of space: a colour or vector axis would be read as a third spatial one.
  if (const Field* kinds = r.find("kinds")) {
    std::istringstream words(kinds->value);
    int axis = 0;
    for (std::string kind; words >> kind; ++axis) {
      const std::string k = ascii_lower(kind);
      if (k != "domain" && k != "space" && k != "???" && k != "none")
        r.fail(*kinds, fmt::format("kinds: axis {} is \"{}\", which is not spatial; only 3-D scalar volumes are "
                                   "supported (every axis \"domain\" or \"space\")",
                                   axis, kind));
    }
    if (axis != 3)
      r.fail(*kinds, fmt::format("kinds: {} entr{} for a 3-D volume, which needs one per axis (3)", axis,
                                 axis == 1 ? "y" : "ies"));
  }
  const Field& type_field = r.required("type");
  const TypeName* type = nullptr;
  // Teem compares the names of types, encodings, endians and spaces without case.
  const std::string type_name = ascii_lower(type_field.value);
  for (const TypeName& t : kTypeNames)
    if (type_name == t.name) type = &t;
  if (!type) r.fail(type_field, fmt::format("unsupported type \"{}\" (scalar integer and float types only)",
                                            type_field.value));
  VoxelLayout layout;
  layout.type = type->type;
  const Field& sizes_field = r.required("sizes");
  const std::vector<double> sizes = r.numbers(sizes_field, 3, "sizes");
  for (int a = 0; a < 3; ++a) {
    if (!(sizes[a] >= 1) || sizes[a] != std::floor(sizes[a]))
      r.fail(sizes_field, fmt::format("sizes: {} is not a positive whole number", sizes[a]));
    if (sizes[a] > 9.2e18) r.fail(sizes_field, fmt::format("sizes: {} is too large for any volume", sizes[a]));
    layout.size[a] = static_cast<std::int64_t>(sizes[a]);
  }

  const Field& encoding = r.required("encoding");
  const std::string encoding_name = ascii_lower(encoding.value);
  if (encoding_name == "raw") {
    layout.compression = Compression::None;
  } else if (encoding_name == "gzip" || encoding_name == "gz") {
    layout.compression = Compression::Gzip;
  } else {
    r.fail(encoding, fmt::format("unsupported encoding \"{}\" (use raw or gzip)", encoding.value));
  }
  if (const Field* endian = r.find("endian")) {
    const std::string endian_name = ascii_lower(endian->value);
    if (endian_name == "little") layout.endian = Endian::Little;
    else if (endian_name == "big") layout.endian = Endian::Big;
    else r.fail(*endian, fmt::format("endian \"{}\" must be little or big", endian->value));
  } else if (scalar_size(layout.type) > 1) {
    fail_volume(file, "inconsistent: the header lacks the field \"endian\", which multi-byte types need");
  }

  Affine3 affine;
  const Field* space = r.find("space");
  if (const Field* dims = r.find("space dimension"); dims && dims->value != "3")
    r.fail(*dims, "space dimension: only 3-D spaces are supported");
  if (const Field* directions = r.find("space directions")) {
    const std::vector<Vec3> d = r.vectors(*directions, 3, "space directions");
    for (int c = 0; c < 3; ++c)
      for (int row = 0; row < 3; ++row) affine.linear(row, c) = d[c][row];
  } else {
    // Without space directions the axes are the world's, scaled by their
    // spacings (or the span from "axis mins" to "axis maxs"), and "axis mins"
    // place the grid; see per_axis_frame.
    const PerAxisFrame frame = per_axis_frame(r, layout.size);
    for (int a = 0; a < 3; ++a) affine.linear(a, a) = frame.spacing[a];
    affine.offset = frame.first_sample;
  }
  if (const Field* origin = r.find("space origin")) {
    affine.offset = r.vectors(*origin, 1, "space origin")[0];
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(affine.offset[a]))
        r.fail(*origin, fmt::format("space origin: {} is not a position (it must be finite)", affine.offset[a]));
  }
  // World units are millimetres, as for NIfTI: "space units" (or, without a
  // space, the per-axis "units") in metres or microns are converted; none or
  // other names are taken as millimetres.
  if (const Field* units = r.find("space directions") ? r.find("space units") : r.find("units")) {
    const double to_mm = millimetres_per_unit(r, *units);
    for (int row = 0; row < 3; ++row) {
      for (int c = 0; c < 3; ++c) affine.linear(row, c) *= to_mm;
      affine.offset[row] *= to_mm;
    }
  }
  const Vec3 flip = to_ras(file, space, r);
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < 3; ++c) affine.linear(row, c) *= flip[row];
    affine.offset[row] *= flip[row];
  }
  check_invertible(file, affine);

  // Where the data lives: after the header, or in the named file.
  std::filesystem::path data = file;
  std::uint64_t start = parsed.data_start;
  if (const Field* data_file = r.find("data file")) {
    // Several files are "LIST [<dim>]" or a "%d" name template with "<min> <max> <step>";
    // anything else is one file name, which may hold spaces (as teem reads it).
    const std::string& name = data_file->value;
    if (name == "LIST" || name.rfind("LIST ", 0) == 0 || name.find('%') != std::string::npos)
      r.fail(*data_file, "unsupported: data split over several files; use a single data file");
    data = std::filesystem::path(data_file->value).is_absolute() ? std::filesystem::path(data_file->value)
                                                                  : file.parent_path() / data_file->value;
    start = 0;
    if (options.files_read) options.files_read->push_back(data);
  } else if (!parsed.ended_by_blank_line) {
    fail_volume(file, "truncated: the header never ends (no blank line) and names no \"data file\"");
  }
  // What is wrong with a detached data file names the header the user gave too.
  const auto fail_data = [&](const std::string& what) {
    if (data == file) fail_volume(file, what);
    fail_volume(file, fmt::format("its data file {}: {}", data.string(), what));
  };
  if (const Field* line_skip = r.find("line skip")) {
    const double n = r.numbers(*line_skip, 1, "line skip")[0];
    if (!(n >= 0) || n != std::floor(n)) r.fail(*line_skip, "line skip must be a whole number >= 0");
    std::ifstream in(data, std::ios::binary);
    if (!in) fail_data(fmt::format("cannot open the file: {}", std::strerror(errno)));
    in.seekg(static_cast<std::streamoff>(start));
    // Skipped without keeping them: a data file without newlines is one
    // gigabyte-long "line". Running into the end means no data are left.
    for (double k = 0; k < n; ++k) {
      in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
      if (!in || in.eof()) fail_data("truncated: the data ends within the lines \"line skip\" skips");
    }
    start = static_cast<std::uint64_t>(in.tellg());  // the stream is good here, so this is the position
  }
  layout.file_offset = start;
  if (const Field* byte_skip = r.find("byte skip")) {
    const double n = r.numbers(*byte_skip, 1, "byte skip")[0];
    const std::uint64_t needed = static_cast<std::uint64_t>(layout.size[0]) * layout.size[1] * layout.size[2] *
                                 scalar_size(layout.type);
    if (n == -1) {
      // The data are the file's last bytes (raw only, by the format's rules).
      if (layout.compression != Compression::None) r.fail(*byte_skip, "byte skip -1 is only allowed with raw encoding");
      std::error_code ec;
      const std::uint64_t size = std::filesystem::file_size(data, ec);
      if (ec) fail_data("cannot read the file: " + ec.message());
      if (size < start + needed)
        fail_data(fmt::format("truncated: {} {} voxels need {} bytes, but the file has {}", size_text(layout.size),
                              scalar_name(layout.type), needed, size > start ? size - start : 0));
      layout.offset = size - start - needed;
    } else {
      // Bounded so the conversion below is defined; no file is 2^53 bytes long.
      if (!(n >= 0 && n <= 0x1p53) || n != std::floor(n))
        r.fail(*byte_skip, "byte skip must be -1 or a whole number of bytes >= 0");
      layout.offset = static_cast<std::uint64_t>(n);
    }
  }
  if (data == file) return VolumeGrid(layout.size, read_voxels(data, layout, options), affine);
  try {
    return VolumeGrid(layout.size, read_voxels(data, layout, options), affine);
  } catch (const VolumeFileError& e) {
    fail_volume(file, std::string("its data file ") + e.what());  // name the header the user gave too
  }
}

}  // namespace deflect
