// Mesh colour textures: the lookup (bilinear, v up, wrap modes, sRGB
// decoding) against answers worked out here, and the whole path from OBJ
// map_Kd and glTF baseColorTexture (a data URI) to rendered pixels, through
// subdivision and baking; a texture that cannot be read is a warning.
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <png.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <vector>

#include "mesh/bake_scene.h"
#include "mesh/mesh_texture.h"
#include "image/exr_io.h"
#include "mesh/mesh_writer.h"
#include "mesh_loader_fixture.h"
#include "render/renderer.h"

namespace deflect::testing_mesh {
namespace {

using Rgb8 = std::array<int, 3>;

// 4 x 4 texels in four quadrants of one colour each, rows from the top.
constexpr Rgb8 kTopLeft{200, 30, 60}, kTopRight{20, 180, 90}, kBottomLeft{60, 70, 220}, kBottomRight{240, 220, 40};
Rgb8 quadrant_texel(int x, int y) {
  if (y < 2) return x < 2 ? kTopLeft : kTopRight;
  return x < 2 ? kBottomLeft : kBottomRight;
}

// The sRGB curve (IEC 61966-2-1), written out here rather than taken from the code under test.
double linear_of(int byte) {
  const double c = byte / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
Vec3 linear_of(const Rgb8& c) { return Vec3{{linear_of(c[0]), linear_of(c[1]), linear_of(c[2])}}; }

// An 8-bit RGB PNG through libpng itself.
std::vector<unsigned char> png_bytes(int width, int height, const std::function<Rgb8(int, int)>& texel) {
  std::vector<unsigned char> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        auto* v = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(p));
        v->insert(v->end(), data, data + n);
      },
      nullptr);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<unsigned char> row(static_cast<std::size_t>(width) * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) row[static_cast<std::size_t>(x) * 3 + c] = static_cast<unsigned char>(texel(x, y)[c]);
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

std::string base64(const void* data, std::size_t n) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string out;
  for (std::size_t i = 0; i < n; i += 3) {
    const unsigned v = (b[i] << 16) | (i + 1 < n ? b[i + 1] << 8 : 0) | (i + 2 < n ? b[i + 2] : 0);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < n ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < n ? kDigits[v & 63] : '=';
  }
  return out;
}

// The unit square in z = 0, its texture coordinates running with x and y
// (OBJ's vt has v up, as the image's bottom row is v = 0).
constexpr const char* kQuadObj =
    "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "usemtl painted\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";

// The same square in glTF, whose texture coordinates have v down (0 at the
// image's top row); with `sampler`, the texture's sampler JSON, and the
// coordinates running over `span` periods of it.
std::string quad_gltf(const std::string& png_base64, const std::string& sampler = "", float span = 1) {
  const float positions[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const float uvs[4][2] = {{0, span}, {span, span}, {span, 0}, {0, 0}};
  const std::uint16_t indices[6] = {0, 1, 2, 0, 2, 3};
  std::string bin(reinterpret_cast<const char*>(positions), sizeof positions);
  bin.append(reinterpret_cast<const char*>(uvs), sizeof uvs);
  bin.append(reinterpret_cast<const char*>(indices), sizeof indices);
  return fmt::format(R"({{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
  "materials": [{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}}}}}],
  "textures": [{{"source": 0{}}}], "images": [{{"uri": "data:image/png;base64,{}"}}],{}
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "TEXCOORD_0": 1}}, "indices": 2, "material": 0}}]}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
                {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"}},
                {{"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 48, "byteLength": 32}},
                  {{"buffer": 0, "byteOffset": 80, "byteLength": 12}}],
  "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}]}})",
                     sampler.empty() ? "" : R"(, "sampler": 0)", png_base64,
                     sampler.empty() ? "" : R"( "samplers": [)" + sampler + "],", bin.size(),
                     base64(bin.data(), bin.size()));
}

class MeshTexture : public MeshLoader {
 protected:
  void SetUp() override {
    MeshLoader::SetUp();
    const std::vector<unsigned char> png = png_bytes(4, 4, quadrant_texel);
    write("quad.png", std::string(png.begin(), png.end()));
    write("quad.mtl", "newmtl painted\nKd 1 1 1\nmap_Kd quad.png\n");
    write("quad.obj", kQuadObj);
    write("quad.gltf", quad_gltf(base64(png.data(), png.size())));
  }

  // The unit square from above.
  std::function<Vec3(double, double)> top_view(const std::string& object) const {
    return testing_mesh::top_view(object, dir_, 0, 0, 1);
  }

  // Each quadrant's inner part (where bilinear lookups blend texels of one
  // colour only) shows its texels' colour, sRGB-decoded, times `light`.
  static void expect_quadrants(const std::function<Vec3(double, double)>& pixel, const Vec3& factor) {
    const double light = Material{}.ambient + Material{}.diffuse;
    const struct {
      double x, y;
      Rgb8 texel;
    } probes[] = {{0.25, 0.75, kTopLeft}, {0.75, 0.75, kTopRight}, {0.25, 0.25, kBottomLeft}, {0.75, 0.25, kBottomRight},
                  {0.15, 0.85, kTopLeft}, {0.82, 0.18, kBottomRight}};
    for (const auto& probe : probes) {
      const Vec3 got = pixel(probe.x, probe.y), want = hadamard(linear_of(probe.texel), factor) * light;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-4) << "at x = " << probe.x << ", y = " << probe.y;
    }
  }
};

TEST(TextureLookup, BilinearBetweenTexelCentresWithVUp) {
  // 2 x 2 texels with values chosen apart: top row a b, bottom row c d.
  Texture t;
  t.width = t.height = 2;
  const Vec3 a{{1, 0, 0}}, b{{0, 1, 0}}, c{{0, 0, 1}}, d{{1, 1, 1}};
  for (const Vec3& v : {a, b, c, d})
    for (int k = 0; k < 3; ++k) t.rgb.push_back(static_cast<float>(v[k]));
  const auto expect = [&](double u, double v, const Vec3& want) {
    const Vec3 got = t.sample(u, v);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 1e-12) << "at (" << u << ", " << v << ")";
  };
  // Texel centres: u = 0.25, 0.75; v = 0.75 is the top row, v = 0.25 the bottom one.
  expect(0.25, 0.75, a);
  expect(0.75, 0.75, b);
  expect(0.25, 0.25, c);
  expect(0.75, 0.25, d);
  expect(0.5, 0.5, (a + b + c + d) * 0.25);
  // A quarter of the way from a's centre towards b's: 0.25 + 0.125.
  expect(0.375, 0.75, a * 0.75 + b * 0.25);

  // Repeat (the default): one period further is the same place; u = 0 is
  // halfway between the last column and the first.
  expect(1.25, 0.75, a);
  expect(-0.75, -1.75, c);
  expect(0.0, 0.75, (a + b) * 0.5);
  // Clamp: beyond an edge, the edge texel.
  t.wrap_u = t.wrap_v = Texture::Wrap::Clamp;
  expect(-3.0, 0.75, a);
  expect(0.0, 0.75, a);
  expect(1.7, -2.0, d);
  // Mirror: 1 + x shows 1 - x.
  t.wrap_u = t.wrap_v = Texture::Wrap::Mirror;
  expect(1.25, 0.75, b);
  expect(1.75, 0.75, a);
  expect(0.0, 0.75, a);
  expect(-0.25, 0.75, a);
  // Coordinates no finite pattern holds take the first texel; huge ones stay finite.
  for (double bad : {std::nan(""), HUGE_VAL})
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(t.sample(bad, 0.5)[k]));
  EXPECT_TRUE(std::isfinite(t.sample(1e300, -1e300)[0]));
}

TEST_F(MeshTexture, FilesAreDecodedFromSrgb) {
  const Texture t = read_texture_file(dir_ / "quad.png", 1 << 30);
  ASSERT_EQ(t.width, 4);
  ASSERT_EQ(t.height, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(t.rgb[(static_cast<std::size_t>(y) * 4 + x) * 3 + c], linear_of(quadrant_texel(x, y)[c]), 1e-6);
  // Over the memory limit: refused, with the limit named.
  try {
    (void)read_texture_file(dir_ / "quad.png", 100);
    ADD_FAILURE() << "a texture over the limit was read";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("--max-memory"), std::string::npos) << e.what();
  }
}

// 32-bit integer and double files are held as double (the warp's exact
// types): their texels are the values as they are, integers over their
// maximum, with no negative, NaN or infinite colour; and they count 8 bytes
// a sample against the memory limit.
TEST_F(MeshTexture, ThirtyTwoBitIntegerAndDoubleTexturesAreRead) {
  const auto write_grey = [&](const std::string& name, OIIO::TypeDesc type, const void* samples) {
    OIIO::ImageSpec spec(3, 2, 1, type);
    auto out = OIIO::ImageOutput::create((dir_ / name).string());
    ASSERT_TRUE(out && out->open((dir_ / name).string(), spec)) << OIIO::geterror();
    ASSERT_TRUE(out->write_image(type, samples));  // as stored: no conversion
    ASSERT_TRUE(out->close());
  };
  const double doubles[6] = {0.25, std::nan(""), -1.0, 1e300, HUGE_VAL, 0.75};
  const std::uint32_t integers[6] = {0, 4294967295u, 1073741824u, 16777217u, 3000000001u, 5};
  write_grey("d.tif", OIIO::TypeDesc::DOUBLE, doubles);
  write_grey("u.tif", OIIO::TypeDesc::UINT, integers);
  const Texture d = read_texture_file(dir_ / "d.tif", 1 << 20), u = read_texture_file(dir_ / "u.tif", 1 << 20);
  ASSERT_EQ(d.rgb.size(), 18u);
  ASSERT_EQ(u.rgb.size(), 18u);
  const float want_d[6] = {0.25f, 0, 0, 0, 0, 0.75f};
  for (std::size_t k = 0; k < 6; ++k)
    for (std::size_t c = 0; c < 3; ++c) {  // grey spreads to the three channels
      EXPECT_EQ(d.rgb[k * 3 + c], want_d[k]) << "texel " << k;
      EXPECT_EQ(u.rgb[k * 3 + c], static_cast<float>(integers[k] / 4294967295.0)) << "texel " << k;
    }
  // 6 samples of 8 bytes and 18 floats of texels: 120 bytes.
  EXPECT_NO_THROW((void)read_texture_file(dir_ / "u.tif", 120));
  EXPECT_THROW((void)read_texture_file(dir_ / "u.tif", 119), std::runtime_error);
}

TEST_F(MeshTexture, ObjMapKdShowsOnTheRenderedSurface) {
  const LoadedScene s = load(R"({"type": "mesh", "file": "quad.obj"})");
  EXPECT_TRUE(s.warnings.empty());
  ASSERT_TRUE(mesh_of(s).mesh().has_textures());
  expect_quadrants(top_view(R"({"type": "mesh", "file": "quad.obj"})"), {{1, 1, 1}});
  // Kd multiplies the texture.
  write("quad.mtl", "newmtl painted\nKd 0.5 1 0.25\nmap_Kd quad.png\n");
  expect_quadrants(top_view(R"({"type": "mesh", "file": "quad.obj"})"), {{0.5, 1, 0.25}});
}

TEST_F(MeshTexture, GltfDataUriTextureShowsTheSameWayUp) {
  // glTF's v runs down, OBJ's up: the same picture lands the same way up.
  const LoadedScene s = load(R"({"type": "mesh", "file": "quad.gltf"})");
  EXPECT_TRUE(s.warnings.empty());
  ASSERT_EQ(mesh_of(s).mesh().textures.size(), 1u);
  expect_quadrants(top_view(R"({"type": "mesh", "file": "quad.gltf"})"), {{1, 1, 1}});
}

TEST_F(MeshTexture, SubdivisionAndTheTransformKeepTheTexture) {
  // Midpoints take the mean of their edge's coordinates, exact for a
  // picture mapped linearly: the same pixels, subdivided or not.
  expect_quadrants(top_view(R"({"type": "mesh", "file": "quad.obj", "subdivide": 2})"), {{1, 1, 1}});
  // Half a turn about z, back onto the unit square: the picture turns with it,
  // its top-left quadrant now at the bottom right.
  const auto turned = top_view(R"({"type": "mesh", "file": "quad.obj",
                                   "transform": {"rotate": [0, 0, 180], "translate": [1, 1, 0]}})");
  const auto upright = top_view(R"({"type": "mesh", "file": "quad.obj"})");
  for (const auto& [x, y] : {std::pair{0.25, 0.75}, {0.75, 0.75}, {0.2, 0.3}, {0.85, 0.15}})
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(turned(x, y)[c], upright(1 - x, 1 - y)[c], 1e-4) << x << ", " << y;
}

TEST_F(MeshTexture, SeamsAreKeptWhenNormalsAreGenerated) {
  // Two squares side by side sharing an edge in space but not on the
  // texture: the shared corners stay apart (no vn, so normals are generated
  // and corners merged where everything else agrees).
  write("seam.obj",
        "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0\nvt 0.5 1\n"
        "usemtl painted\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\nf 2/5 5/2 6/3\nf 2/5 6/3 3/6\n");
  const LoadedScene s = load(R"({"type": "mesh", "file": "seam.obj"})");
  const TriangleMesh& m = mesh_of(s).mesh();
  ASSERT_TRUE(m.has_textures());
  EXPECT_EQ(m.positions.size(), 8u) << "the edge x = 1 is two pairs of vertices, one per side";
  for (const auto& tri : m.triangles) {
    const bool left = (m.positions[tri[0]][0] + m.positions[tri[1]][0] + m.positions[tri[2]][0]) / 3 < 1;
    for (std::uint32_t v : tri) {
      // Each corner keeps what the file gives it: u = x on the left square, x / 2 on the right one.
      const Vec3& p = m.positions[v];
      EXPECT_NEAR(m.texcoords[v][0], left ? p[0] : 0.5 * p[0], 1e-6) << "at x = " << p[0];
      EXPECT_NEAR(m.texcoords[v][1], p[1], 1e-6);
    }
  }
}

TEST_F(MeshTexture, BakingCarriesTheTextureCoordinates) {
  // A deflector over the square's middle: the bake splits triangles there;
  // a baked vertex's coordinates are those of the point of the file's
  // square it came from (x and y of T_all of it).
  const LoadedScene s = load_scene_text(
      R"({"objects": [{"type": "mesh", "file": "quad.obj"}],
          "deflectors": [{"center": [0.5, 0.5, 0.2], "gravity": [0.05, 0.02, -0.15], "radius": 0.4}]})",
      "scene.json", dir_);
  const std::vector<NamedMesh> baked = bake_scene(s.scene, 1'000'000, nullptr);
  ASSERT_EQ(baked.size(), 1u);
  const TriangleMesh& m = baked[0].mesh;
  ASSERT_GT(m.triangle_count(), 8u);
  ASSERT_EQ(m.texcoords.size(), m.positions.size());
  ASSERT_EQ(m.textures.size(), 1u);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const Vec3 source = s.scene.field.transform(m.positions[v]);
    EXPECT_NEAR(m.texcoords[v][0], source[0], 1e-6) << "vertex " << v;
    EXPECT_NEAR(m.texcoords[v][1], source[1], 1e-6) << "vertex " << v;
  }
}

TEST_F(MeshTexture, BakedObjFilesCarryTheirTextures) {
  // Without deflectors the bake is the mesh itself: written as OBJ with its
  // material library and texture, and read back, it renders the same pixels.
  const LoadedScene s = load_scene_text(R"({"objects": [{"type": "mesh", "file": "quad.obj"}]})", "scene.json", dir_);
  const std::vector<NamedMesh> baked = bake_scene(s.scene, 1'000'000, nullptr);
  ASSERT_TRUE(has_textures(baked));
  const auto files = texture_files_for(dir_ / "out" / "baked.obj", baked);
  ASSERT_EQ(files, (std::vector<fs::path>{dir_ / "out" / "baked.mtl", dir_ / "out" / "baked_texture_0.png"}));
  fs::create_directories(dir_ / "out");
  write_meshes_atomically(baked, dir_ / "out" / "baked.obj", {"test"});
  for (const fs::path& f : files) EXPECT_TRUE(fs::is_regular_file(f)) << f;
  std::ifstream obj(dir_ / "out" / "baked.obj");
  const std::string text((std::istreambuf_iterator<char>(obj)), {});
  EXPECT_NE(text.find("mtllib baked.mtl\n"), std::string::npos);
  EXPECT_NE(text.find("usemtl deflect_texture_0\n"), std::string::npos);
  // The texture comes back texel for texel (8-bit sRGB there and back).
  const Texture original = read_texture_file(dir_ / "quad.png", 1 << 30), copy = read_texture_file(files[1], 1 << 30);
  EXPECT_EQ(copy.rgb, original.rgb);
  const auto from_file = top_view(R"({"type": "mesh", "file": "out/baked.obj"})");
  const auto source = top_view(R"({"type": "mesh", "file": "quad.obj"})");
  for (double x = 0.05; x < 1; x += 0.1)
    for (double y = 0.05; y < 1; y += 0.1)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(from_file(x, y)[c], source(x, y)[c], 1e-5) << x << ", " << y;
  // PLY holds no textures: nothing is written beside it.
  EXPECT_TRUE(texture_files_for(dir_ / "baked.ply", baked).empty());
}

TEST_F(MeshTexture, ABakedObjKeepsEachObjectsOwnMaterial) {
  // A textured object, then a plain one: OBJ materials last across objects,
  // so the plain one's faces need their own (they took the texture's before).
  write("plain.obj", "v 3 0 0\nv 4 0 0\nv 4 1 0\nf 1 2 3\n");
  const LoadedScene s = load_scene_text(
      R"({"objects": [{"type": "mesh", "file": "quad.obj"},
                      {"type": "mesh", "file": "plain.obj", "material": {"color": [0.2, 0.4, 0.6]}}]})",
      "scene.json", dir_);
  write_meshes_atomically(bake_scene(s.scene, 1'000'000, nullptr), dir_ / "both.obj", {});
  const LoadedScene back = load(R"({"type": "mesh", "file": "both.obj"})");
  const TriangleMesh& m = mesh_of(back).mesh();
  int plain = 0, textured = 0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const bool right = m.positions[m.triangles[t][0]][0] > 2.5;
    const std::optional<Vec3> shown = mesh_of(back).color_for(HitDetail{static_cast<std::uint32_t>(t), 0.2, 0.2}, {});
    ASSERT_TRUE(shown.has_value());
    if (right) {
      ++plain;
      EXPECT_FALSE(m.texel_at(t, 0.2, 0.2).has_value());
      for (int c = 0; c < 3; ++c) EXPECT_NEAR((*shown)[c], (Vec3{{0.2, 0.4, 0.6}})[c], 1e-6);
    } else {
      ++textured;
      EXPECT_TRUE(m.texel_at(t, 0.2, 0.2).has_value());
    }
  }
  EXPECT_EQ(plain, 1);
  EXPECT_EQ(textured, 2);
}

TEST_F(MeshTexture, BakedObjFilesKeepMirroredAndFloatTextures) {
  // MTL cannot say "mirror": the image is written doubled, the copy flipped.
  // A float texture with values above 1 goes to EXR. Undeflected, each
  // bake read back renders the source's pixels.
  const std::vector<unsigned char> png = png_bytes(4, 4, quadrant_texel);
  write("mirror.gltf", quad_gltf(base64(png.data(), png.size()), R"({"wrapS": 33648, "wrapT": 33648})", 2.5f));
  Image bright = Image::blank(2, 2);
  for (std::size_t k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c) bright.rgba[k * 4 + c] = 0.5f + static_cast<float>(k + c);  // up to 5.5
  write_exr(bright, dir_ / "bright.exr");
  write("bright.mtl", "newmtl b\nKd 1 1 1\nmap_Kd bright.exr\n");
  write("bright.obj",
        "mtllib bright.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "usemtl b\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n");
  for (const auto& [source, texture] : {std::pair{"mirror.gltf", "mirror_baked_texture_0.png"},
                                        {"bright.obj", "bright_baked_texture_0.exr"}}) {
    SCOPED_TRACE(source);
    const std::string stem = fs::path(source).stem().string();
    const LoadedScene s = load_scene_text(
        fmt::format(R"({{"objects": [{{"type": "mesh", "file": "{}"}}]}})", source), "scene.json", dir_);
    write_meshes_atomically(bake_scene(s.scene, 1'000'000, nullptr), dir_ / (stem + "_baked.obj"), {});
    EXPECT_TRUE(fs::is_regular_file(dir_ / texture));
    const auto from_file = top_view(fmt::format(R"({{"type": "mesh", "file": "{}_baked.obj"}})", stem));
    const auto original = top_view(fmt::format(R"({{"type": "mesh", "file": "{}"}})", source));
    double brightest = 0;
    for (double x = 0.03; x < 1; x += 0.0625)
      for (double y = 0.03; y < 1; y += 0.0625)
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(from_file(x, y)[c], original(x, y)[c], 1e-4) << x << ", " << y;
          brightest = std::max(brightest, double{original(x, y)[c]});
        }
    if (stem == "bright") {
      EXPECT_GT(brightest, 1.5) << "values above 1 survive";
    }
  }
}

TEST_F(MeshTexture, AnUnreadableTextureIsAWarningAndTheMaterialsColourShows) {
  for (const auto& [map, why] : {std::pair{"missing.png", "no such file"}, {"broken.png", "cannot read the image"}}) {
    write("broken.png", "not a picture");
    write("quad.mtl", fmt::format("newmtl painted\nKd 0.5 0.25 1\nmap_Kd {}\n", map));
    const LoadedScene s = load(R"({"type": "mesh", "file": "quad.obj"})");
    ASSERT_EQ(s.warnings.size(), 1u) << map;
    const std::string& w = s.warnings[0];
    EXPECT_NE(w.find("scene.json:1:"), std::string::npos) << w;
    EXPECT_NE(w.find("warning: /objects/0/file: texture '" + std::string(map) + "'"), std::string::npos) << w;
    EXPECT_NE(w.find(why), std::string::npos) << w;
    EXPECT_FALSE(mesh_of(s).mesh().has_textures());
    const std::optional<Vec3> shown = mesh_of(s).color_for(HitDetail{0, 0.2, 0.2}, {});
    ASSERT_TRUE(shown.has_value());
    EXPECT_EQ(*shown, (Vec3{{0.5, 0.25, 1}}));
  }
}

TEST_F(MeshTexture, TexturesAreFoundAsFilesNameThemAndReadOnce) {
  // Two materials on one picture: one texture. One missing picture shared: one warning.
  const auto two_materials = [&](const std::string& map) {
    write("two.mtl", fmt::format("newmtl a\nKd 1 1 1\nmap_Kd {0}\nnewmtl b\nKd 1 1 1\nmap_Kd {0}\n", map));
    write("two.obj", "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                     "usemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1/1 3/3 4/4\n");
    return load(R"({"type": "mesh", "file": "two.obj"})");
  };
  const LoadedScene shared = two_materials("quad.png");
  EXPECT_EQ(mesh_of(shared).mesh().textures.size(), 1u);
  EXPECT_TRUE(shared.warnings.empty());
  EXPECT_EQ(two_materials("gone.png").warnings.size(), 1u);
  // URI escapes, another machine's absolute path, and another case of letters find quad.png.
  for (const char* name : {"qu%61d.png", "C:\\textures\\quad.png", "QUAD.PNG"}) {
    const LoadedScene s = two_materials(name);
    EXPECT_EQ(mesh_of(s).mesh().textures.size(), 1u) << name;
    EXPECT_TRUE(s.warnings.empty()) << name;
  }
  // A folder is said to be one.
  fs::create_directories(dir_ / "folder.png");
  const LoadedScene folder = two_materials("folder.png");
  ASSERT_EQ(folder.warnings.size(), 1u);
  EXPECT_NE(folder.warnings[0].find("folder.png' is a folder, not an image"), std::string::npos) << folder.warnings[0];
}

TEST_F(MeshTexture, TexturesAreWhatATightMemoryLimitLeavesOff) {
  // The 4 x 4 texture: 192 bytes of texels (and 48 to decode). A limit the mesh
  // fits but not with its texture keeps the mesh, untextured, with a warning.
  LoadOptions options;
  options.max_memory = 800;  // the mesh alone needs 600 bytes, with its texture 960
  const LoadedScene s = load_scene_text(R"({"film": {"width": 1, "height": 1}, "objects": [{"type": "mesh", "file": "quad.obj"}]})",
                                        "scene.json", dir_, options);
  EXPECT_FALSE(mesh_of(s).mesh().has_textures());
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("the textures of mesh file"), std::string::npos) << s.warnings[0];
  EXPECT_NE(s.warnings[0].find("--max-memory"), std::string::npos) << s.warnings[0];
}

TEST_F(MeshTexture, TheScenesColourWinsOverTheTexture) {
  const LoadedScene s = load(R"({"type": "mesh", "file": "quad.obj", "material": {"color": [0, 1, 0]}})");
  EXPECT_FALSE(mesh_of(s).mesh().has_textures());
  EXPECT_TRUE(mesh_of(s).mesh().textures.empty());
  EXPECT_FALSE(mesh_of(s).color_for(HitDetail{0, 0.2, 0.2}, {}).has_value());
}

}  // namespace
}  // namespace deflect::testing_mesh
