#include "mesh/mesh_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "core/located_error.h"
#include "core/utf8.h"
#include "image/exr_io.h"
#include "image/image.h"
#include "image/png_io.h"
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

// A PLY header is ASCII, but the comments carry the scene and the command
// line, whose paths may not be ('dir \xc3\xa9/my mesh.obj' went into the header
// as UTF-8). Each character outside printable ASCII becomes JSON's \uXXXX
// (a UTF-16 pair above U+FFFF), so the deflect:scene comment is still the
// same JSON; a byte that is no UTF-8 becomes '?'.
std::string ascii_line(std::string_view text) {
  const std::string valid = valid_utf8(single_line(std::string(text)));
  std::string out;
  out.reserve(valid.size());
  for (std::size_t k = 0; k < valid.size();) {
    const auto b = static_cast<unsigned char>(valid[k]);
    if (b >= 0x20 && b < 0x7f) {
      out += valid[k++];
      continue;
    }
    // valid_utf8 leaves whole sequences only: a lead byte and its continuations.
    const int extra = b < 0x80 ? 0 : b < 0xe0 ? 1 : b < 0xf0 ? 2 : 3;
    std::uint32_t code = extra == 0 ? b : b & (0x3fu >> extra);
    for (int i = 1; i <= extra; ++i) code = (code << 6) | (static_cast<unsigned char>(valid[k + i]) & 0x3fu);
    k += static_cast<std::size_t>(extra) + 1;
    if (code >= 0x10000)
      out += fmt::format("\\u{:04x}\\u{:04x}", 0xd800 + ((code - 0x10000) >> 10), 0xdc00 + ((code - 0x10000) & 0x3ff));
    else
      out += fmt::format("\\u{:04x}", code);
  }
  return out;
}

// Vertex i's colour in [0, 1]: its material's, as the file gave it, or the object's.
Vec3 vertex_color(const NamedMesh& m, std::size_t i) {
  const Vec3 color = m.mesh.has_colors() && TriangleMesh::is_color(m.mesh.colors[i]) ? m.mesh.colors[i] : m.color;
  return {{std::clamp(color[0], 0.0, 1.0), std::clamp(color[1], 0.0, 1.0), std::clamp(color[2], 0.0, 1.0)}};
}

// Whether any mesh has colours, from its file or from its object's material
// (the scene's material.color: a bake of several coloured meshes came out
// all grey): then every vertex of the file carries one (readers match OBJ
// vertex colours to vertices by number, and a PLY has one vertex layout),
// meshes without colours giving their object's.
bool any_colors(const std::vector<NamedMesh>& meshes) {
  return std::any_of(meshes.begin(), meshes.end(),
                     [](const NamedMesh& m) { return m.mesh.has_colors() || m.color != Material{}.color; });
}

// The textures of all meshes, each once (meshes may share one), in order of first use.
std::vector<const Texture*> textures_of(const std::vector<NamedMesh>& meshes) {
  std::vector<const Texture*> out;
  for (const NamedMesh& m : meshes)
    if (m.mesh.has_textures())
      for (const auto& t : m.mesh.textures)
        if (std::find(out.begin(), out.end(), t.get()) == out.end()) out.push_back(t.get());
  return out;
}

// The texture triangle k lies on, as an index into `textures` (all meshes'); -1 for none.
int texture_of(const NamedMesh& m, std::size_t k, const std::vector<const Texture*>& textures) {
  const std::optional<std::size_t> own = m.mesh.texture_of(k);
  if (!own) return -1;
  const Texture* texture = m.mesh.textures[*own].get();
  return static_cast<int>(std::find(textures.begin(), textures.end(), texture) - textures.begin());
}

// Whether mesh m has faces on no texture.
bool has_plain_faces(const NamedMesh& m, const std::vector<const Texture*>& textures) {
  for (std::size_t k = 0; k < m.mesh.triangle_count(); ++k)
    if (texture_of(m, k, textures) < 0) return true;
  return false;
}

// With textures, `material_library` names the .mtl file: one material per
// texture, and one per mesh for its faces on no texture (OBJ materials last
// until the next "usemtl", across objects). Each mesh's plain faces come
// first, then those on each texture.
void write_obj(std::ofstream& out, const std::vector<NamedMesh>& meshes, const std::vector<std::string>& comments,
               const std::vector<const Texture*>& textures, const std::string& material_library) {
  // OBJ declares no encoding; Blender and assimp read it as UTF-8 (and their
  // object names so), so comments stay UTF-8, made valid: a stray byte from a
  // Latin-1 file name stopped strict UTF-8 readers at the first line.
  for (const std::string& comment : comments) out << "# " << valid_utf8(single_line(comment)) << "\n";
  if (!textures.empty()) out << "mtllib " << material_library << "\n";
  const bool colors = any_colors(meshes);
  std::size_t base = 1;  // OBJ indices are 1-based and global across objects
  for (std::size_t index = 0; index < meshes.size(); ++index) {
    const NamedMesh& m = meshes[index];
    out << "o " << single_line(m.name) << "\n";
    // The shortest text that reads back as the same double: baked positions
    // are T^-1 in double, and far from the origin a float's 9 digits are too
    // few (at x = 1e6, %.9g rounded to 0.005, beyond a tolerance of 0.004).
    for (std::size_t i = 0; i < m.mesh.positions.size(); ++i) {
      const Vec3& p = m.mesh.positions[i];
      out << fmt::format("v {} {} {}", p[0], p[1], p[2]);
      if (colors) {
        // A textured vertex without a colour of its own shows its texture as it is.
        const bool textured = m.mesh.has_textures() && TriangleMesh::is_color(m.mesh.texcoords[i]);
        const bool own = m.mesh.has_colors() && TriangleMesh::is_color(m.mesh.colors[i]);
        const Vec3 c = textured && !own ? Vec3{{1, 1, 1}} : vertex_color(m, i);
        out << fmt::format(" {:.6g} {:.6g} {:.6g}", c[0], c[1], c[2]);
      }
      out << "\n";
    }
    for (const Vec3& n : m.mesh.normals) out << fmt::format("vn {:.6f} {:.6f} {:.6f}\n", n[0], n[1], n[2]);
    // One vt per vertex (0 0 where it has none), so a corner's vt index is
    // its v index; halved along a mirrored axis (the image is written twice as wide there).
    if (!textures.empty())
      for (std::size_t i = 0; i < m.mesh.positions.size(); ++i) {
        const bool has = m.mesh.has_textures() && TriangleMesh::is_color(m.mesh.texcoords[i]);
        Vec3 uv = has ? m.mesh.texcoords[i] : Vec3{};
        if (has) {
          const Texture& t = *m.mesh.textures[static_cast<std::size_t>(uv[2])];
          if (t.wrap_u == Texture::Wrap::Mirror) uv[0] *= 0.5;
          if (t.wrap_v == Texture::Wrap::Mirror) uv[1] *= 0.5;
        }
        out << fmt::format("vt {:.9g} {:.9g}\n", uv[0], uv[1]);
      }
    // Faces without a texture first (no material: the object's colour, or the
    // vertices'), then each texture's under its material.
    for (int group = -1; group < static_cast<int>(textures.size()); ++group) {
      bool named = false;
      for (std::size_t k = 0; k < m.mesh.triangle_count(); ++k) {
        if (texture_of(m, k, textures) != group) continue;
        const auto& t = m.mesh.triangles[k];
        if (group < 0) {
          if (!named && !textures.empty()) out << fmt::format("usemtl deflect_plain_{}\n", index), named = true;
          out << fmt::format("f {0}//{0} {1}//{1} {2}//{2}\n", t[0] + base, t[1] + base, t[2] + base);
          continue;
        }
        if (!named) out << fmt::format("usemtl deflect_texture_{}\n", group), named = true;
        out << fmt::format("f {0}/{0}/{0} {1}/{1}/{1} {2}/{2}/{2}\n", t[0] + base, t[1] + base, t[2] + base);
      }
    }
    base += m.mesh.positions.size();
  }
}

// The texture's image as written. MTL cannot say "mirror", so a mirrored
// axis is written twice as long, the second copy flipped (vertically the
// flipped copy goes on top, v running up), and its coordinates halved:
// repeating that shows what mirroring the original did, bilinear edges included.
Image texture_image(const Texture& t) {
  const bool mirror_u = t.wrap_u == Texture::Wrap::Mirror, mirror_v = t.wrap_v == Texture::Wrap::Mirror;
  Image image = Image::blank(t.width * (mirror_u ? 2 : 1), t.height * (mirror_v ? 2 : 1));
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      int sx = x, sy = mirror_v ? y - t.height : y;
      if (sx >= t.width) sx = 2 * t.width - 1 - sx;
      if (sy < 0) sy = -1 - sy;
      const float* from = &t.rgb[(static_cast<std::size_t>(sy) * t.width + sx) * 3];
      float* to = image.pixel(x, y);
      to[0] = from[0], to[1] = from[1], to[2] = from[2], to[3] = 1.0f;
    }
  return image;
}

// Textures with values above 1 (from EXR or HDR files) go to EXR, the rest to 8-bit sRGB PNG.
bool needs_float(const Texture& t) {
  return std::any_of(t.rgb.begin(), t.rgb.end(), [](float v) { return v > 1.0f; });
}

std::string wrap_options(const Texture& t) {
  // MTL has only "-clamp on" (for both directions); mirroring cannot be said.
  return t.wrap_u == Texture::Wrap::Clamp && t.wrap_v == Texture::Wrap::Clamp ? "-clamp on " : "";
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

// Whether float would round some position by more than 1/16 of the tolerance
// there. Most files stay float (half the bytes, and what PLY readers expect
// most); a mesh far from the origin, where floats are coarse, gets double.
bool needs_double_positions(const std::vector<NamedMesh>& meshes, const std::optional<PositionTolerance>& positions) {
  if (!positions) return false;
  for (const NamedMesh& m : meshes)
    for (const Vec3& p : m.mesh.positions) {
      const Vec3 rounded{{static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])}};
      if (length(rounded - p) > positions->tolerance.at(length(p - positions->eye)) / 16) return true;
    }
  return false;
}

void write_ply(std::ofstream& out, const std::vector<NamedMesh>& meshes, const std::vector<std::string>& comments,
               const std::optional<PositionTolerance>& positions) {
  std::size_t vertices = 0, faces = 0;
  for (const NamedMesh& m : meshes) vertices += m.mesh.positions.size(), faces += m.mesh.triangles.size();
  const bool colors = any_colors(meshes);
  const bool doubles = needs_double_positions(meshes, positions);
  if (vertices > UINT32_MAX) throw std::runtime_error("too many vertices for a PLY file");
  out << "ply\nformat binary_little_endian 1.0\n";
  for (const std::string& comment : comments) out << "comment " << ascii_line(comment) << "\n";
  out << "element vertex " << vertices << "\n"
      << (doubles ? "property double x\nproperty double y\nproperty double z\n"
                  : "property float x\nproperty float y\nproperty float z\n")
      << "property float nx\nproperty float ny\nproperty float nz\n"
      << (colors ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "")
      << "element face " << faces << "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const NamedMesh& m : meshes)
    for (std::size_t i = 0; i < m.mesh.positions.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        if (doubles) put_le(out, m.mesh.positions[i][k]);
        else put_le(out, static_cast<float>(m.mesh.positions[i][k]));
      }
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

std::vector<std::filesystem::path> texture_files_for(const std::filesystem::path& out,
                                                     const std::vector<NamedMesh>& meshes) {
  const std::vector<const Texture*> textures = textures_of(meshes);
  if (textures.empty() || mesh_format_for(out) != MeshFormat::Obj) return {};
  std::vector<std::filesystem::path> files{std::filesystem::path(out).replace_extension(".mtl")};
  for (std::size_t k = 0; k < textures.size(); ++k) {
    std::filesystem::path image = out;
    image.replace_filename(
        fmt::format("{}_texture_{}.{}", out.stem().string(), k, needs_float(*textures[k]) ? "exr" : "png"));
    files.push_back(image);
  }
  return files;
}

bool has_textures(const std::vector<NamedMesh>& meshes) { return !textures_of(meshes).empty(); }

void write_meshes_atomically(const std::vector<NamedMesh>& meshes, const std::filesystem::path& out,
                             const std::vector<std::string>& comments,
                             const std::optional<PositionTolerance>& positions) {
  const MeshFormat format = mesh_format_for(out);
  const std::filesystem::path folder = out.parent_path().empty() ? "." : out.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw LocatedError(fmt::format("{}: error: cannot write mesh: folder '{}' {}", out.string(),
                                         folder.string(),
                                         std::filesystem::exists(folder, ec) ? "is not a folder" : "does not exist"));
  const std::vector<const Texture*> textures = format == MeshFormat::Obj ? textures_of(meshes)
                                                                         : std::vector<const Texture*>{};
  const std::vector<std::filesystem::path> sidecars = texture_files_for(out, meshes);
  // Every file goes to a temporary sibling first; the OBJ, which names the
  // others, is renamed into place last. A target that is a folder would fail
  // its rename after others had replaced theirs: refused before any is written.
  for (const std::filesystem::path& target : sidecars)
    if (std::filesystem::is_directory(target, ec))
      throw LocatedError(fmt::format("{}: error: cannot write '{}': it is a folder", out.string(), target.string()));
  if (std::filesystem::is_directory(out, ec))
    throw LocatedError(fmt::format("{}: error: cannot write the mesh: it is a folder", out.string()));
  std::vector<std::unique_ptr<TemporaryFile>> staged;
  if (!textures.empty()) {
    staged.push_back(std::make_unique<TemporaryFile>(sidecars[0]));
    std::ofstream mtl(staged.back()->path(), std::ios::binary | std::ios::trunc);
    mtl << "# the textures of " << out.filename().string() << ", written by deflect bake\n";
    for (std::size_t k = 0; k < textures.size(); ++k)
      mtl << fmt::format("newmtl deflect_texture_{}\nKd 1 1 1\nmap_Kd {}{}\n", k, wrap_options(*textures[k]),
                         sidecars[k + 1].filename().string());
    // A mesh's faces on no texture: its colour (white where the vertices carry theirs).
    const bool colors = any_colors(meshes);
    for (std::size_t k = 0; k < meshes.size(); ++k) {
      if (!has_plain_faces(meshes[k], textures)) continue;
      const Vec3 c = colors ? Vec3{{1, 1, 1}} : vertex_color(meshes[k], 0);
      mtl << fmt::format("newmtl deflect_plain_{}\nKd {:.6g} {:.6g} {:.6g}\n", k, c[0], c[1], c[2]);
    }
    mtl.close();
    if (!mtl) throw LocatedError(fmt::format("{}: error: writing the material library failed", sidecars[0].string()));
    for (std::size_t k = 0; k < textures.size(); ++k) {
      staged.push_back(std::make_unique<TemporaryFile>(sidecars[k + 1]));
      if (needs_float(*textures[k])) write_exr(texture_image(*textures[k]), staged.back()->path());
      else write_png(texture_image(*textures[k]), staged.back()->path());
    }
  }
  TemporaryFile temp(out);
  {
    errno = 0;
    std::ofstream file(temp.path(), std::ios::binary | std::ios::trunc);
    if (!file) {  // libstdc++ opens with fopen, which leaves the reason in errno
      const int err = errno;
      throw LocatedError(fmt::format("{}: error: cannot create '{}'{}", out.string(), temp.path().string(),
                                     err ? fmt::format(" ({})", std::strerror(err)) : std::string()));
    }
    if (format == MeshFormat::Obj) write_obj(file, meshes, comments, textures, sidecars.empty() ? "" : sidecars[0].filename().string());
    else write_ply(file, meshes, comments, positions);
    file.flush();
    if (!file) throw LocatedError(fmt::format("{}: error: writing the mesh failed (disk full?)", out.string()));
  }
  const DeferredSignals renaming;  // the sidecars and the mesh appear together
  for (auto& file : staged) file->commit();
  temp.commit();
}

}  // namespace deflect
