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
  // The texture of material `material`, appended to mesh.textures the first
  // time it is asked for; nothing when it has none or it cannot be read.
  std::optional<Use> for_material(unsigned material, TriangleMesh& mesh);

 private:
  std::optional<Use> load(const aiMaterial& material, TriangleMesh& mesh);
  Texture read(const std::string& name) const;
  std::filesystem::path find_file(const std::string& name) const;

  const aiScene& scene_;
  std::filesystem::path file_;
  std::uint64_t max_memory_;
  std::vector<std::string>* warnings_;
  std::vector<std::filesystem::path>* files_read_;
  std::vector<std::optional<std::optional<Use>>> by_material_;  // once looked up
  // By the name the file gives and the wrap modes: the index in
  // mesh.textures, or nothing when it could not be read.
  std::map<std::tuple<std::string, int, int>, std::optional<std::size_t>> by_name_;
};

}  // namespace deflect
