// A mesh file's material colours: each material colours its own triangles
// (through normal generation, subdivision and baking), the scene's material
// colour wins over all of them, the renderer shows them, and baked files
// carry them per vertex.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <map>
#include <sstream>

#include "mesh/bake_scene.h"
#include "mesh/mesh_import.h"
#include "mesh/mesh_writer.h"
#include "mesh_loader_fixture.h"
#include "render/renderer.h"

namespace deflect::testing_mesh {
namespace {

const Vec3 kRed{{0.9, 0.1, 0.1}}, kBlue{{0.1, 0.2, 0.9}}, kGreen{{0.2, 0.7, 0.3}};

// Two unit squares side by side in z = 0: x in [0, 1] painted red, x in
// [1, 2] blue (sharing the edge x = 1), and a green strip y in [1, 1.5]
// along both (sharing their top edges).
constexpr const char* kPaintMtl =
    "newmtl red\nKd 0.9 0.1 0.1\nnewmtl blue\nKd 0.1 0.2 0.9\nnewmtl green\nKd 0.2 0.7 0.3\n";
constexpr const char* kPaintObj =
    "mtllib paint.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 0 1.5 0\nv 2 1.5 0\n"
    "usemtl green\nf 4 3 8\nf 4 8 7\nf 3 6 8\n"
    "usemtl red\nf 1 2 3\nf 1 3 4\n"
    "usemtl blue\nf 2 5 6\nf 2 6 3\n";

// Two triangles as two glTF primitives: the first with a red material, the
// second with none (assimp gives it a made-up default, which is no colour).
constexpr float kTwoTriangles[6][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}};
constexpr const char* kTwoGltf = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0}],
  "materials": [{"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.1, 0.1, 1]}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}, {"attributes": {"POSITION": 1}}]}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3", "min": [1, 0, 0], "max": [2, 1, 0]}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36}],
  "buffers": [{"byteLength": 72, "uri": "two.bin"}]})";

// What the file says a point of the squares or the strip shows.
Vec3 expected_color(const Vec3& p) { return p[1] > 1 ? kGreen : p[0] < 1 ? kRed : kBlue; }
Vec3 centroid(const TriangleMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  return (m.positions[tri[0]] + m.positions[tri[1]] + m.positions[tri[2]]) / 3.0;
}

class MeshColor : public MeshLoader {
 protected:
  void SetUp() override {
    MeshLoader::SetUp();
    write("paint.mtl", kPaintMtl);
    write("paint.obj", kPaintObj);
  }
  // Every triangle's colour, through the shape as shading asks for it, against its place.
  static void expect_colors_by_place(const MeshShape& shape) {
    const TriangleMesh& m = shape.mesh();
    std::map<std::array<double, 3>, int> seen;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const Vec3 want = expected_color(centroid(m, t));
      const std::optional<Vec3> got = shape.color_for(HitDetail{static_cast<std::uint32_t>(t), 0.3, 0.3}, {});
      ASSERT_TRUE(got.has_value()) << "triangle " << t;
      for (int i = 0; i < 3; ++i) ASSERT_NEAR((*got)[i], want[i], 1e-6) << "triangle " << t;
      ++seen[want.v];
    }
    EXPECT_EQ(seen.size(), 3u) << "red, blue and green triangles";
  }
};

TEST_F(MeshColor, EachMaterialColoursItsOwnTriangles) {
  const LoadedScene s = load(R"({"type": "mesh", "file": "paint.obj"})");
  const MeshShape& shape = mesh_of(s);
  ASSERT_EQ(shape.mesh().triangle_count(), 7u);
  expect_colors_by_place(shape);
  EXPECT_EQ(s.scene.objects[0].material.color, Material{}.color);
  // A hit without a triangle (none recorded) takes the closest one's colour.
  const std::optional<Vec3> near_blue = shape.color_for(HitDetail{}, Vec3{{1.8, 0.5, 0.01}});
  ASSERT_TRUE(near_blue.has_value());
  EXPECT_NEAR((*near_blue)[2], 0.9, 1e-6);
}

TEST_F(MeshColor, ColoursSurviveNormalsSubdivisionAndTheTransform) {
  // OBJ without normals: generated, and vertices at one position with one
  // normal are merged, but never across the red / blue edge at x = 1.
  const LoadedScene s = load(R"({"type": "mesh", "file": "paint.obj", "subdivide": 2,
                                 "transform": {"translate": [0, 0, 0]}})");
  ASSERT_EQ(mesh_of(s).mesh().triangle_count(), 7u * 16u);
  expect_colors_by_place(mesh_of(s));
}

TEST_F(MeshColor, TheScenesMaterialColourWinsEverywhere) {
  const LoadedScene s = load(R"({"type": "mesh", "file": "paint.obj", "material": {"color": [0, 1, 0]}})");
  const MeshShape& shape = mesh_of(s);
  EXPECT_FALSE(shape.mesh().has_colors());
  for (std::uint32_t t = 0; t < shape.mesh().triangle_count(); ++t)
    EXPECT_FALSE(shape.color_for(HitDetail{t, 0.3, 0.3}, {}).has_value());
  EXPECT_EQ(s.scene.objects[0].material.color, (Vec3{{0, 1, 0}}));
  // Other material keys leave the file's colours alone.
  EXPECT_TRUE(mesh_of(load(R"({"type": "mesh", "file": "paint.obj", "material": {"specular": 0.5}})")).mesh().has_colors());
}

// The painted squares and strip (x in [0, 2], y in [0, 1.5]) from above.
std::function<Vec3(double, double)> top_view(const std::string& object, const fs::path& dir) {
  return testing_mesh::top_view(object, dir, 0, -0.25, 2);
}

TEST_F(MeshColor, TheRendererShowsEachTrianglesColour) {
  const Material m;  // the mesh's material: the defaults
  const double light = m.ambient + m.diffuse;
  const auto painted = top_view(R"({"type": "mesh", "file": "paint.obj"})", dir_);
  for (const auto& [x, y] : {std::pair{0.3, 0.5}, {0.7, 0.2}, {1.3, 0.5}, {1.8, 0.8}, {0.5, 1.25}, {1.5, 1.4}}) {
    const Vec3 got = painted(x, y), want = expected_color({{x, y, 0}});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c] * light, 1e-4) << "at x = " << x << ", y = " << y;
  }
  // A primitive without a material shows the object's colour.
  write("two.bin", std::string(reinterpret_cast<const char*>(kTwoTriangles), sizeof kTwoTriangles));
  write("two.gltf", kTwoGltf);
  const auto two = top_view(R"({"type": "mesh", "file": "two.gltf"})", dir_);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(two(0.8, 0.3)[c], kRed[c] * light, 1e-4);
    EXPECT_NEAR(two(1.8, 0.3)[c], m.color[c] * light, 1e-4);
  }
  // The scene's colour, on both.
  const auto green = top_view(R"({"type": "mesh", "file": "two.gltf", "material": {"color": [0, 1, 0]}})", dir_);
  EXPECT_NEAR(green(0.8, 0.3)[1], light, 1e-4);
  EXPECT_NEAR(green(1.8, 0.3)[1], light, 1e-4);
  EXPECT_NEAR(green(0.8, 0.3)[0], 0, 1e-4);
}

TEST_F(MeshColor, BakingKeepsEachTrianglesColour) {
  // A deflector across the red / blue / green corner: the bake splits
  // triangles of all three colours there; every baked triangle keeps the
  // colour of the file's triangle it came from, found through T_all (baked
  // points map back onto it).
  LoadedScene s = load_scene_text(
      R"({"objects": [{"type": "mesh", "file": "paint.obj"}],
          "deflectors": [{"center": [1, 0.9, 0.3], "gravity": [0, 0, -0.25], "radius": 0.5}]})",
      "scene.json", dir_);
  const std::vector<NamedMesh> baked = bake_scene(s.scene, 1'000'000, nullptr);
  ASSERT_EQ(baked.size(), 1u);
  const TriangleMesh& m = baked[0].mesh;
  ASSERT_GT(m.triangle_count(), 7u * 4u);
  ASSERT_TRUE(m.has_colors());
  ASSERT_EQ(m.colors.size(), m.positions.size());
  std::map<std::array<double, 3>, int> seen;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const auto& tri = m.triangles[t];
    for (int k = 1; k < 3; ++k) ASSERT_EQ(m.colors[tri[k]], m.colors[tri[0]]) << "one material a triangle";
    const Vec3 want = expected_color(s.scene.field.transform(centroid(m, t)));
    const std::optional<Vec3> got = m.color_at(t, 0.2, 0.3);
    ASSERT_TRUE(got.has_value()) << "baked triangle " << t;
    for (int i = 0; i < 3; ++i) ASSERT_NEAR((*got)[i], want[i], 1e-6) << "baked triangle " << t;
    ++seen[want.v];
  }
  EXPECT_EQ(seen.size(), 3u);
}

TEST_F(MeshColor, BakedFilesCarryTheColoursPerVertex) {
  // The glTF pair: a red triangle, and one without a material, which takes the object's colour.
  write("two.bin", std::string(reinterpret_cast<const char*>(kTwoTriangles), sizeof kTwoTriangles));
  write("two.gltf", kTwoGltf);
  const LoadedScene s = load(R"({"type": "mesh", "file": "two.gltf"})");
  const NamedMesh named{"two", mesh_of(s).mesh(), {{0.5, 0.25, 1.0}}};
  const TriangleMesh& m = named.mesh;
  ASSERT_EQ(m.triangle_count(), 2u);
  // What vertex v should carry: the colour of the triangle that uses it (each vertex has one).
  const auto want = [&](std::size_t v) {
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
      for (std::uint32_t corner : m.triangles[t])
        if (corner == v) return centroid(m, t)[0] < 1 ? kRed : named.color;
    ADD_FAILURE() << "vertex " << v << " is in no triangle";
    return Vec3{};
  };

  // PLY: float x y z nx ny nz, then uchar red green blue per vertex.
  write_meshes_atomically({named}, dir_ / "out.ply", {});
  std::ifstream ply(dir_ / "out.ply", std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(ply), {}};
  const std::size_t body = bytes.find("end_header\n");
  ASSERT_NE(body, std::string::npos);
  EXPECT_NE(bytes.substr(0, body).find("property float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"),
            std::string::npos);
  const std::size_t n = m.positions.size();
  ASSERT_EQ(n, 6u);
  ASSERT_GE(bytes.size(), body + 11 + n * 27);
  for (std::size_t v = 0; v < n; ++v) {
    const auto* rgb = reinterpret_cast<const unsigned char*>(bytes.data() + body + 11 + v * 27 + 24);
    const Vec3 w = want(v);
    // The nearest 8-bit value (the file's colours are floats: 0.9 is a hair below it).
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgb[c], 255 * w[c], 0.5 + 1e-4) << "vertex " << v;
  }

  // OBJ: "v x y z r g b", colours as the file gave them.
  write_meshes_atomically({named}, dir_ / "out.obj", {});
  std::ifstream obj(dir_ / "out.obj");
  std::size_t v = 0;
  for (std::string line; std::getline(obj, line);) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream in(line.substr(2));
    double x, y, z, r, g, b;
    ASSERT_TRUE(in >> x >> y >> z >> r >> g >> b) << line;
    const Vec3 w = want(v++);
    EXPECT_NEAR(r, w[0], 1e-6);
    EXPECT_NEAR(g, w[1], 1e-6);
    EXPECT_NEAR(b, w[2], 1e-6);
  }
  EXPECT_EQ(v, n);
}

// Meshes whose colour is only the scene's material.color are baked with it
// (a bake of several coloured meshes came out all grey), the others with the
// default material's; a scene of default colours alone writes none.
TEST_F(MeshColor, BakedFilesCarryTheScenesMaterialColours) {
  write("sq.obj", kSquareObj);
  const LoadedScene s = load_scene_text(R"({"objects": [{"type": "mesh", "file": "sq.obj", "material": {"color": [1, 0, 0]}},
      {"type": "mesh", "file": "sq.obj", "transform": {"translate": [3, 0, 0]}}]})",
                                        "scene.json", dir_);
  write_meshes_atomically(bake_scene(s.scene, 1'000'000, nullptr), dir_ / "both.ply", {});
  const TriangleMesh back = import_mesh(dir_ / "both.ply");
  ASSERT_TRUE(back.has_colors());
  for (std::size_t v = 0; v < back.positions.size(); ++v) {
    const Vec3 want = back.positions[v][0] < 2 ? Vec3{{1, 0, 0}} : Material{}.color;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.colors[v][c], want[c], 0.5 / 255 + 1e-6) << "vertex " << v;
  }
  const LoadedScene plain = load_scene_text(R"({"objects": [{"type": "mesh", "file": "sq.obj"}]})", "scene.json", dir_);
  write_meshes_atomically(bake_scene(plain.scene, 1'000'000, nullptr), dir_ / "plain.ply", {});
  EXPECT_FALSE(import_mesh(dir_ / "plain.ply").has_colors());
}

// The colour the shape gives the surface point above (x, y) in z = 0, seen
// from above: the hit's triangle and barycentrics, as shading gets them.
std::optional<Vec3> color_seen_at(const MeshShape& shape, double x, double y) {
  const std::optional<ShapeHit> hit = shape.intersect_hit(Ray{{{x, y, 1}}, {{0, 0, -1}}}, {0.0, 2.0});
  if (!hit) {
    ADD_FAILURE() << "nothing at " << x << ", " << y;
    return std::nullopt;
  }
  return shape.color_for(hit->detail, {{x, y, 0}});
}

// Linear interpolation of corner colours over the triangle (a, b, c) of the plane z = 0, at (x, y).
Vec3 interpolate(const std::array<Vec2, 3>& p, const std::array<Vec3, 3>& c, double x, double y) {
  const double det = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
  const double wb = ((x - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (y - p[0][1])) / det;
  const double wc = ((p[1][0] - p[0][0]) * (y - p[0][1]) - (x - p[0][0]) * (p[1][1] - p[0][1])) / det;
  return c[0] * (1 - wb - wc) + c[1] * wb + c[2] * wc;
}

void expect_near(const std::optional<Vec3>& got, const Vec3& want, double tolerance, const std::string& where) {
  ASSERT_TRUE(got.has_value()) << where;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR((*got)[k], want[k], tolerance) << where << ", channel " << k;
}

TEST_F(MeshColor, VertexColoursAreReadAndInterpolated) {
  // PLY: a unit square of two triangles, a colour at each corner (bytes: 0..255 is 0..1).
  write("quad.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 2\n"
        "property list uchar int vertex_indices\nend_header\n"
        "0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 255 255 51\n3 0 1 2\n3 0 2 3\n");
  const LoadedScene ply = load(R"({"type": "mesh", "file": "quad.ply"})");
  const std::array<Vec2, 4> corner{{{{0, 0}}, {{1, 0}}, {{1, 1}}, {{0, 1}}}};
  const std::array<Vec3, 4> color{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}, {{1, 1, 0.2}}}};
  for (const auto& [x, y] : {std::pair{0.7, 0.2}, {0.9, 0.6}, {0.2, 0.7}, {0.4, 0.5}, {0.05, 0.01}}) {
    const bool lower = y < x;  // triangle 0 1 2 below the diagonal, 0 2 3 above it
    const Vec3 want = lower ? interpolate({corner[0], corner[1], corner[2]}, {color[0], color[1], color[2]}, x, y)
                            : interpolate({corner[0], corner[2], corner[3]}, {color[0], color[2], color[3]}, x, y);
    expect_near(color_seen_at(mesh_of(ply), x, y), want, 1e-5, "PLY at " + std::to_string(x) + ", " + std::to_string(y));
  }

  // OBJ's "v x y z r g b".
  write("tri.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n");
  const LoadedScene obj = load(R"({"type": "mesh", "file": "tri.obj"})");
  expect_near(color_seen_at(mesh_of(obj), 0.25, 0.5), interpolate({corner[0], corner[1], corner[3]},
                                                                   {{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 0.5}}}}, 0.25, 0.5),
              1e-6, "OBJ");

  // glTF: COLOR_0 times the material's base colour.
  const float data[6][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}, {0.5f, 0.5f, 0.5f}, {0, 1, 0}};
  write("col.bin", std::string(reinterpret_cast<const char*>(data), sizeof data));
  write("col.gltf", R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "materials": [{"name": "tint", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 1, 0.8, 1]}}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "material": 0}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36}],
    "buffers": [{"byteLength": 72, "uri": "col.bin"}]})");
  const LoadedScene gltf = load(R"({"type": "mesh", "file": "col.gltf"})");
  const Vec3 tint{{0.5, 1, 0.8}};
  const std::array<Vec3, 3> tinted{hadamard(Vec3{{1, 1, 1}}, tint), hadamard(Vec3{{0.5, 0.5, 0.5}}, tint),
                                   hadamard(Vec3{{0, 1, 0}}, tint)};
  expect_near(color_seen_at(mesh_of(gltf), 0.3, 0.3), interpolate({corner[0], corner[1], corner[3]}, tinted, 0.3, 0.3),
              1e-6, "glTF");

  // OFF: colours written as integers are 0..255, as floats 0..1 (Geomview's rule).
  write("bytes.off", "COFF\n3 1 0\n0 0 0 51 128 230 255\n1 0 0 51 128 230 255\n0 1 0 51 128 230 255\n3 0 1 2\n");
  const LoadedScene off_bytes = load(R"({"type": "mesh", "file": "bytes.off"})");
  expect_near(color_seen_at(mesh_of(off_bytes), 0.25, 0.25), Vec3{{0.2, 128 / 255.0, 230 / 255.0}}, 1e-6, "OFF bytes");
  write("floats.off", "COFF\n3 1 0\n0 0 0 0.2 0.5 0.9 1\n1 0 0 0.2 0.5 0.9 1\n0 1 0 0.2 0.5 0.9 1\n3 0 1 2\n");
  const LoadedScene off_floats = load(R"({"type": "mesh", "file": "floats.off"})");
  expect_near(color_seen_at(mesh_of(off_floats), 0.25, 0.25), Vec3{{0.2, 0.5, 0.9}}, 1e-6, "OFF floats");
}

// An OBJ material gives a colour only if its library defines it with a Kd:
// assimp gave a missing library's, a missing material's and a Kd-less one's
// a 0.6 grey that no file asked for. A missing library is warned about.
TEST_F(MeshColor, ObjMaterialsWithoutAKdGiveNoColour) {
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  write("gone.obj", "mtllib gone.mtl\nusemtl m\n" + triangle);
  write("nokd.mtl", "newmtl m\nNs 10\nnewmtl other\nKd 0.1 0.2 0.3\n");
  write("nokd.obj", "mtllib nokd.mtl\nusemtl m\n" + triangle);
  write("unnamed.obj", "mtllib nokd.mtl\nusemtl absent\n" + triangle);
  write("kd.obj", "mtllib nokd.mtl\nusemtl other\n" + triangle);
  for (const char* file : {"gone.obj", "nokd.obj", "unnamed.obj"}) {
    SCOPED_TRACE(file);
    const LoadedScene s = load(std::string(R"({"type": "mesh", "file": ")") + file + "\"}");
    EXPECT_FALSE(mesh_of(s).mesh().has_colors()) << "the object's colour shows";
    EXPECT_EQ(s.warnings.size(), std::string(file) == "gone.obj" ? 1u : 0u);
    if (!s.warnings.empty()) {
      EXPECT_NE(s.warnings[0].find("the material library 'gone.mtl' of mesh file"), std::string::npos) << s.warnings[0];
    }
  }
  const LoadedScene kd = load(R"({"type": "mesh", "file": "kd.obj"})");
  expect_near(color_seen_at(mesh_of(kd), 0.25, 0.25), Vec3{{0.1, 0.2, 0.3}}, 1e-6, "Kd");
}

TEST_F(MeshColor, BakedFilesReadBackWithTheirColours) {
  // Bake the painted squares through a deflector, write PLY and OBJ, read
  // them back: the colours at points of the baked surface are the same.
  LoadedScene s = load_scene_text(
      R"({"objects": [{"type": "mesh", "file": "paint.obj"}],
          "deflectors": [{"center": [1, 0.9, 0.3], "gravity": [0, 0, -0.25], "radius": 0.5}]})",
      "scene.json", dir_);
  std::vector<NamedMesh> baked = bake_scene(s.scene, 1'000'000, nullptr);
  ASSERT_EQ(baked.size(), 1u);
  const MeshShape original(baked[0].mesh);
  for (const char* name : {"baked.ply", "baked.obj"}) {
    write_meshes_atomically(baked, dir_ / name, {});
    const LoadedScene back = load(std::string(R"({"type": "mesh", "file": ")") + name + "\"}");
    const double tolerance = std::string(name).ends_with(".ply") ? 0.5 / 255 + 1e-6 : 1e-5;  // 8 bits / %.6g
    for (double x = 0.05; x < 2; x += 0.1)
      for (double y = 0.05; y < 1.5; y += 0.1) {
        // Away from the bump, where both are flat at z = 0.
        if (std::hypot(x - 1, y - 0.9) < 0.6) continue;
        const std::optional<Vec3> want = color_seen_at(original, x, y);
        ASSERT_TRUE(want.has_value());
        expect_near(color_seen_at(mesh_of(back), x, y), *want, tolerance,
                    std::string(name) + " at " + std::to_string(x) + ", " + std::to_string(y));
      }
  }
}

TEST_F(MeshColor, FilesMixingColouredAndPlainMeshesWriteAColourForEveryVertex) {
  // Two objects in one baked file, one with colours and one without (its
  // object's colour is the scene's): read back, each shows its own.
  LoadedScene s = load_scene_text(
      R"({"objects": [{"type": "mesh", "file": "paint.obj", "material": {"color": [0.1, 0.9, 0.9]}},
                      {"type": "mesh", "file": "paint.obj", "transform": {"translate": [0, 3, 0]}}]})",
      "scene.json", dir_);
  const std::vector<NamedMesh> baked = bake_scene(s.scene, 1'000'000, nullptr);
  ASSERT_EQ(baked.size(), 2u);
  EXPECT_FALSE(baked[0].mesh.has_colors());
  EXPECT_TRUE(baked[1].mesh.has_colors());
  for (const char* name : {"two.obj", "two.ply"}) {
    write_meshes_atomically(baked, dir_ / name, {});
    const LoadedScene back = load(std::string(R"({"type": "mesh", "file": ")") + name + "\"}");
    const double tolerance = std::string(name).ends_with(".ply") ? 0.5 / 255 + 1e-6 : 1e-5;
    for (const auto& [x, y] : {std::pair{0.3, 0.5}, {1.5, 0.5}, {1.0, 1.3}}) {
      expect_near(color_seen_at(mesh_of(back), x, y), Vec3{{0.1, 0.9, 0.9}}, tolerance, std::string(name) + " plain");
      expect_near(color_seen_at(mesh_of(back), x, y + 3), expected_color({{x, y, 0}}), tolerance,
                  std::string(name) + " painted");
    }
  }
}

TEST_F(MeshColor, UntrustworthyVertexColoursAreIgnored) {
  // OBJ with colours on some "v" lines only: assimp would give them to the
  // wrong vertices and paint the rest black.
  write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0 0 1 0\nf 1 2 3\nf 2 4 3\n");
  EXPECT_FALSE(mesh_of(load(R"({"type": "mesh", "file": "mixed.obj"})")).mesh().has_colors());
  // Binary STL: assimp reads facet attribute words with bit 15 set as colours
  // ("use the object's colour" comes out black). STL gives no colours.
  std::string stl(80, ' ');
  const auto u32 = [&](std::uint32_t v) { stl.append(reinterpret_cast<const char*>(&v), 4); };
  const auto f32 = [&](float v) { stl.append(reinterpret_cast<const char*>(&v), 4); };
  u32(2);
  for (const std::uint16_t attribute : {std::uint16_t{0x8000}, std::uint16_t{0x801f}}) {
    for (float v : {0.f, 0.f, 1.f}) f32(v);
    const float y = attribute == 0x8000 ? 0.f : 2.f;
    for (float v : {0.f, y, 0.f, 1.f, y, 0.f, 0.f, y + 1, 0.f}) f32(v);
    stl.append(reinterpret_cast<const char*>(&attribute), 2);
  }
  write("attributes.stl", stl);
  const LoadedScene s = load(R"({"type": "mesh", "file": "attributes.stl"})");
  EXPECT_EQ(mesh_of(s).mesh().triangle_count(), 2u);
  EXPECT_FALSE(mesh_of(s).mesh().has_colors());
}

TEST_F(MeshColor, UnnamedGltfMaterialsAreTheFilesOwn) {
  // glTF materials need no name; assimp's made-up one is "DefaultMaterial".
  std::string unnamed = kTwoGltf;
  const std::string name = R"("name": "red", )";
  unnamed.erase(unnamed.find(name), name.size());
  write("two.bin", std::string(reinterpret_cast<const char*>(kTwoTriangles), sizeof kTwoTriangles));
  write("unnamed.gltf", unnamed);
  const LoadedScene s = load(R"({"type": "mesh", "file": "unnamed.gltf"})");
  const MeshShape& shape = mesh_of(s);
  expect_near(color_seen_at(shape, 0.8, 0.3), kRed, 1e-6, "the unnamed material");
  EXPECT_FALSE(color_seen_at(shape, 1.8, 0.3).has_value()) << "the primitive without one";
}

// KHR_materials_pbrSpecularGlossiness gives its colour as diffuseFactor;
// assimp adds the default white base colour beside it, which was shown.
TEST_F(MeshColor, GltfSpecularGlossinessMaterialsShowTheirDiffuseFactor) {
  std::string gloss = kTwoGltf;
  const std::string metal = R"("pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.1, 0.1, 1]})";
  gloss.replace(gloss.find(metal), metal.size(),
                R"("extensions": {"KHR_materials_pbrSpecularGlossiness": {"diffuseFactor": [0.2, 0.4, 0.6, 1]}})");
  gloss.insert(1, R"("extensionsUsed": ["KHR_materials_pbrSpecularGlossiness"], )");
  write("two.bin", std::string(reinterpret_cast<const char*>(kTwoTriangles), sizeof kTwoTriangles));
  write("gloss.gltf", gloss);
  const LoadedScene s = load(R"({"type": "mesh", "file": "gloss.gltf"})");
  expect_near(color_seen_at(mesh_of(s), 0.8, 0.3), Vec3{{0.2, 0.4, 0.6}}, 1e-6, "the diffuse factor");
}

TEST_F(MeshColor, NonFiniteVertexColoursAreRefused) {
  write("nan.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "property float red\nproperty float green\nproperty float blue\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n0 0 0 nan 0 0\n1 0 0 0 1 0\n0 1 0 0 0 1\n3 0 1 2\n");
  write("nan.obj", "v 0 0 0 nan 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n");
  for (const char* file : {"nan.ply", "nan.obj"}) {
    const std::string e = error_of(std::string(R"({"type": "mesh", "file": ")") + file + "\"}");
    EXPECT_NE(e.find("has a vertex colour that is not a finite number"), std::string::npos) << file << ": " << e;
    EXPECT_NE(e.find(file), std::string::npos) << e;
  }
}

TEST_F(MeshColor, VertexColouredFilesShareTheirVerticesAsOthersDo) {
  // A 3 x 3 grid of quads with one normal and a colour per grid point: 16
  // vertices, whatever copies of them the reader makes per face (assimp's
  // own join, skipped for such files, would also merge the colours).
  std::string plain = "vn 0 0 1\n", painted = "vn 0 0 1\n", faces;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      plain += fmt::format("v {} {} 0\n", i, j);
      painted += fmt::format("v {} {} 0 {} {} 0.5\n", i, j, i / 3.0, j / 3.0);
    }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const int a = 1 + i + 4 * j;
      faces += fmt::format("f {0}//1 {1}//1 {2}//1\nf {0}//1 {2}//1 {3}//1\n", a, a + 1, a + 5, a + 4);
    }
  write("plain.obj", plain + faces);
  write("painted.obj", painted + faces);
  const LoadedScene p = load(R"({"type": "mesh", "file": "plain.obj"})");
  const LoadedScene c = load(R"({"type": "mesh", "file": "painted.obj"})");
  EXPECT_EQ(mesh_of(p).mesh().positions.size(), 16u);
  EXPECT_EQ(mesh_of(c).mesh().positions.size(), 16u);
  ASSERT_TRUE(mesh_of(c).mesh().has_colors());
  expect_near(color_seen_at(mesh_of(c), 1.5, 2.25), Vec3{{0.5, 0.75, 0.5}}, 1e-6, "grid");
}

TEST_F(MeshColor, MeshesWithoutColoursWriteNone) {
  write("plain.obj", kSquareObj);
  const LoadedScene s = load(R"({"type": "mesh", "file": "plain.obj"})");
  EXPECT_FALSE(mesh_of(s).mesh().has_colors());
  write_meshes_atomically({NamedMesh{"plain", mesh_of(s).mesh()}}, dir_ / "out.ply", {});
  std::ifstream ply(dir_ / "out.ply", std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(ply), {}};
  EXPECT_EQ(bytes.find("uchar red"), std::string::npos);
  write_meshes_atomically({NamedMesh{"plain", mesh_of(s).mesh()}}, dir_ / "out.obj", {});
  std::ifstream obj(dir_ / "out.obj");
  for (std::string line; std::getline(obj, line);)
    if (line.rfind("v ", 0) == 0) {
      EXPECT_EQ(std::count(line.begin(), line.end(), ' '), 3) << line;
    }
}

}  // namespace
}  // namespace deflect::testing_mesh
