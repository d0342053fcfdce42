#pragma once
// Writing baked meshes: Wavefront OBJ (text: v, vn, f v//vn, one "o" per mesh,
// and with textures vt, f v/vt/vn and a material library)
// or PLY (binary little-endian: x y z as float, or as double where float would
// round them by more than a small part of the tolerance; float nx ny nz, uint
// triangle lists, all meshes merged). When any mesh has file colours, every vertex carries one
// (OBJ: "v x y z r g b", as MeshLab and Blender read it; PLY: uchar red green
// blue). Hand-written rather than assimp's exporter: both are a few lines,
// and we control precision, names and atomicity.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/tolerance.h"
#include "mesh/triangle_mesh.h"
#include "render/material.h"

namespace deflect {

enum class MeshFormat { Obj, Ply };

// The format for `path`'s extension (case-insensitive .obj or .ply). Throws
// InputError "<path>: error: unsupported output format ..." otherwise, so a
// command can refuse a bad output path before doing any work.
MeshFormat mesh_format_for(const std::filesystem::path& path);

struct NamedMesh {
  std::string name;
  TriangleMesh mesh;
  Vec3 color = Material{}.color;  // for vertices without a file colour: the object's material colour
};

// The files an OBJ output of `meshes` brings along when they have textures:
// its material library OUT.mtl, then OUT_texture_K.png for each texture
// (OUT_texture_K.exr for one with values above 1). None for PLY, which has
// no textures, or without textures.
std::vector<std::filesystem::path> texture_files_for(const std::filesystem::path& out,
                                                     const std::vector<NamedMesh>& meshes);
// Whether any of the meshes shows a texture.
bool has_textures(const std::vector<NamedMesh>& meshes);

// How closely the file must hold the positions: the bake's tolerance, at each
// vertex's distance from the eye (as BakeSettings evaluates it).
struct PositionTolerance {
  Tolerance tolerance;
  Vec3 eye{};
};

// `comments` go in the header, one line each (OBJ "#", PLY "comment"): in a
// PLY as ASCII (other characters as JSON's \uXXXX), in an OBJ as UTF-8; a
// byte that is no UTF-8 as '?' in both.
// OBJ positions are written with the fewest digits that read back as the same
// double. PLY positions are float unless rounding some vertex to float would
// move it by more than 1/16 of `positions`' tolerance there (a mesh far from
// the origin: at x = 1e6 floats are 0.0625 apart); then every position of the
// file is double. Without `positions` (a mesh not baked), float.
// OBJ with textured meshes: "vt" per vertex, the textured faces under a
// material per texture, and the texture_files_for() written beside it
// (8-bit sRGB PNG, or float EXR; a mirrored axis written twice over, the
// copy flipped, with its coordinates halved, since MTL cannot say "mirror").
// Writes a temporary sibling and renames it over `out` once complete: a failed
// write (missing folder, full disk) throws std::runtime_error, leaves no file
// behind and leaves an existing `out` untouched.
void write_meshes_atomically(const std::vector<NamedMesh>& meshes, const std::filesystem::path& out,
                             const std::vector<std::string>& comments,
                             const std::optional<PositionTolerance>& positions = std::nullopt);

}  // namespace deflect
