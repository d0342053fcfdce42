#include "volume/scalar_type.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace deflect {
namespace {

struct TypeInfo {
  ScalarType type;
  std::size_t size;
  std::string_view name;
};

constexpr TypeInfo kTypes[] = {
    {ScalarType::UInt8, 1, "uint8"},     {ScalarType::Int8, 1, "int8"},     {ScalarType::UInt16, 2, "uint16"},
    {ScalarType::Int16, 2, "int16"},     {ScalarType::UInt32, 4, "uint32"}, {ScalarType::Int32, 4, "int32"},
    {ScalarType::UInt64, 8, "uint64"},   {ScalarType::Int64, 8, "int64"},   {ScalarType::Float32, 4, "float32"},
    {ScalarType::Float64, 8, "float64"},
};

const TypeInfo& info(ScalarType type) { return kTypes[static_cast<int>(type)]; }

template <typename T>
void convert(const unsigned char* bytes, std::size_t count, bool swap, double slope, double intercept, float* out) {
  const bool identity = slope == 1.0 && intercept == 0.0;
  for (std::size_t n = 0; n < count; ++n) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes + n * sizeof(T), sizeof(T));
    if (swap) std::reverse(raw, raw + sizeof(T));
    T value;
    std::memcpy(&value, raw, sizeof(T));
    const double v = identity ? static_cast<double>(value) : static_cast<double>(value) * slope + intercept;
    const float f = static_cast<float>(v);
    out[n] = std::isfinite(f) ? f : 0.0f;
  }
}

}  // namespace

std::size_t scalar_size(ScalarType type) { return info(type).size; }
std::string_view scalar_name(ScalarType type) { return info(type).name; }

std::optional<ScalarType> scalar_from_name(std::string_view name) {
  for (const TypeInfo& t : kTypes)
    if (t.name == name) return t.type;
  return std::nullopt;
}

std::string scalar_names() {
  std::string s;
  for (const TypeInfo& t : kTypes) {
    if (!s.empty()) s += ", ";
    s += t.name;
  }
  return s;
}

void convert_scalars(const unsigned char* bytes, std::size_t count, ScalarType type, Endian endian, double slope,
                     double intercept, float* out) {
  const bool swap = endian != native_endian() && scalar_size(type) > 1;
  switch (type) {
    case ScalarType::UInt8: return convert<std::uint8_t>(bytes, count, swap, slope, intercept, out);
    case ScalarType::Int8: return convert<std::int8_t>(bytes, count, swap, slope, intercept, out);
    case ScalarType::UInt16: return convert<std::uint16_t>(bytes, count, swap, slope, intercept, out);
    case ScalarType::Int16: return convert<std::int16_t>(bytes, count, swap, slope, intercept, out);
    case ScalarType::UInt32: return convert<std::uint32_t>(bytes, count, swap, slope, intercept, out);
    case ScalarType::Int32: return convert<std::int32_t>(bytes, count, swap, slope, intercept, out);
    case ScalarType::UInt64: return convert<std::uint64_t>(bytes, count, swap, slope, intercept, out);
    case ScalarType::Int64: return convert<std::int64_t>(bytes, count, swap, slope, intercept, out);
    case ScalarType::Float32: return convert<float>(bytes, count, swap, slope, intercept, out);
    case ScalarType::Float64: return convert<double>(bytes, count, swap, slope, intercept, out);
  }
}

}  // namespace deflect
