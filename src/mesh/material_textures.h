#pragma once
// The colour textures of a file's materials (glTF base colour, the diffuse
// map of OBJ, Collada, FBX, 3DS...), found and decoded once each: a texture
// shared by many materials is one Texture in the mesh, and one warning when
// it cannot be read.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "mesh/mesh_texture.h"
#include "mesh/triangle_mesh.h"

struct aiScene;
struct aiMaterial;
struct aiMesh;

namespace deflect {

class MaterialTextures {
 public:
  // `file` is the mesh file (texture paths are relative to its folder).
  // Textures that cannot be read add a line to `warnings`; files read are
  // added to `files_read` (either may be null).
  MaterialTextures(const aiScene& scene, const std::filesystem::path& file, std::uint64_t max_memory,
                   std::vector<std::string>* warnings, std::vector<std::filesystem::path>* files_read);

  struct Use {
    std::size_t texture;  // index into mesh.textures
    unsigned uv_set;      // the mesh's texture coordinate set it is laid on
  };
  // The texture of the material of `in`, appended to mesh.textures the
  // first time it is asked for; nothing when the material has none, `in`
  // lacks the UV set it is laid on (then it is not even read), or it cannot
  // be read. Textures are charged, together, to the memory limit.
  std::optional<Use> for_mesh(const aiMesh& in, TriangleMesh& mesh);

 private:
  struct Reference {
    std::string name;
    unsigned uv_set = 0;
    Texture::Wrap wrap_u = Texture::Wrap::Repeat, wrap_v = Texture::Wrap::Repeat;
  };
  static std::optional<Reference> reference_of(const aiMaterial& material);
  Texture read(const std::string& name) const;
  // What the limit leaves for the next texture.
  std::uint64_t budget() const { return max_memory_ > spent_ ? max_memory_ - spent_ : 0; }
  std::filesystem::path find_file(const std::string& name) const;

  const aiScene& scene_;
  std::filesystem::path file_;
  std::uint64_t max_memory_;
  std::vector<std::string>* warnings_;
  std::vector<std::filesystem::path>* files_read_;
  std::uint64_t spent_ = 0;  // bytes of the textures read so far
  // By the name the file gives and the wrap modes (a texture's own): the
  // index in mesh.textures, or nothing when it could not be read.
  std::map<std::tuple<std::string, int, int>, std::optional<std::size_t>> by_name_;
};

}  // namespace deflect
