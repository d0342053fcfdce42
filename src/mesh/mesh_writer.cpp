#include "mesh/mesh_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "core/located_error.h"
#include "image/temporary_file.h"
#include "scene/json/input_error.h"

namespace deflect {
namespace {

// One line: comments must not break the file format.
std::string single_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

// Vertex i's colour in [0, 1]: its material's, as the file gave it, or the object's.
Vec3 vertex_color(const NamedMesh& m, std::size_t i) {
  const Vec3 color = m.mesh.has_colors() && TriangleMesh::is_color(m.mesh.colors[i]) ? m.mesh.colors[i] : m.color;
  return {{std::clamp(color[0], 0.0, 1.0), std::clamp(color[1], 0.0, 1.0), std::clamp(color[2], 0.0, 1.0)}};
}

// Whether any mesh has colours: then every vertex of the file carries one
// (readers match OBJ vertex colours to vertices by number, and a PLY has one
// vertex layout), meshes without colours giving their object's.
bool any_colors(const std::vector<NamedMesh>& meshes) {
  return std::any_of(meshes.begin(), meshes.end(), [](const NamedMesh& m) { return m.mesh.has_colors(); });
}

void write_obj(std::ofstream& out, const std::vector<NamedMesh>& meshes, const std::vector<std::string>& comments) {
  for (const std::string& comment : comments) out << "# " << single_line(comment) << "\n";
  const bool colors = any_colors(meshes);
  std::size_t base = 1;  // OBJ indices are 1-based and global across objects
  for (const NamedMesh& m : meshes) {
    out << "o " << single_line(m.name) << "\n";
    // %.9g keeps every float bit; the mesh was float in its file to begin with.
    for (std::size_t i = 0; i < m.mesh.positions.size(); ++i) {
      const Vec3& p = m.mesh.positions[i];
      out << fmt::format("v {:.9g} {:.9g} {:.9g}", p[0], p[1], p[2]);
      if (colors) {
        const Vec3 c = vertex_color(m, i);
        out << fmt::format(" {:.6g} {:.6g} {:.6g}", c[0], c[1], c[2]);
      }
      out << "\n";
    }
    for (const Vec3& n : m.mesh.normals) out << fmt::format("vn {:.6f} {:.6f} {:.6f}\n", n[0], n[1], n[2]);
    for (const auto& t : m.mesh.triangles)
      out << fmt::format("f {0}//{0} {1}//{1} {2}//{2}\n", t[0] + base, t[1] + base, t[2] + base);
    base += m.mesh.positions.size();
  }
}

template <typename T>
void put_le(std::ofstream& out, T value) {
  static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  out.write(reinterpret_cast<const char*>(bytes), sizeof(T));
}

void write_ply(std::ofstream& out, const std::vector<NamedMesh>& meshes, const std::vector<std::string>& comments) {
  std::size_t vertices = 0, faces = 0;
  for (const NamedMesh& m : meshes) vertices += m.mesh.positions.size(), faces += m.mesh.triangles.size();
  const bool colors = any_colors(meshes);
  if (vertices > UINT32_MAX) throw std::runtime_error("too many vertices for a PLY file");
  out << "ply\nformat binary_little_endian 1.0\n";
  for (const std::string& comment : comments) out << "comment " << single_line(comment) << "\n";
  out << "element vertex " << vertices << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property float nx\nproperty float ny\nproperty float nz\n"
      << (colors ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "")
      << "element face " << faces << "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const NamedMesh& m : meshes)
    for (std::size_t i = 0; i < m.mesh.positions.size(); ++i) {
      for (int k = 0; k < 3; ++k) put_le(out, static_cast<float>(m.mesh.positions[i][k]));
      for (int k = 0; k < 3; ++k) put_le(out, static_cast<float>(m.mesh.normals[i][k]));
      if (!colors) continue;
      const Vec3 c = vertex_color(m, i);
      for (int k = 0; k < 3; ++k) put_le(out, static_cast<std::uint8_t>(std::lround(255.0 * c[k])));
    }
  std::uint32_t base = 0;
  for (const NamedMesh& m : meshes) {
    for (const auto& t : m.mesh.triangles) {
      put_le(out, static_cast<std::uint8_t>(3));
      for (int k = 0; k < 3; ++k) put_le(out, static_cast<std::uint32_t>(t[k] + base));
    }
    base += static_cast<std::uint32_t>(m.mesh.positions.size());
  }
}

}  // namespace

MeshFormat mesh_format_for(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".ply") return MeshFormat::Ply;
  fail_at({path.string()}, ext.empty() ? std::string("output file has no extension (use .obj or .ply)")
                                       : "unsupported output format '" + path.extension().string() +
                                             "' (use .obj or .ply)");
}

void write_meshes_atomically(const std::vector<NamedMesh>& meshes, const std::filesystem::path& out,
                             const std::vector<std::string>& comments) {
  const MeshFormat format = mesh_format_for(out);
  const std::filesystem::path folder = out.parent_path().empty() ? "." : out.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw LocatedError(fmt::format("{}: error: cannot write mesh: folder '{}' {}", out.string(),
                                         folder.string(),
                                         std::filesystem::exists(folder, ec) ? "is not a folder" : "does not exist"));
  TemporaryFile temp(out);
  {
    std::ofstream file(temp.path(), std::ios::binary | std::ios::trunc);
    if (!file) throw LocatedError(fmt::format("{}: error: cannot create '{}'", out.string(), temp.path().string()));
    if (format == MeshFormat::Obj) write_obj(file, meshes, comments);
    else write_ply(file, meshes, comments);
    file.flush();
    if (!file) throw LocatedError(fmt::format("{}: error: writing the mesh failed (disk full?)", out.string()));
  }
  temp.commit();
}

}  // namespace deflect
