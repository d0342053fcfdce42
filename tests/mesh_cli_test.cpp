// `deflect bake` end to end: it writes OBJ and PLY that load back; bad usage
// exits 2, bad input exits 1, and neither leaves a file behind or touches an
// earlier output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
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
  ASSERT_EQ(run("bake scene.json -o baked.obj -q").code, 0);
  std::ifstream in(dir_ / "baked.obj");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("\no object_2\n"), std::string::npos);
  EXPECT_EQ(text.find("\no object_1\n"), std::string::npos);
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
  EXPECT_EQ(files(), (std::vector<std::string>{"ball.obj", "scene.json"}));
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
