#include "mesh/material_textures.h"

#include <assimp/material.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <stdexcept>
#include <system_error>

#include "core/ascii_lower.h"

namespace deflect {
namespace {

Texture::Wrap wrap_of(aiTextureMapMode mode) {
  switch (mode) {
    case aiTextureMapMode_Clamp:
    case aiTextureMapMode_Decal:
      return Texture::Wrap::Clamp;
    case aiTextureMapMode_Mirror:
      return Texture::Wrap::Mirror;
    default:
      return Texture::Wrap::Repeat;
  }
}

// "%20" and the like, as URIs write them (glTF image URIs); nothing when
// there is no escape or one is broken.
std::optional<std::string> percent_decoded(const std::string& text) {
  if (text.find('%') == std::string::npos) return std::nullopt;
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text[k] != '%') {
      out += text[k];
      continue;
    }
    if (k + 2 >= text.size() || !std::isxdigit(static_cast<unsigned char>(text[k + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(text[k + 2])))
      return std::nullopt;
    out += static_cast<char>(std::stoi(text.substr(k + 1, 2), nullptr, 16));
    k += 2;
  }
  return out;
}

// How a message names a texture: embedded ones by their number.
std::string texture_name(const std::string& name) {
  if (name.empty()) return "a texture without a name";
  if (name[0] == '*') return "embedded texture " + name.substr(1);
  return "texture '" + name + "'";
}

}  // namespace

MaterialTextures::MaterialTextures(const aiScene& scene, const std::filesystem::path& file, std::uint64_t max_memory,
                                   std::vector<std::string>* warnings, std::vector<std::filesystem::path>* files_read)
    : scene_(scene),
      file_(file),
      max_memory_(max_memory),
      warnings_(warnings),
      files_read_(files_read),
      by_material_(scene.mNumMaterials) {}

std::optional<MaterialTextures::Use> MaterialTextures::for_material(unsigned material, TriangleMesh& mesh) {
  if (material >= by_material_.size()) return std::nullopt;
  if (!by_material_[material]) by_material_[material] = load(*scene_.mMaterials[material], mesh);
  return *by_material_[material];
}

std::optional<MaterialTextures::Use> MaterialTextures::load(const aiMaterial& material, TriangleMesh& mesh) {
  for (const aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}) {
    if (material.GetTextureCount(type) == 0) continue;
    aiString where;
    unsigned uv_set = 0;
    aiTextureMapMode modes[3] = {aiTextureMapMode_Wrap, aiTextureMapMode_Wrap, aiTextureMapMode_Wrap};
    if (material.GetTexture(type, 0, &where, nullptr, &uv_set, nullptr, nullptr, modes) != AI_SUCCESS) continue;
    const std::string name = where.C_Str();
    const Texture::Wrap wrap_u = wrap_of(modes[0]), wrap_v = wrap_of(modes[1]);
    const auto key = std::make_tuple(name, static_cast<int>(wrap_u), static_cast<int>(wrap_v));
    auto known = by_name_.find(key);
    if (known == by_name_.end()) {
      std::optional<std::size_t> index;
      try {
        Texture texture = read(name);
        texture.wrap_u = wrap_u;
        texture.wrap_v = wrap_v;
        mesh.textures.push_back(std::make_shared<const Texture>(std::move(texture)));
        index = mesh.textures.size() - 1;
      } catch (const std::exception& e) {
        if (warnings_)
          warnings_->push_back(fmt::format("{} of mesh file '{}' is left off ({}); its material's colour shows",
                                           texture_name(name), file_.string(), e.what()));
      }
      known = by_name_.emplace(key, index).first;
    }
    if (!known->second) return std::nullopt;
    return Use{*known->second, uv_set};
  }
  return std::nullopt;
}

Texture MaterialTextures::read(const std::string& name) const {
  if (const aiTexture* embedded = scene_.GetEmbeddedTexture(name.c_str())) {
    if (embedded->mHeight == 0)  // compressed: mWidth bytes of a PNG, JPEG...
      return read_texture_bytes(embedded->pcData, embedded->mWidth, embedded->achFormatHint, max_memory_);
    std::vector<std::uint8_t> rgba(std::size_t{embedded->mWidth} * embedded->mHeight * 4);
    for (std::size_t k = 0; k < rgba.size() / 4; ++k) {
      const aiTexel& t = embedded->pcData[k];
      rgba[k * 4 + 0] = t.r, rgba[k * 4 + 1] = t.g, rgba[k * 4 + 2] = t.b, rgba[k * 4 + 3] = t.a;
    }
    return texture_from_rgba8(static_cast<int>(embedded->mWidth), static_cast<int>(embedded->mHeight), rgba.data());
  }
  if (name.empty()) throw std::runtime_error("the file names no image");
  if (name[0] == '*') throw std::runtime_error("the file embeds no such texture");
  const std::filesystem::path path = find_file(name);
  if (files_read_) files_read_->push_back(path);
  try {
    return read_texture_file(path, max_memory_);
  } catch (const std::exception& e) {
    // The image reader's messages start with the path; say only why.
    std::string what = e.what();
    const std::string prefix = path.string() + ": error: ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    throw std::runtime_error(what);
  }
}

// Relative to the mesh file or absolute, as written; written on Windows, with
// backslashes; percent-escaped, as URIs are. Failing those, by its file name
// alone beside the mesh (an absolute path from the machine that made the
// file), in any case of letters (3DS files name "TEST.PNG" for test.png).
std::filesystem::path MaterialTextures::find_file(const std::string& name) const {
  std::string portable = name;
  std::replace(portable.begin(), portable.end(), '\\', '/');
  const std::filesystem::path folder = file_.parent_path();
  std::vector<std::string> spellings{portable};
  if (const auto decoded = percent_decoded(portable)) spellings.push_back(*decoded);
  std::error_code ec;
  std::optional<std::filesystem::path> folder_named;
  for (const std::string& spelling : spellings) {
    const std::filesystem::path given(spelling);
    for (const std::filesystem::path& path : {given.is_absolute() ? given : folder / given, folder / given.filename()}) {
      if (std::filesystem::is_regular_file(path, ec)) return path;
      if (std::filesystem::is_directory(path, ec) && !folder_named) folder_named = path;
    }
  }
  for (const std::string& spelling : spellings) {
    const std::string wanted = ascii_lower(std::filesystem::path(spelling).filename().string());
    for (const auto& entry : std::filesystem::directory_iterator(folder.empty() ? "." : folder, ec))
      if (ascii_lower(entry.path().filename().string()) == wanted && entry.is_regular_file(ec)) return entry.path();
  }
  if (folder_named) throw std::runtime_error(fmt::format("'{}' is a folder, not an image", folder_named->string()));
  throw std::runtime_error("no such file");
}

}  // namespace deflect
