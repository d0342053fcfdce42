// Loading meshes from scene files: known triangles from an OBJ written here,
// every supported format, the transform against hand-computed vertices, file
// colours, relative paths, and refusal of broken and empty files by name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "mesh/mesh_shape.h"
#include "scene/json/input_error.h"
#include "scene/scene_loader.h"

namespace deflect {
namespace {

namespace fs = std::filesystem;
const fs::path kModels = "/usr/share/assimp/models";  // the assimp-testmodels package

class MeshLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("deflect_mesh_loader_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    fs::create_directories((dir_ / name).parent_path());
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  // A scene holding one object, the JSON given, loaded from dir_.
  LoadedScene load(const std::string& object) {
    return load_scene_text(R"({"objects": [)" + object + "]}", "scene.json", dir_);
  }
  static const MeshShape& mesh_of(const LoadedScene& s, std::size_t k = 0) {
    return dynamic_cast<const MeshShape&>(*s.scene.objects.at(k).shape);
  }
  // The error message of loading `object`, or "" when it loads.
  std::string error_of(const std::string& object) {
    try {
      load(object);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

// Two triangles making the unit square in z = 0, and one more above it.
const char* kSquareObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 2\nv 1 0 2\nv 0 1 2\n"
    "f 1 2 3\nf 1 3 4\nf 5 6 7\n";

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
  const LoadedScene a = load(R"({"type": "mesh", "file": "c.obj"})");
  EXPECT_EQ(a.scene.objects[0].material.color, (Vec3{{0.2f, 0.4f, 0.6f}}));
  const LoadedScene b = load(R"({"type": "mesh", "file": "c.obj", "material": {"specular": 0.5}})");
  EXPECT_EQ(b.scene.objects[0].material.color, (Vec3{{0.2f, 0.4f, 0.6f}}));
  const LoadedScene c = load(R"({"type": "mesh", "file": "c.obj", "material": {"color": [1, 0, 0]}})");
  EXPECT_EQ(c.scene.objects[0].material.color, (Vec3{{1, 0, 0}}));
  // No material in the file: the scene's default colour, not assimp's made-up grey.
  write("plain.obj", kSquareObj);
  EXPECT_EQ(load(R"({"type": "mesh", "file": "plain.obj"})").scene.objects[0].material.color, Material{}.color);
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
  // assimp-testmodels' invalid files (malformed2.obj is not among them: it only names a
  // missing material, and loads) and a glTF with infinite coordinates.
  for (const char* f : {"invalid/empty.obj", "invalid/malformed.obj", "invalid/empty.off", "invalid/OutOfMemory.off",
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

// ASCII PLY and OFF hold one element a line. assimp made up the lines a
// truncated file lacks (copies of the last face), clamped OFF face indices
// into range and crashed on some OFF lines that are not faces; all are
// refused, saying what the header promised or which line is wrong. The same
// files, complete, load with the triangles written.
TEST_F(MeshLoader, TruncatedAsciiPlyAndOffAndStrayOffIndicesAreRefused) {
  const std::string ply_header =
      "ply\nformat ascii 1.0\ncomment made by the test\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string ply_vertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  write("whole.ply", ply_header + ply_vertices + "3 0 1 2\n\n3 0 2 3\n");
  write("short.ply", ply_header + ply_vertices + "3 0 1 2\n");
  write("stray.ply", ply_header + ply_vertices + "3 0 1 2\n3 0 2 4\n");
  write("cut.ply", ply_header + ply_vertices + "3 0 1\n3 0 2 3\n");
  // Headers assimp misreported ("Vertices should be declared before faces", "mIndices[0] is out of range").
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string h = ply_header;
    h.replace(h.find(from), from.size(), to);
    return h + ply_vertices + "3 0 1 2\n3 0 2 3\n";
  };
  write("middle.ply", replaced("format ascii", "format binary_middle_endian"));
  write("quad.ply", replaced("property float y", "property quad y"));
  write("minus.ply", replaced("element vertex 4", "element vertex -4"));
  // Two vertex elements: assimp wrote the second into the first one's arrays.
  write("twice.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement vertex 4\nproperty float x\n"
                     "property float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                     "end_header\n0\n" + ply_vertices + "3 0 1 2\n3 0 2 3\n");
  write("whole.off", "OFF\n# a square\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  write("short.off", "OFF 4 2 0\n0 0 0\n1 0 0\n1 1 0\n");
  write("stray.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 4\n");
  // Lines that are not faces (assimp crashed on some) and vertices without three coordinates.
  write("text.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n    <library_cameras>\n");
  write("empty_face.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n0\n");
  write("cut_face.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2\n");
  write("flat_vertex.off", "OFF\n4 2 0\n0 0 0\n1 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  // A counts line of one number: assimp crashed (SEGV) reading on.
  write("one_count.off", "OFF\n4 \n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  for (const char* file : {"whole.ply", "whole.off"}) {
    SCOPED_TRACE(file);
    EXPECT_EQ(mesh_of(load(std::string(R"({"type": "mesh", "file": ")") + file + "\"}")).mesh().triangle_count(), 2u);
  }
  const std::pair<const char*, const char*> refused[] = {
      {"short.ply", "' declares 4 vertex elements and 2 face elements but its data end within face element 2 (truncated)"},
      {"stray.ply", "': face 2 refers to vertex 4, but the file has 4 vertices (0 to 3)"},
      {"cut.ply", "': face element 1 is cut short (it reads \"3 0 1\")"},
      {"twice.ply", "' is a PLY file whose header declares element \"vertex\" twice"},
      {"middle.ply", "' is a PLY file of format \"binary_middle_endian\", which PLY does not have"},
      {"quad.ply", "' is a PLY file whose property \"y\" of element \"vertex\" has a type PLY does not have"},
      {"minus.ply", "' is a PLY file whose element \"vertex\" has a count of \"-4\", which is not a whole number"},
      {"short.off", "' declares 4 vertices and 2 faces but holds only 3 lines of data (truncated)"},
      {"stray.off", "': face 2 refers to vertex 4, but the file has 4 vertices (0 to 3)"},
      {"text.off", "': face 2 is not a vertex count and that many vertex indices (it reads \"    <library_cameras>\")"},
      {"empty_face.off", "': face 2 is not a vertex count and that many vertex indices (it reads \"0\")"},
      {"cut_face.off", "': face 2 is not a vertex count and that many vertex indices (it reads \"3 0 2\")"},
      {"flat_vertex.off", "': vertex 2 is not three coordinates (it reads \"1 0\")"},
      {"one_count.off", "': line 2 is not the OFF counts line \"vertices faces edges\" (it reads \"4\")"},
  };
  for (const auto& [file, what] : refused) {
    SCOPED_TRACE(file);
    const std::string e = error_of(std::string(R"({"type": "mesh", "file": ")") + file + "\"}");
    EXPECT_NE(e.find("mesh file '" + (dir_ / file).string() + what), std::string::npos) << e;
  }
}

// Binary PLY data are walked against the header too: the mesh fuzzer found
// files whose garbage list counts made assimp write past its buffers. Written
// here byte by byte, little- and big-endian: complete files load; short data,
// a stray vertex index and a negative list count are refused by element.
TEST_F(MeshLoader, BinaryPlyDataMustMatchTheirHeader) {
  const auto binary = [](bool big, const std::vector<int>& faces, int count_of_second = 3, std::size_t cut = 0) {
    std::string out = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 2\nproperty list char int vertex_indices\nproperty uchar flags\nend_header\n";
    const auto put = [&](const void* bytes, std::size_t n) {
      std::string b(static_cast<const char*>(bytes), n);
      if (big) std::reverse(b.begin(), b.end());
      out += b;
    };
    const float corners[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (const auto& c : corners)
      for (float v : c) put(&v, 4);
    for (int f = 0; f < 2; ++f) {
      const signed char n = static_cast<signed char>(f == 0 ? 3 : count_of_second);
      put(&n, 1);
      for (int k = 0; k < 3; ++k) put(&faces[3 * f + k], 4);
      out += '\x07';  // flags
    }
    return out.substr(0, out.size() - cut);
  };
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big ? "big-endian" : "little-endian");
    write("whole.ply", binary(big, {0, 1, 2, 0, 2, 3}));
    EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "whole.ply"})")).mesh().triangle_count(), 2u);
    const std::pair<std::string, std::string> refused[] = {
        {binary(big, {0, 1, 2, 0, 2, 3}, 3, 2),
         "' declares 4 vertex elements and 2 face elements but its data end within face element 2 (truncated)"},
        {binary(big, {0, 1, 2, 0, 2, 9}), "': face 2 refers to vertex 9, but the file has 4 vertices (0 to 3)"},
        {binary(big, {0, -1, 2, 0, 2, 3}), "': face 1 refers to vertex -1, but the file has 4 vertices (0 to 3)"},
        {binary(big, {0, 1, 2, 0, 2, 3}, -2), "': face element 2 has a list of -2 entries"},
    };
    for (const auto& [bytes, what] : refused) {
      write("bad.ply", bytes);
      const std::string e = error_of(R"({"type": "mesh", "file": "bad.ply"})");
      EXPECT_NE(e.find("mesh file '" + (dir_ / "bad.ply").string() + what), std::string::npos) << e;
    }
  }
}

// assimp reads these text formats as UTF-8 only: a UTF-16 OBJ came back as
// holding no triangles. Files with a UTF-16 or UTF-32 byte-order mark are
// refused saying so; the same square in UTF-8 loads.
TEST_F(MeshLoader, Utf16TextFilesAreRefusedSayingHowToConvertThem) {
  const std::string square = kSquareObj;
  std::string le = "\xFF\xFE", be = "\xFE\xFF", le32 = std::string("\xFF\xFE\0\0", 4);
  for (const char c : square) {
    le += c, le += '\0';
    be += '\0', be += c;
    le32 += c, le32 += std::string(3, '\0');
  }
  const std::pair<std::string, std::string> files[] = {
      {le, "UTF-16LE text (it starts with a UTF-16LE byte-order mark)"},
      {be, "UTF-16BE text (it starts with a UTF-16BE byte-order mark)"},
      {le32, "UTF-32LE text (it starts with a UTF-32LE byte-order mark)"},
  };
  for (const auto& [bytes, what] : files) {
    SCOPED_TRACE(what);
    write("square.obj", bytes);
    const std::string e = error_of(R"({"type": "mesh", "file": "square.obj"})");
    EXPECT_NE(e.find("mesh file '" + (dir_ / "square.obj").string() + "' is " + what), std::string::npos) << e;
    EXPECT_NE(e.find("convert it to UTF-8"), std::string::npos) << e;
  }
  write("square.obj", square);
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "square.obj"})")).mesh().triangle_count(), 3u);
  // A binary STL's free-form header may start with those bytes: it is no text.
  std::string stl = "\xFF\xFE" + std::string(78, 'x') + std::string("\x01\0\0\0", 4);
  const float facet[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  stl.append(reinterpret_cast<const char*>(facet), sizeof facet);
  stl += std::string(2, '\0');
  write("binary.stl", stl);
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "binary.stl"})")).mesh().triangle_count(), 1u);
}

// glTF 2.0 data written here: a square of 4 vertices (floats, bytes 0-47) and
// 6 indices (uint16, bytes 48-59) in one buffer, stored in a .bin file, in a
// data URI and in a .glb's binary chunk. assimp drops a face with a stray
// index and cuts a list that is no whole number of triangles, silently; they
// are refused, as are data past the end of a view, a buffer or the file.
TEST_F(MeshLoader, GltfDataMustHoldWhatTheJsonDeclares) {
  struct Quad {
    std::vector<int> indices = {0, 1, 2, 0, 2, 3};
    int position_count = 4;
    std::size_t cut = 0;  // bytes missing at the buffer's end (a multiple of 4: a .glb pads its chunk to one)
  };
  const auto bytes_of = [](const Quad& q) {
    std::string out;
    const float corners[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (const auto& c : corners) out.append(reinterpret_cast<const char*>(c), sizeof c);
    for (int i : q.indices) {
      out += static_cast<char>(i & 0xFF);
      out += static_cast<char>(i >> 8 & 0xFF);
    }
    return out;
  };
  const auto json_of = [](const Quad& q, std::size_t buffer_bytes, const std::string& uri) {
    const std::size_t index_bytes = 2 * q.indices.size();
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"name": "quad", "primitives": [{"attributes": {"POSITION": 1}, "indices": 0}]}],
      "accessors": [{"bufferView": 0, "componentType": 5123, "count": )" + std::to_string(q.indices.size()) +
           R"(, "type": "SCALAR"},
        {"bufferView": 1, "componentType": 5126, "count": )" + std::to_string(q.position_count) +
           R"(, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
      "bufferViews": [{"buffer": 0, "byteOffset": 48, "byteLength": )" + std::to_string(index_bytes) +
           R"(}, {"buffer": 0, "byteOffset": 0, "byteLength": 48}],
      "buffers": [{"byteLength": )" + std::to_string(buffer_bytes) + "" + uri + "}]}";
  };
  const auto base64 = [](const std::string& in) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < in.size(); i += 3) {
      unsigned v = 0;
      for (std::size_t k = 0; k < 3; ++k) v = v << 8 | (i + k < in.size() ? static_cast<unsigned char>(in[i + k]) : 0u);
      for (std::size_t k = 0; k < 4; ++k) out += i + k <= in.size() + (k == 0) ? digits[v >> (18 - 6 * k) & 63] : '=';
    }
    return out;
  };
  const auto glb_of = [](const std::string& json, const std::string& bin, std::size_t bin_length_extra) {
    std::string j = json, b = bin;
    while (j.size() % 4) j += ' ';
    while (b.size() % 4) b += '\0';
    std::string out;
    const auto u32 = [&](std::size_t v) {
      for (int k = 0; k < 4; ++k) out += static_cast<char>(v >> (8 * k) & 0xFF);
    };
    out += "glTF";
    u32(2);
    u32(12 + 8 + j.size() + 8 + b.size());
    u32(j.size());
    out += "JSON" + j;
    u32(b.size() + bin_length_extra);
    out += std::string("BIN\0", 4) + b;
    return out;
  };
  // Writes the quad as .gltf + .bin, as .gltf with a data URI and as .glb; the error of each ("" loads).
  const auto errors_of = [&](const Quad& q, std::size_t glb_extra = 0) {
    const std::string data = bytes_of(q);
    const std::string kept = data.substr(0, data.size() - q.cut);
    write("quad.bin", kept);
    write("bin.gltf", json_of(q, data.size(), R"(, "uri": "quad.bin")"));
    write("uri.gltf", json_of(q, data.size(), R"(, "uri": "data:application/octet-stream;base64,)" + base64(kept) + "\""));
    write("quad.glb", glb_of(json_of(q, data.size(), ""), kept, glb_extra));
    std::vector<std::string> out;
    for (const char* f : {"bin.gltf", "uri.gltf", "quad.glb"})
      out.push_back(error_of(R"({"type": "mesh", "file": ")" + std::string(f) + "\"}"));
    return out;
  };
  for (const std::string& e : errors_of({})) EXPECT_EQ(e, "");
  write("good.gltf", json_of({}, 60, R"(, "uri": "quad.bin")"));
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "good.gltf"})")).mesh().triangle_count(), 2u);

  const std::pair<Quad, std::string> refused[] = {
      {{{0, 1, 2, 0, 2, 9}, 4, 0},
       "': mesh 'quad' (primitive 0): index 5 (of 6) refers to vertex 9, but POSITION has 4 vertices (0 to 3)"},
      {{{0, 1, 2, 0, 2}, 4, 0}, "': mesh 'quad' (primitive 0): its 5 indices are not a whole number of triangles"},
      {{{0, 1, 2, 0, 2, 3}, 5, 0},
       "': mesh 'quad' (primitive 0): accessor 1 (5 elements of 12 bytes, 12 apart, from byte 0) runs past the end of "
       "buffer view 1 (48 bytes)"},
      {{{0, 1, 2, 0, 2, 3}, 4, 4}, "': buffer 0 declares 60 bytes, but "},
  };
  for (const auto& [quad, what] : refused) {
    for (const std::string& e : errors_of(quad)) {
      SCOPED_TRACE(what);
      EXPECT_NE(e.find("mesh file '"), std::string::npos) << e;
      EXPECT_NE(e.find(what), std::string::npos) << e;
    }
  }
  // Primitives that are not triangles are read by assimp before they are
  // dropped: one without attributes, or a line strip of one vertex (no
  // buffer: its accessor is all zeros), made it ask for 64 GB (0 - 1 lines).
  const std::pair<std::string, std::string> lines[] = {
      {R"({"mode": 3})", "': mesh 0 (primitive 0) has no attributes"},
      {R"({"mode": 3, "attributes": {"POSITION": 0}})",
       "': mesh 0 (primitive 0): its 1 vertices are too few for a line strip (2 at least)"},
      {R"({"mode": 5, "attributes": {"POSITION": 0}})",
       "': mesh 0 (primitive 0): its 1 vertices are too few for a triangle strip (3 at least)"},
      {R"({"attributes": {"NORMAL": 0}})", "': mesh 0 (primitive 0) has no POSITION attribute"},
      {R"({"mode": 99, "attributes": {"POSITION": 0}})", "': mesh 0 (primitive 0): mode 99 is not a glTF primitive mode"},
  };
  for (const auto& [primitive, what] : lines) {
    SCOPED_TRACE(primitive);
    write("lines.gltf", R"({"asset": {"version": "2.0"}, "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}],
      "accessors": [{"componentType": 5126, "count": 1, "type": "VEC3"}], "meshes": [{"primitives": [)" +
                            primitive + "]}]}");
    const std::string e = error_of(R"({"type": "mesh", "file": "lines.gltf"})");
    EXPECT_NE(e.find("lines.gltf" + what), std::string::npos) << e;
  }

  // Buffer files are read only as far as they are declared, and only if regular.
  for (const auto& [uri, what] : std::vector<std::pair<std::string, std::string>>{
           {"/dev/zero", "buffer 0's file '/dev/zero' is not a regular file"},
           {".", "is not a regular file"},
           {"missing.bin", "missing.bin' does not exist"},
           {"%00.bin", "buffer 0's uri names a NUL character (%00)"}}) {
    SCOPED_TRACE(uri);
    write("uri.gltf", json_of({}, 60, R"(, "uri": ")" + uri + "\""));
    const std::string e = error_of(R"({"type": "mesh", "file": "uri.gltf"})");
    EXPECT_NE(e.find(what), std::string::npos) << e;
  }

  const std::string e = errors_of({}, 100).back();
  EXPECT_NE(e.find("quad.glb': its binary chunk (160 bytes) runs past the end of the file ("),
            std::string::npos) << e;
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
  if (fs::exists(kModels / "invalid/malformed.obj")) {
    const fs::path file = kModels / "invalid/malformed.obj";
    const std::string e = error_of(R"({"type": "mesh", "file": ")" + file.string() + "\"}");
    EXPECT_NE(e.find("cannot read mesh file"), std::string::npos) << e;
    EXPECT_NE(e.find("OBJ: Invalid face index"), std::string::npos) << e;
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
                .find("cannot be a CSG child"),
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

}  // namespace
}  // namespace deflect
