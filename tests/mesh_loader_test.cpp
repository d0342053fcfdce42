// Loading meshes from scene files: known triangles from an OBJ written here,
// every supported format, the transform against hand-computed vertices, file
// colours, relative paths, and refusal of broken and empty files by name
// (what the loader checks in a file before assimp reads it:
// mesh_file_checks_test.cpp).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "mesh_loader_fixture.h"

namespace deflect {
namespace {

using namespace testing_mesh;

TEST_F(MeshLoader, ObjTrianglesArriveAsWritten) {
  write("square.obj", kSquareObj);
  const LoadedScene s = load(R"({"type": "mesh", "file": "square.obj"})");
  const TriangleMesh& m = mesh_of(s).mesh();
  ASSERT_EQ(m.triangle_count(), 3u);
  // Every written triangle is there, corners in order up to rotation.
  const std::vector<std::array<Vec3, 3>> expected = {
      {{{{0, 0, 0}}, {{1, 0, 0}}, {{1, 1, 0}}}}, {{{{0, 0, 0}}, {{1, 1, 0}}, {{0, 1, 0}}}},
      {{{{0, 0, 2}}, {{1, 0, 2}}, {{0, 1, 2}}}}};
  for (const auto& e : expected) {
    bool found = false;
    for (const auto& t : m.triangles)
      for (int r = 0; r < 3 && !found; ++r)
        found = m.positions[t[r]] == e[0] && m.positions[t[(r + 1) % 3]] == e[1] && m.positions[t[(r + 2) % 3]] == e[2];
    EXPECT_TRUE(found) << "triangle starting at " << e[0][0] << "," << e[0][1] << "," << e[0][2];
  }
  const Bounds b = mesh_of(s).bounds();
  EXPECT_NEAR(b.lo[2], 0, 1e-5);
  EXPECT_NEAR(b.hi[2], 2, 1e-5);
  // No normals in the file: generated. The flat square is lit as flat.
  EXPECT_NEAR(std::abs(mesh_of(s).normal_at({{{0.3, 0.6, 1}}, {{0, 0, -1}}}, 1.0)[2]), 1.0, 1e-9);
}

// A tetrahedron written in each plain format by hand: 4 triangles each.
TEST_F(MeshLoader, ReadsObjPlyStlOffWrittenHere) {
  const std::string v[4] = {"0 0 0", "1 0 0", "0 1 0", "0 0 1"};
  write("t.obj", "v " + v[0] + "\nv " + v[1] + "\nv " + v[2] + "\nv " + v[3] + "\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n");
  write("t.off", "OFF\n4 4 0\n" + v[0] + "\n" + v[1] + "\n" + v[2] + "\n" + v[3] +
                     "\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  write("t.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 4\nproperty list uchar int vertex_indices\nend_header\n" +
                     v[0] + "\n" + v[1] + "\n" + v[2] + "\n" + v[3] + "\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  std::string stl = "solid t\n";
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (const auto& f : faces) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (int k : f) stl += "vertex " + v[k] + "\n";
    stl += "endloop\nendfacet\n";
  }
  write("t.stl", stl + "endsolid t\n");
  for (const char* name : {"t.obj", "t.off", "t.ply", "t.stl"}) {
    SCOPED_TRACE(name);
    const LoadedScene s = load(std::string(R"({"type": "mesh", "file": ")") + name + "\"}");
    EXPECT_EQ(mesh_of(s).mesh().triangle_count(), 4u);
    EXPECT_TRUE(mesh_of(s).inside({{0.1, 0.1, 0.1}}));
    EXPECT_FALSE(mesh_of(s).inside({{0.6, 0.6, 0.6}}));
  }
}

TEST_F(MeshLoader, ReadsShippedGltfGlbColladaModels) {
  const std::pair<const char*, std::size_t> models[] = {
      {"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", 12},
      {"glTF2/BoxTextured-glTF/BoxTextured.gltf", 12},
      {"Collada/teapots.DAE", 2976},
      {"PLY/cube_binary.ply", 12},
      {"OFF/Cube.off", 12},
      {"STL/sphereWithHole.stl", 285},
  };
  for (const auto& [file, triangles] : models) {
    SCOPED_TRACE(file);
    if (!fs::exists(kModels / file)) GTEST_SKIP() << "assimp-testmodels is not installed";
    const LoadedScene s = load(R"({"type": "mesh", "file": ")" + (kModels / file).string() + "\"}");
    EXPECT_EQ(mesh_of(s).mesh().triangle_count(), triangles);
  }
}

TEST_F(MeshLoader, AnyFiniteAngleIsARotation) {
  write("square.obj", kSquareObj);
  const auto positions = [&](const std::string& rotate) {
    return mesh_of(load(R"({"type": "mesh", "file": "square.obj", "transform": {"rotate": )" + rotate + "}}"))
        .mesh()
        .positions;
  };
  // Whole turns add nothing; 1e308 degrees (which overflowed to a NaN matrix) is fmod(1e308, 360) degrees.
  const auto expect_same = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[k][i], b[k][i], 1e-12);
  };
  expect_same(positions("[810, -700, 1440]"), positions("[90, 20, 0]"));
  expect_same(positions("[1e308, 0, 0]"), positions(fmt::format("[{:.17g}, 0, 0]", std::fmod(1e308, 360.0))));
}

TEST_F(MeshLoader, TransformScalesThenRotatesXYZThenTranslates) {
  write("tri.obj", "v 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
  // scale (2, 1, 1); Rx(90) sends y to z and z to -y; then + (1, 2, 3).
  const LoadedScene s = load(R"({"type": "mesh", "file": "tri.obj",
      "transform": {"scale": [2, 1, 1], "rotate": [90, 0, 0], "translate": [1, 2, 3]}})");
  const TriangleMesh& m = mesh_of(s).mesh();
  ASSERT_EQ(m.triangle_count(), 1u);
  const Vec3 expected[3] = {{{3, 2, 3}}, {{1, 2, 4}}, {{1, 1, 3}}};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.positions[m.triangles[0][k]][i], expected[k][i], 1e-12);

  // Order of the rotations: x first, then y. (0, 1, 0) -Rx(90)-> (0, 0, 1) -Ry(90)-> (1, 0, 0).
  // The other order would give (0, 0, 1). A uniform number scale doubles it.
  const LoadedScene t = load(R"({"type": "mesh", "file": "tri.obj", "transform": {"scale": 2, "rotate": [90, 90, 0]}})");
  const TriangleMesh& n = mesh_of(t).mesh();
  const Vec3 second = n.positions[n.triangles[0][1]];
  EXPECT_NEAR(second[0], 2, 1e-12);
  EXPECT_NEAR(second[1], 0, 1e-12);
  EXPECT_NEAR(second[2], 0, 1e-12);
  // Rz last: (1, 0, 0) -Rz(90)-> (0, 1, 0).
  const LoadedScene u = load(R"({"type": "mesh", "file": "tri.obj", "transform": {"rotate": [0, 0, 90]}})");
  const Vec3 first = mesh_of(u).mesh().positions[mesh_of(u).mesh().triangles[0][0]];
  EXPECT_NEAR(first[0], 0, 1e-12);
  EXPECT_NEAR(first[1], 1, 1e-12);
}

TEST_F(MeshLoader, NormalsFollowUnevenScaleByTheInverseTranspose) {
  // A slanted triangle: the plane x + y = 1. Scaling x by 3 gives the plane x/3 + y = 1,
  // whose normal is (1/3, 1, 0), not the scaled (3, 1, 0).
  write("slant.obj", "v 1 0 0\nv 0 1 0\nv 0 1 1\nvn 1 1 0\nvn 1 1 0\nvn 1 1 0\nf 1//1 2//2 3//3\n");
  const LoadedScene s = load(R"({"type": "mesh", "file": "slant.obj", "transform": {"scale": [3, 1, 1]}})");
  const Vec3 n = mesh_of(s).mesh().normals[0];
  const Vec3 e = normalize(Vec3{{1.0 / 3, 1, 0}});
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(n[i], e[i], 1e-9);
}

TEST_F(MeshLoader, FileColourUnlessTheSceneGivesOne) {
  write("c.mtl", "newmtl paint\nKd 0.2 0.4 0.6\n");
  write("c.obj", std::string("mtllib c.mtl\nusemtl paint\n") + kSquareObj);
  const auto color_of = [](const LoadedScene& s) { return mesh_of(s).color_for(HitDetail{0, 0.2, 0.2}, {}); };
  const auto expect_file_color = [](const std::optional<Vec3>& c) {
    ASSERT_TRUE(c.has_value());
    const Vec3 want{{0.2f, 0.4f, 0.6f}};  // as the file's floats
    for (int k = 0; k < 3; ++k) EXPECT_NEAR((*c)[k], want[k], 1e-12);
  };
  expect_file_color(color_of(load(R"({"type": "mesh", "file": "c.obj"})")));
  expect_file_color(color_of(load(R"({"type": "mesh", "file": "c.obj", "material": {"specular": 0.5}})")));
  const LoadedScene c = load(R"({"type": "mesh", "file": "c.obj", "material": {"color": [1, 0, 0]}})");
  EXPECT_EQ(color_of(c), std::nullopt);
  EXPECT_EQ(c.scene.objects[0].material.color, (Vec3{{1, 0, 0}}));
  // No material in the file: the scene's default colour, not assimp's made-up grey.
  write("plain.obj", kSquareObj);
  const LoadedScene plain = load(R"({"type": "mesh", "file": "plain.obj"})");
  EXPECT_EQ(color_of(plain), std::nullopt);
  EXPECT_EQ(plain.scene.objects[0].material.color, Material{}.color);
}

TEST_F(MeshLoader, RelativeFilesResolveAgainstTheSceneFolder) {
  write("models/sq.obj", kSquareObj);
  write("scenes/scene.json", R"({"objects": [{"type": "mesh", "file": "../models/sq.obj"}]})");
  // From another working directory, by the scene file's path.
  const fs::path old = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  LoadedScene s;
  EXPECT_NO_THROW(s = load_scene(dir_ / "scenes/scene.json"));
  fs::current_path(old);
  ASSERT_EQ(s.scene.objects.size(), 1u);
  // An absolute path works from anywhere.
  EXPECT_NO_THROW(load(R"({"type": "mesh", "file": ")" + (dir_ / "models/sq.obj").string() + "\"}"));
  // A missing file is named as resolved, with the JSON path.
  const std::string e = error_of(R"({"type": "mesh", "file": "nope/missing.obj"})");
  EXPECT_NE(e.find("/objects/0/file"), std::string::npos) << e;
  EXPECT_NE(e.find((dir_ / "nope/missing.obj").string()), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

TEST_F(MeshLoader, BrokenAndEmptyFilesAreRefusedByName) {
  std::vector<fs::path> bad = {
      write("empty.obj", ""),
      write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"),               // no faces: an empty mesh
      write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n"),  // lines only: no surface
      write("index.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n"),                // face index out of range
      write("garbage.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\nxyz\n"),
      write("zero.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"),
      // Headers promising far more than the file holds are refused before assimp reserves memory.
      write("huge.ply", "ply\nformat ascii 1.0\nelement vertex 353535235358\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
      write("huge.off", "OFF\n4000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
      write("notamesh.txt", "hello\n"),
  };
  // assimp-testmodels' invalid files and a glTF with infinite coordinates.
  for (const char* f : {"invalid/empty.obj", "invalid/malformed.obj", "invalid/malformed2.obj", "invalid/empty.off",
                        "invalid/OutOfMemory.off",
                        "invalid/empty.ply", "invalid/empty.3ds", "invalid/empty.x", "invalid/empty.smd",
                        "invalid/empty.ase", "invalid/empty.lwo", "invalid/empty.md5mesh", "invalid/empty.raw",
                        "invalid/emptyIrrMesh.xml", "invalid/readme.txt", "OFF/invalid.off",
                        "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "PLY/points.ply"})
    if (fs::exists(kModels / f)) bad.push_back(kModels / f);
  for (const fs::path& file : bad) {
    SCOPED_TRACE(file.string());
    const std::string e = error_of(R"({"type": "mesh", "file": ")" + file.string() + "\"}");
    ASSERT_FALSE(e.empty()) << "loaded";
    EXPECT_NE(e.find(file.string()), std::string::npos) << e;
    EXPECT_EQ(e.rfind("scene.json:1:", 0), 0u) << e;  // file:line:col of the "file" value
    EXPECT_NE(e.find("/objects/0/file:"), std::string::npos) << e;
  }
  EXPECT_NE(error_of(R"({"type": "mesh", "file": "zero.off"})").find("no"), std::string::npos);
  EXPECT_NE(error_of(R"({"type": "mesh", "file": "huge.ply"})").find("353535235358 vertex elements"), std::string::npos);
}

// Only the formats the guards check and the fuzz target covers reach assimp:
// its Half-Life MDL and OpenGEX readers crashed or looped on truncated copies
// of assimp-testmodels' own files. Others are refused by name, with the
// formats that are read, whatever the file holds: a valid OBJ renamed too.
TEST_F(MeshLoader, FormatsOutsideTheReadOnesAreRefusedByName) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  write("tri.OBJ", obj);  // the case of the extension does not matter
  EXPECT_EQ(error_of(R"({"type": "mesh", "file": "tri.OBJ"})"), "");
  write("tri.3ds", obj);
  write("tri", obj);
  std::vector<std::string> files = {"tri.3ds", "tri"};
  const fs::path mdl = kModels / "MDL/MDL (HL1)/chrome_sphere.mdl";
  if (fs::exists(mdl)) {  // its first 400 bytes took the release build down with SIGSEGV
    std::ifstream in(mdl, std::ios::binary);
    std::string head(400, '\0');
    in.read(head.data(), 400);
    write("cut.mdl", head);
    files.push_back("cut.mdl");
  }
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const std::string e = error_of(R"({"type": "mesh", "file": ")" + f + "\"}");
    EXPECT_EQ(e.rfind("scene.json:1:", 0), 0u) << e;
    EXPECT_NE(e.find((dir_ / f).string()), std::string::npos) << e;
    EXPECT_NE(e.find("not a mesh format deflect reads"), std::string::npos) << e;
    EXPECT_NE(e.find("OBJ, PLY, STL, OFF, glTF (.gltf, .glb) and Collada (.dae)"), std::string::npos) << e;
  }
}

// Files without triangles are refused as empty meshes in deflect's words, saying
// what they hold instead, not with assimp's post-processing messages
// ("No meshes remaining", "Validation failed: ...", an incomplete scene).
TEST_F(MeshLoader, FilesWithoutTrianglesSayWhatTheyHold) {
  // Written here: what each holds is known from its text.
  write("vertices.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  write("cloud.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  std::vector<std::pair<fs::path, std::string>> cases = {
      {dir_ / "vertices.obj", "only points"}, {dir_ / "lines.obj", "only lines"}, {dir_ / "cloud.ply", "only points"}};
  // Shipped with assimp-testmodels. lights.dae places 5 <instance_light> and cameras.dae 3 <instance_camera>
  // and neither has a <geometry>; testline.obj draws only "l" elements, testpoints.obj only
  // "p" elements; Mesh_PrimitiveMode_00 has mode 0 (POINTS); points.ply has no face element.
  const std::pair<const char*, const char*> shipped[] = {
      {"Collada/lights.dae", "no meshes, only 5 lights"},
      {"Collada/cameras.dae", "no meshes, only 3 cameras"},
      {"OBJ/testline.obj", "only lines"},
      {"OBJ/testpoints.obj", "only points"},
      {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", "only points"},
      {"PLY/points.ply", "only points"},
  };
  for (const auto& [file, hint] : shipped)
    if (fs::exists(kModels / file)) cases.emplace_back(kModels / file, hint);
  for (const auto& [file, hint] : cases) {
    SCOPED_TRACE(file.string());
    const std::string e = error_of(R"({"type": "mesh", "file": ")" + file.string() + "\"}");
    EXPECT_NE(e.find("/objects/0/file: mesh file '" + file.string() + "' holds no triangles (an empty mesh: " + hint +
                     ")"),
              std::string::npos)
        << e;
    for (const char* assimp : {"No meshes remaining", "Validation failed", "incomplete", "cannot read"})
      EXPECT_EQ(e.find(assimp), std::string::npos) << e;
  }
  // A real parse failure keeps assimp's own message.
  if (fs::exists(kModels / "Collada/library_animation_clips.dae")) {
    const fs::path file = kModels / "Collada/library_animation_clips.dae";
    const std::string e = error_of(R"({"type": "mesh", "file": ")" + file.string() + "\"}");
    EXPECT_NE(e.find("cannot read mesh file"), std::string::npos) << e;
    EXPECT_NE(e.find("Cannot parse string"), std::string::npos) << e;
  }
  // Lines mixed with a triangle: the triangle loads, the lines are dropped.
  write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\n");
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "mixed.obj"})")).mesh().triangle_count(), 1u);
}

// Embree skips, silently, triangles with a coordinate at or beyond its FLT_LARGE
// (1.844e18): a triangle spanning +-1e19 rendered as nothing. Such meshes are refused,
// by the coordinates after the transform; one spanning +-1e18 loads and is hit.
TEST_F(MeshLoader, CoordinatesEmbreeCannotTraceAreRefused) {
  write("e17.obj", "v -1e17 -1e17 0\nv 1e17 -1e17 0\nv 0 1e17 0\nf 1 2 3\n");
  write("e19.obj", "v -1e19 -1e19 0\nv 1e19 -1e19 0\nv 0 1e19 0\nf 1 2 3\n");
  for (const char* object : {R"({"type": "mesh", "file": "e19.obj"})",
                             R"({"type": "mesh", "file": "e17.obj", "transform": {"scale": 100}})",
                             R"({"type": "mesh", "file": "e17.obj", "transform": {"translate": [0, 0, 1e300]}})"}) {
    SCOPED_TRACE(object);
    const std::string e = error_of(object);
    EXPECT_NE(e.find("/objects/0/file: mesh file '"), std::string::npos) << e;
    EXPECT_NE(e.find("1.8e18"), std::string::npos) << e;
  }
  // Ten times e17.obj: +-1e18, within reach. A ray down the z axis meets it at t = 5.
  const LoadedScene s = load(R"({"type": "mesh", "file": "e17.obj", "transform": {"scale": 10}})");
  const auto t = mesh_of(s).intersect({{{0, 0, 5}}, {{0, 0, -1}}}, {});
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 5.0, 1e-9);
}

// A NaN coordinate is refused like an infinite one, whatever else the file
// holds. assimp's JoinIdenticalVertices used to merge such a vertex into a
// finite one first; its triangle then had no area and vanished silently.
TEST_F(MeshLoader, NonFiniteVerticesAreRefusedBeforeAnyMerging) {
  write("nan_y.obj", "v 0 nan 0\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 6 5 5\nf 2 3 4\nf 5 6 1\n");
  write("all_nan.obj", "v nan nan nan\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 2 3 4\nf 2 3 1\n");
  write("nan.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                   "endfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1\nvertex 1 nan 1\nvertex 0 1 1\nendloop\n"
                   "endfacet\nendsolid s\n");
  for (const char* file : {"nan_y.obj", "all_nan.obj", "nan.stl"}) {
    SCOPED_TRACE(file);
    const std::string e = error_of(std::string(R"({"type": "mesh", "file": ")") + file + "\"}");
    EXPECT_NE(e.find((dir_ / file).string() + "' has a vertex with non-finite coordinates"), std::string::npos) << e;
  }
}

// Small is not degenerate: a triangle with 1 mm legs in a file in metres (area
// 5e-7) loads, as does a 1e-5 one (assimp's FindDegenerates, no longer used,
// dropped triangles under an area of 1e-6). A collapsed one (two corners at one
// position) still goes.
TEST_F(MeshLoader, SmallTrianglesAreKept) {
  write("mm.obj", "v 0 0 0\nv 0.001 0 0\nv 0 0.001 0\nf 1 2 3\n");
  write("tiny.obj", "v 0 0 0\nv 1e-5 0 0\nv 0 1e-5 0\nv 1 1 1\nf 1 2 3\nf 1 2 2\n");
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "mm.obj"})")).mesh().triangle_count(), 1u);
  const LoadedScene s = load(R"({"type": "mesh", "file": "tiny.obj", "transform": {"scale": 1e5}})");
  ASSERT_EQ(mesh_of(s).mesh().triangle_count(), 1u);
  // Scaled up to legs of 1, it is hit where the unit right triangle is.
  EXPECT_TRUE(mesh_of(s).intersect({{{0.25, 0.25, 1}}, {{0, 0, -1}}}, {}).has_value());
  EXPECT_FALSE(mesh_of(s).intersect({{{0.75, 0.75, 1}}, {{0, 0, -1}}}, {}).has_value());
}

// A scale that shrinks a mesh below what the ray offsets and Embree's floats
// resolve is refused where it is given, instead of rendering nothing.
TEST_F(MeshLoader, MeshesScaledBelowTraceableSizeAreRefused) {
  write("mm.obj", "v 0 0 0\nv 0.001 0 0\nv 0 0.001 0\nf 1 2 3\n");  // spans 1.41e-3
  for (const char* scale : {"1e-300", "1e-7"}) {
    SCOPED_TRACE(scale);
    const std::string e =
        error_of(std::string(R"({"type": "mesh", "file": "mm.obj", "transform": {"scale": )") + scale + "}}");
    EXPECT_NE(e.find("/objects/0/transform: after the transform the mesh spans only"), std::string::npos) << e;
    EXPECT_NE(e.find("scale it up"), std::string::npos) << e;
  }
  // 1.41e-9 across: still traced, and hit where the scaled triangle is.
  const LoadedScene s = load(R"({"type": "mesh", "file": "mm.obj", "transform": {"scale": 1e-6}})");
  EXPECT_TRUE(mesh_of(s).intersect({{{2.5e-10, 2.5e-10, 1}}, {{0, 0, -1}}}, {}).has_value());
}

// Corners on one line make no surface: such triangles are dropped, and a
// file of nothing else is an empty mesh, said so.
TEST_F(MeshLoader, TrianglesWithoutAreaAreDropped) {
  write("line.obj", "v 0 0 0\nv 1 2 3\nv -1 -2 -3\nv 2 4 6\nf 1 2 3\nf 2 3 4\n");
  const std::string error = error_of(R"({"type": "mesh", "file": "line.obj"})");
  EXPECT_NE(error.find("holds no triangles (an empty mesh: all its triangles have no area"), std::string::npos)
      << error;
  write("mixed.obj", "v 0 0 0\nv 1 2 3\nv -1 -2 -3\nv 1 0 0\nf 1 2 3\nf 1 4 2\n");
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "mixed.obj"})")).mesh().triangle_count(), 1u);
}

TEST_F(MeshLoader, SchemaErrorsAreNamed) {
  write("sq.obj", kSquareObj);
  EXPECT_NE(error_of(R"({"type": "mesh", "file": "sq.obj", "tranform": {}})").find("did you mean \"transform\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"type": "mesh", "file": "sq.obj", "transform": {"scael": 2}})").find("did you mean \"scale\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"type": "mesh", "file": "sq.obj", "transform": {"scale": [1, 0, 1]}})").find("zero"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"type": "mesh"})").find("missing required key \"file\""), std::string::npos);
  EXPECT_NE(error_of(R"({"type": "mesh", "file": "sq.obj", "subdivide": -1})").find("/objects/0/subdivide"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"type": "msh", "file": "sq.obj"})").find("did you mean \"mesh\""), std::string::npos);
  EXPECT_NE(error_of(R"({"type": "csg", "operation": "union", "children": [
      {"type": "sphere", "center": [0, 0, 0], "radius": 1}, {"type": "mesh", "file": "sq.obj"}]})")
                .find("a mesh cannot be a CSG child (only a top-level object or a voxelize shape)"),
            std::string::npos);
}

TEST_F(MeshLoader, SubdivideMultipliesTrianglesByFourPerLevel) {
  write("sq.obj", kSquareObj);
  const LoadedScene s = load(R"({"type": "mesh", "file": "sq.obj", "subdivide": 2})");
  const TriangleMesh& m = mesh_of(s).mesh();
  EXPECT_EQ(m.triangle_count(), 3u * 16u);
  // The shape is unchanged: every vertex still lies in one of the two planes.
  for (const Vec3& p : m.positions) EXPECT_TRUE(p[2] == 0.0 || p[2] == 2.0);
}

TEST_F(MeshLoader, GeneratedNormalsAreSmoothBelowTheCreaseAngleOnly) {
  // A cube (OFF, shared corners, no normals): 90-degree edges stay sharp.
  write("cube.off", "OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 2 3 7\n3 2 7 6\n"
                    "3 1 2 6\n3 1 6 5\n3 0 4 7\n3 0 7 3\n");
  const LoadedScene s = load(R"({"type": "mesh", "file": "cube.off"})");
  // Near a corner of the top face the normal is still straight up.
  const Vec3 n = mesh_of(s).normal_at({{{0.99, 0.98, 2}}, {{0, 0, -1}}}, 1.0);
  EXPECT_NEAR(std::abs(n[2]), 1.0, 1e-9);
  EXPECT_EQ(mesh_of(s).mesh().positions.size(), 24u);  // each corner split three ways

  // A fan of faces 30 degrees apart (a shallow roof) is smoothed across its ridge.
  write("roof.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0.2679\nv 1 1 0.2679\nv 0 2 0\nv 1 2 0\n"
                    "f 1 2 4\nf 1 4 3\nf 3 4 6\nf 3 6 5\n");
  const LoadedScene r = load(R"({"type": "mesh", "file": "roof.obj"})");
  const Vec3 ridge = mesh_of(r).normal_at({{{0.5, 1, 5}}, {{0, 0, -1}}}, 5 - 0.2679);
  EXPECT_NEAR(std::abs(ridge[2]), 1.0, 1e-3);  // the average of the two slopes: straight up
}

// glTF 2.0 (section 3.7.2.1): a primitive without NORMAL is shaded flat, a
// primitive with it keeps its normals, in one file.
TEST_F(MeshLoader, GltfPrimitivesWithoutNormalsAreFlat) {
  // A shallow roof, 33 degrees across its ridge (x = 0): smoothing would blend the two halves.
  const std::vector<Vec3> left = {{{-1, 0, 0}}, {{0, 0.3, 0}}, {{0, 0.3, -2}}, {{-1, 0, 0}}, {{0, 0.3, -2}}, {{-1, 0, -2}}};
  const std::vector<Vec3> right = {{{0, 0.3, 0}}, {{1, 0, 0}}, {{1, 0, -2}}, {{0, 0.3, 0}}, {{1, 0, -2}}, {{0, 0.3, -2}}};
  std::string bin;
  const auto put = [&bin](const std::vector<Vec3>& points) {
    for (const Vec3& p : points)
      for (double c : p.v) {
        const float f = static_cast<float>(c);
        bin.append(reinterpret_cast<const char*>(&f), sizeof f);
      }
  };
  put(left);
  put(right);
  put(std::vector<Vec3>(6, Vec3{{0, 1, 0}}));  // the right half's own normals: straight up, not its face's
  write("roof.bin", bin);
  const std::string head = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "buffers": [{"byteLength": 216, "uri": "roof.bin"}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 72}, {"buffer": 0, "byteOffset": 72, "byteLength": 72},
                    {"buffer": 0, "byteOffset": 144, "byteLength": 72}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 6, "type": "VEC3", "min": [-1, 0, -2], "max": [0, 0.3, 0]},
                  {"bufferView": 1, "componentType": 5126, "count": 6, "type": "VEC3", "min": [0, 0, -2], "max": [1, 0.3, 0]},
                  {"bufferView": 2, "componentType": 5126, "count": 6, "type": "VEC3"}],)";
  write("both.gltf", head + R"("meshes": [{"primitives": [{"attributes": {"POSITION": 0}},
                                             {"attributes": {"POSITION": 1, "NORMAL": 2}}]}]})");
  write("bare.gltf", head + R"("meshes": [{"primitives": [{"attributes": {"POSITION": 0}},
                                             {"attributes": {"POSITION": 1}}]}]})");
  const Vec3 left_face = normalize(Vec3{{-0.3, 1, 0}}), right_face = normalize(Vec3{{0.3, 1, 0}});
  for (const char* file : {"both.gltf", "bare.gltf"}) {
    SCOPED_TRACE(file);
    const LoadedScene s = load(fmt::format(R"({{"type": "mesh", "file": "{}"}})", file));
    const TriangleMesh& m = mesh_of(s).mesh();
    ASSERT_EQ(m.triangles.size(), 4u);
    for (const auto& tri : m.triangles) {
      const bool on_left = m.positions[tri[0]][0] + m.positions[tri[1]][0] + m.positions[tri[2]][0] < 0;
      const Vec3 expected = on_left || std::string(file) == "bare.gltf" ? (on_left ? left_face : right_face)
                                                                       : Vec3{{0, 1, 0}};
      for (std::uint32_t v : tri) EXPECT_NEAR(std::abs(dot(m.normals[v], expected)), 1.0, 1e-6) << on_left;
    }
  }
}

// glTF buffers are named by URI (RFC 3986), so a file "my data.bin" in a
// folder "sub dir" is written "sub%20dir/my%20data.bin"; assimp opened the
// name as written and refused the file. A '%' of the name itself is "%25".
TEST_F(MeshLoader, GltfBufferUrisArePercentDecoded) {
  std::string bin;
  for (const float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) bin.append(reinterpret_cast<const char*>(&f), sizeof f);
  std::filesystem::create_directories(dir_ / "sub dir");
  write("sub dir/my data.bin", bin);
  write("100%41.bin", bin);
  const auto gltf = [](const std::string& uri) {
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "buffers": [{"byteLength": 36, "uri": ")" + uri + R"("}], "bufferViews": [{"buffer": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}]})";
  };
  write("escaped.gltf", gltf("sub%20dir/my%20d%61ta.bin"));
  write("literal.gltf", gltf("100%2541.bin"));
  // The model's own folder is a path, not a URI: a '%' in its name stays.
  std::filesystem::create_directories(dir_ / "at 100%25");
  write("at 100%25/my data.bin", bin);
  write("at 100%25/inside.gltf", gltf("my%20data.bin"));
  for (const char* file : {"escaped.gltf", "literal.gltf", "at 100%25/inside.gltf"}) {
    SCOPED_TRACE(file);
    EXPECT_EQ(mesh_of(load(fmt::format(R"({{"type": "mesh", "file": "{}"}})", file))).mesh().triangle_count(), 1u);
  }
}

}  // namespace
}  // namespace deflect
