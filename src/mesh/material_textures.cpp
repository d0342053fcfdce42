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
#include "core/uri.h"
#include "scene/memory_limit.h"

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

// How a message names a texture: embedded ones by their number.
std::string texture_name(const std::string& name) {
  if (name.empty()) return "a texture without a name";
  if (name[0] == '*') return "embedded texture " + name.substr(1);
  return "texture '" + name + "'";
}

}  // namespace

MaterialTextures::MaterialTextures(const aiScene& scene, const std::filesystem::path& file, std::uint64_t max_memory,
                                   std::vector<std::string>* warnings, std::vector<std::filesystem::path>* files_read)
    : scene_(scene), file_(file), max_memory_(max_memory), warnings_(warnings), files_read_(files_read) {}

std::optional<MaterialTextures::Reference> MaterialTextures::reference_of(const aiMaterial& material) {
  for (const aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}) {
    if (material.GetTextureCount(type) == 0) continue;
    aiString where;
    Reference r;
    aiTextureMapMode modes[3] = {aiTextureMapMode_Wrap, aiTextureMapMode_Wrap, aiTextureMapMode_Wrap};
    if (material.GetTexture(type, 0, &where, nullptr, &r.uv_set, nullptr, nullptr, modes) != AI_SUCCESS) continue;
    r.name = where.C_Str();
    r.wrap_u = wrap_of(modes[0]);
    r.wrap_v = wrap_of(modes[1]);
    return r;
  }
  return std::nullopt;
}

std::optional<MaterialTextures::Use> MaterialTextures::for_mesh(const aiMesh& in, TriangleMesh& mesh) {
  if (in.mMaterialIndex >= scene_.mNumMaterials) return std::nullopt;
  const std::optional<Reference> ref = reference_of(*scene_.mMaterials[in.mMaterialIndex]);
  if (!ref || !in.HasTextureCoords(ref->uv_set)) return std::nullopt;  // nowhere to lay it
  const auto key = std::make_tuple(ref->name, static_cast<int>(ref->wrap_u), static_cast<int>(ref->wrap_v));
  auto known = by_name_.find(key);
  if (known == by_name_.end()) {
    std::optional<std::size_t> index;
    try {
      Texture texture = read(ref->name);
      texture.wrap_u = ref->wrap_u;
      texture.wrap_v = ref->wrap_v;
      spent_ += texture.bytes();
      mesh.textures.push_back(std::make_shared<const Texture>(std::move(texture)));
      index = mesh.textures.size() - 1;
    } catch (const std::exception& e) {
      if (warnings_)
        warnings_->push_back(fmt::format("{} of mesh file '{}' is left off ({}); its material's colour shows",
                                         texture_name(ref->name), file_.string(), e.what()));
    }
    known = by_name_.emplace(key, index).first;
  }
  if (!known->second) return std::nullopt;
  return Use{*known->second, ref->uv_set};
}

Texture MaterialTextures::read(const std::string& name) const {
  if (const aiTexture* embedded = scene_.GetEmbeddedTexture(name.c_str())) {
    if (embedded->mHeight == 0)  // compressed: mWidth bytes of a PNG, JPEG...
      return read_texture_bytes(embedded->pcData, embedded->mWidth, embedded->achFormatHint, budget());
    const double texels = static_cast<double>(embedded->mWidth) * embedded->mHeight;
    if (const std::string excess = memory_excess(texels * 16, budget(),
                                                 fmt::format("a texture of {} x {} texels", embedded->mWidth,
                                                             embedded->mHeight));
        !excess.empty())
      throw std::runtime_error(excess);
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
  return read_texture_file(path, budget());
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
  if (const std::string decoded = percent_decoded(portable); decoded != portable) spellings.push_back(decoded);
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
