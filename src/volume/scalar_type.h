#pragma once
// The voxel types volume files store, and their conversion to the float values
// the renderer samples. One enum serves NIfTI, NRRD and raw files alike.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace deflect {

enum class ScalarType { UInt8, Int8, UInt16, Int16, UInt32, Int32, UInt64, Int64, Float32, Float64 };
enum class Endian { Little, Big };

std::size_t scalar_size(ScalarType type);
// "uint8", "int16", "float32", ...: the names scene files use for raw volumes.
std::string_view scalar_name(ScalarType type);
std::optional<ScalarType> scalar_from_name(std::string_view name);
// The names scalar_from_name() knows, for error messages.
std::string scalar_names();

inline Endian native_endian() {
  const std::uint16_t probe = 1;
  return *reinterpret_cast<const unsigned char*>(&probe) == 1 ? Endian::Little : Endian::Big;
}

// Converts `count` packed values of `type` (in byte order `endian`) to float,
// as value * slope + intercept. Non-finite results become 0: a NaN would poison
// every trilinear sample that touches it.
void convert_scalars(const unsigned char* bytes, std::size_t count, ScalarType type, Endian endian, double slope,
                     double intercept, float* out);

}  // namespace deflect
