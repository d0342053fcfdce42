#pragma once
// A mesh's colour texture (glTF baseColorTexture, OBJ map_Kd, a Collada or
// FBX diffuse map): linear RGB texels, looked up bilinearly at a hit's
// texture coordinates. Images of 8 or 16 bits are sRGB-encoded (glTF says so
// of base colour textures; other formats' colour maps are too in practice)
// and decoded on reading; float images (EXR, HDR) are taken as linear.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/vec.h"

namespace deflect {

struct Texture {
  enum class Wrap { Repeat, Clamp, Mirror };
  int width = 0, height = 0;
  std::vector<float> rgb;  // width * height texels, rows from the image's top
  Wrap wrap_u = Wrap::Repeat, wrap_v = Wrap::Repeat;

  // Bilinear between texel centres, at (u, v) with v up, as assimp gives
  // texture coordinates: (0, 0) is the image's bottom-left corner, (1, 1)
  // its top-right one. Outside [0, 1] the wrap modes say which texel.
  Vec3 sample(double u, double v) const;
  std::size_t bytes() const { return rgb.size() * sizeof(float); }
};

// Decodes an image file (any format the warp reads: PNG, JPEG, TIFF, EXR...).
// Throws std::runtime_error saying why (not naming the file: callers name
// the texture) when it cannot be read, or when it would take more than
// `max_memory` bytes.
Texture read_texture_file(const std::filesystem::path& file, std::uint64_t max_memory);

// Decodes an image held in memory (a GLB's or a data URI's), `format` the
// file extension its bytes would have ("png", "jpg"). Throws like read_texture_file.
Texture read_texture_bytes(const void* data, std::size_t size, const std::string& format, std::uint64_t max_memory);

// From 8-bit sRGB-encoded RGBA texels, rows from the top (assimp's
// uncompressed embedded textures). Throws std::runtime_error when empty.
Texture texture_from_rgba8(int width, int height, const std::uint8_t* rgba);

}  // namespace deflect
