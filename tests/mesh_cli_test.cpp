// `deflect bake` end to end: it writes OBJ and PLY that load back; bad usage
// exits 2, bad input exits 1, and neither leaves a file behind or touches an
// earlier output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "image/png_io.h"
#include "mesh/mesh_import.h"
#include "mesh/mesh_primitives.h"
#include "mesh/mesh_writer.h"

namespace fs = std::filesystem;

namespace deflect {
namespace {

struct Result {
  int code;
  std::string err;
};

class MeshCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("deflect_mesh_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A sphere mesh as an OBJ file next to the scenes, and logs kept outside the folder.
    write_meshes_atomically({{"ball", icosphere({}, 1.0, 2)}}, dir_ / "ball.obj", {"test input"});
    log_ = fs::temp_directory_path() / ("deflect_mesh_cli_" + std::to_string(::getpid()) + ".log");
  }
  void TearDown() override {
    fs::remove_all(dir_);
    fs::remove(log_);
  }

  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  Result run(const std::string& args) {
    const std::string cmd = "cd " + dir_.string() + " && " + DEFLECT_BINARY + " " + args + " >/dev/null 2>" +
                            log_.string();
    const int status = std::system(cmd.c_str());
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
  }
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_, log_;
};

const char* kScene = R"({
  "film": {"width": 64, "height": 48},
  "objects": [{"type": "mesh", "file": "ball.obj"}, {"type": "sphere", "center": [3, 0, 0], "radius": 0.5}],
  "deflectors": [{"center": [1.1, 0, 0], "gravity": [-0.4, 0, 0], "radius": 0.7}]
})";

// Baked objects are named by their place in the file: after a volume and a
// sphere, the mesh is object_2.
TEST_F(MeshCli, BakedObjectsAreNamedByTheirPlaceInTheFile) {
  write("ones.raw", std::string(27, '\1'));
  write("scene.json", R"({"objects": [
      {"type": "volume", "file": "ones.raw", "raw": {"dimensions": [3, 3, 3], "type": "uint8"}},
      {"type": "sphere", "center": [3, 0, 0], "radius": 0.5}, {"type": "mesh", "file": "ball.obj"}]})");
  const auto baked = run("bake scene.json -o baked.obj -q");
  ASSERT_EQ(baked.code, 0);
  std::ifstream in(dir_ / "baked.obj");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("\no object_2\n"), std::string::npos);
  EXPECT_EQ(text.find("\no object_1\n"), std::string::npos);
  // What is not a mesh is not in the file, and the run says so (even with -q: it is a warning).
  EXPECT_NE(baked.err.find("deflect: warning: bake writes meshes only; an object (/objects/1) and a volume left out"),
            std::string::npos)
      << baked.err;
}

TEST_F(MeshCli, BakesObjAndPlyThatLoadBack) {
  write("scene.json", kScene);
  for (const char* out : {"baked.obj", "baked.PLY"}) {
    SCOPED_TRACE(out);
    const Result r = run(std::string("bake scene.json -o ") + out);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("320 -> "), std::string::npos) << r.err;  // the summary: input and output counts
    const TriangleMesh m = import_mesh(dir_ / out);
    EXPECT_GT(m.triangle_count(), 320u);
    // The header says how the file was made: version, command line, scene.
    std::ifstream in(dir_ / out, std::ios::binary);
    std::string head(4096, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    const std::string mark = fs::path(out).extension() == ".obj" ? "# " : "comment ";
    EXPECT_NE(head.find(mark + "deflect " + DEFLECT_VERSION + "\n"), std::string::npos) << head.substr(0, 300);
    EXPECT_NE(head.find(mark + "deflect:command deflect bake scene.json\n"),
              std::string::npos);
    EXPECT_NE(head.find(mark + "deflect:scene {\"deflectors\":"), std::string::npos);
    // Near the origin float holds the positions well within the tolerance: PLY stays float.
    if (mark == "comment ") {
      EXPECT_NE(head.find("property float x\n"), std::string::npos);
    }
  }
  // The baked mesh renders with straight rays.
  write("baked.json", R"({"film": {"width": 32, "height": 24}, "objects": [{"type": "mesh", "file": "baked.obj"}]})");
  EXPECT_EQ(run("render baked.json -o baked.png -q").code, 0);
  EXPECT_EQ(files(), (std::vector<std::string>{"baked.PLY", "baked.json", "baked.obj", "baked.png", "ball.obj",
                                               "scene.json"}));
}

TEST_F(MeshCli, BadUsageExitsTwoAndWritesNothing) {
  write("scene.json", kScene);
  // (Each run starts the binary, which costs a good fraction of a second: few, chosen runs.)
  EXPECT_EQ(run("bake scene.json").code, 2);                                // no -o
  EXPECT_EQ(run("bake scene.json -o out.stl").code, 2);                     // not a bake format
  EXPECT_EQ(run("bake scene.json -o out.obj --max-triangles 0").code, 2);  // no budget
  // The budget's range is 1 to 2^53, said as such ("greater than 0" was said of
  // 2^63 - 1), and 2^53 + 1, which a double rounds to 2^53, is outside it.
  for (const std::string big : {"9223372036854775807", "9007199254740993", "9.007199254740993e15"}) {
    const Result r = run("bake scene.json -o out.obj --max-triangles " + big);
    EXPECT_EQ(r.code, 2) << big;
    EXPECT_NE(r.err.find("--max-triangles: must be from 1 to 9007199254740992 (2^53), got " + big), std::string::npos)
        << r.err;
  }
  EXPECT_EQ(files(), (std::vector<std::string>{"ball.obj", "scene.json"}));
  EXPECT_EQ(run("bake scene.json -o out.obj -q --max-triangles 9007199254740992").code, 0);
  EXPECT_EQ(run("bake scene.json -o out.obj -q --max-triangles 9.007199254740992e15").code, 0);
}

// The vertices of an OBJ ("v x y z ...") or of a binary little-endian PLY,
// read here without the project's code: the header's vertex properties give
// the record's layout.
std::vector<Vec3> obj_vertices(const fs::path& file) {
  std::ifstream in(file);
  std::vector<Vec3> out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("v ", 0) == 0) {
      std::istringstream words(line.substr(2));
      std::string x, y, z;
      words >> x >> y >> z;
      out.push_back({{std::strtod(x.c_str(), nullptr), std::strtod(y.c_str(), nullptr), std::strtod(z.c_str(), nullptr)}});
    }
  return out;
}
std::vector<Vec3> ply_vertices(const fs::path& file, std::string& position_type) {
  std::ifstream in(file, std::ios::binary);
  std::size_t count = 0, record = 0, offset[3] = {0, 0, 0};
  bool in_vertex = false;
  for (std::string line; std::getline(in, line) && line != "end_header";) {
    std::istringstream words(line);
    std::string word, type, name;
    words >> word;
    if (word == "element") {
      std::size_t n = 0;
      words >> name >> n;
      in_vertex = name == "vertex";
      if (in_vertex) count = n;
    }
    if (word != "property" || !in_vertex) continue;
    words >> type >> name;
    const std::size_t size = type == "double" ? 8 : type == "float" ? 4 : type == "uchar" ? 1 : 0;
    EXPECT_NE(size, 0u) << line;
    for (int k = 0; k < 3; ++k)
      if (name == std::string(1, "xyz"[k])) offset[k] = record, position_type = type;
    record += size;
  }
  std::vector<Vec3> out;
  std::string bytes(record, '\0');
  for (std::size_t i = 0; i < count && in.read(bytes.data(), static_cast<std::streamsize>(record)); ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      if (position_type == "double") std::memcpy(&p[k], bytes.data() + offset[k], 8);
      else {
        float f;
        std::memcpy(&f, bytes.data() + offset[k], 4);
        p[k] = f;
      }
    }
    out.push_back(p);
  }
  return out;
}

// The largest distance from a point of `got` to the nearest of `want`, and back.
double mismatch(const std::vector<Vec3>& got, const std::vector<Vec3>& want) {
  const auto one_way = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double worst = 0;
    for (const Vec3& p : a) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec3& q : b) best = std::min(best, length(p - q));
      worst = std::max(worst, best);
    }
    return worst;
  };
  return got.empty() ? std::numeric_limits<double>::infinity() : std::max(one_way(got, want), one_way(want, got));
}

// Far from the origin (x = 1e6, where floats are 0.0625 apart and %.9g keeps
// two decimals) the baked positions keep the digits the tolerance needs: an
// identity bake is the translated mesh to the last bit, in OBJ and PLY, and
// both still load through the project's importer (in float, as assimp reads).
TEST_F(MeshCli, BakedPositionsFarFromTheOriginKeepTheirDigits) {
  // A cube whose corners floats hold exactly, moved by a shift they do not.
  write("cube.obj",
        "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
        "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
        "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 7 3\nf 4 8 7\nf 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n");
  write("far.json", R"({"camera": {"type": "orthographic", "position": [1000000.123456789, 0, 5],
      "look_at": [1000000.123456789, 0, 0], "height": 3}, "tolerance": 0.004,
      "objects": [{"type": "mesh", "file": "cube.obj", "transform": {"translate": [1000000.123456789, 0, 0]}}]})");
  std::vector<Vec3> want;
  for (const double x : {-0.5, 0.5})
    for (const double y : {-0.5, 0.5})
      for (const double z : {-0.5, 0.5}) want.push_back({{x + 1000000.123456789, y, z}});
  ASSERT_EQ(run("bake far.json -o far.obj -q").code, 0);
  EXPECT_LE(mismatch(obj_vertices(dir_ / "far.obj"), want), 1e-9);
  ASSERT_EQ(run("bake far.json -o far.ply -q").code, 0);
  std::string type;
  const std::vector<Vec3> ply = ply_vertices(dir_ / "far.ply", type);
  EXPECT_EQ(ply.size(), obj_vertices(dir_ / "far.obj").size());
  EXPECT_LE(mismatch(ply, want), 1e-9);
  EXPECT_EQ(type, "double");
  for (const char* out : {"far.obj", "far.ply"}) {
    SCOPED_TRACE(out);
    const TriangleMesh m = import_mesh(dir_ / out);
    EXPECT_EQ(m.triangle_count(), 12u);
    EXPECT_LE(mismatch(m.positions, want), 1e6 * 0x1p-24);  // half a float step at 1e6
  }
}

// A PLY header is ASCII: the scene's and the command line's other characters
// are written as JSON's \uXXXX (a pair past U+FFFF), a byte that is no UTF-8
// as '?'. The OBJ keeps them as UTF-8, made valid.
TEST_F(MeshCli, BakedHeadersAreAsciiInPlyAndUtf8InObj) {
  fs::create_directories(dir_ / "dir \xc3\xa9\xf0\x9f\x98\x80");
  fs::copy_file(dir_ / "ball.obj", dir_ / "dir \xc3\xa9\xf0\x9f\x98\x80" / "my mesh.obj");
  // The scene's own name is Latin-1: no UTF-8.
  write("s\xe9.json", R"({"objects": [{"type": "mesh", "file": "dir \u00e9\ud83d\ude00/my mesh.obj"}]})");
  ASSERT_EQ(run("bake 's\xe9.json' -o out.ply -q").code, 0);
  ASSERT_EQ(run("bake 's\xe9.json' -o out.obj -q").code, 0);
  std::ifstream ply_in(dir_ / "out.ply", std::ios::binary);
  const std::string ply((std::istreambuf_iterator<char>(ply_in)), {});
  const std::string header = ply.substr(0, ply.find("end_header\n"));
  ASSERT_NE(header.size(), ply.size());
  EXPECT_TRUE(std::all_of(header.begin(), header.end(), [](char c) { return c >= ' ' ? c < 0x7f : c == '\n'; }))
      << header;
  EXPECT_NE(header.find("\"dir \\u00e9\\ud83d\\ude00/my mesh.obj\""), std::string::npos) << header;
  EXPECT_NE(header.find("comment deflect:command deflect bake 's?.json'\n"), std::string::npos) << header;
  std::ifstream obj_in(dir_ / "out.obj", std::ios::binary);
  const std::string obj((std::istreambuf_iterator<char>(obj_in)), {});
  EXPECT_NE(obj.find("\"dir \xc3\xa9\xf0\x9f\x98\x80/my mesh.obj\""), std::string::npos);
  EXPECT_NE(obj.find("# deflect:command deflect bake 's?.json'\n"), std::string::npos);
  EXPECT_EQ(obj.find('\xe9'), std::string::npos) << "a byte that is no UTF-8";
}

TEST_F(MeshCli, OutputsNeverReplaceTheFilesTheSceneReads) {
  // The mesh itself as the bake's output, by two names, and a texture as the render's.
  write("scene.json", kScene);
  std::ifstream in(dir_ / "ball.obj");
  const std::string ball((std::istreambuf_iterator<char>(in)), {});
  for (const char* out : {"ball.obj", "./ball.obj"}) {
    const Result r = run(std::string("bake scene.json -o ") + out);
    EXPECT_EQ(r.code, 2) << out;
    EXPECT_NE(r.err.find("a file the scene reads; choose another output"), std::string::npos) << r.err;
  }
  write("ball.mtl", "newmtl m\nKd 1 1 1\nmap_Kd skin.png\n");
  write("skin.png", "not really a picture");  // it need not load to be protected
  write("textured.json", R"({"film": {"width": 8, "height": 8}, "objects": [{"type": "mesh", "file": "t.obj"}]})");
  write("t.obj", "mtllib ball.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/1 2/1 3/1\n");
  const Result texture = run("render textured.json -o skin.png -q");
  EXPECT_EQ(texture.code, 2);
  EXPECT_NE(texture.err.find("skin.png', a file the scene reads"), std::string::npos) << texture.err;
  // A textured bake to paint.obj writes paint.mtl beside it: here the material library the mesh reads.
  write_png(Image::blank(1, 1), dir_ / "real.png");
  write("paint.mtl", "newmtl m\nKd 1 1 1\nmap_Kd real.png\n");
  write("painted.json", R"({"film": {"width": 8, "height": 8}, "objects": [{"type": "mesh", "file": "p.obj"}]})");
  write("p.obj", "mtllib paint.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/1 2/1 3/1\n");
  const Result mtl = run("bake painted.json -o paint.obj");
  EXPECT_EQ(mtl.code, 2);
  EXPECT_NE(mtl.err.find("paint.mtl', a file the scene reads"), std::string::npos) << mtl.err;
  std::ifstream library(dir_ / "paint.mtl");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(library)), {}), "newmtl m\nKd 1 1 1\nmap_Kd real.png\n");
  EXPECT_FALSE(fs::exists(dir_ / "paint.obj"));
  std::ifstream again(dir_ / "ball.obj");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(again)), {}), ball);
  std::ifstream skin(dir_ / "skin.png");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(skin)), {}), "not really a picture");
}

TEST_F(MeshCli, BadInputExitsOneAndLeavesEarlierOutputAlone) {
  write("out.obj", "old");
  write("nomesh.json", R"({"objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})");
  write("broken.obj", "v 0 0 0\nf 1 2 3\n");
  write("badmesh.json", R"({"objects": [{"type": "mesh", "file": "broken.obj"}]})");
  const Result none = run("bake nomesh.json -o out.obj");
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.err.find("no meshes"), std::string::npos) << none.err;
  const Result bad = run("bake badmesh.json -o out.obj");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("broken.obj"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("badmesh.json:1:"), std::string::npos) << bad.err;
  EXPECT_EQ(run("bake badmesh.json -o nofolder/out.obj").code, 1);
  // render refuses the broken mesh the same way
  const Result render = run("render badmesh.json -o out.png");
  EXPECT_EQ(render.code, 1);
  EXPECT_NE(render.err.find("broken.obj"), std::string::npos) << render.err;

  std::ifstream in(dir_ / "out.obj");
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "old");
  EXPECT_EQ(files(), (std::vector<std::string>{"badmesh.json", "ball.obj", "broken.obj", "nomesh.json", "out.obj"}));
}

}  // namespace
}  // namespace deflect
