// Files that nest without end: assimp reads Collada elements, glTF JSON and
// node trees recursively, and 10,000 nested Collada <node>s (130 KB) overflowed
// the stack (SIGSEGV); a glTF node shared by two parents, chained 40 deep, made
// assimp copy 2^40 subtrees (5 GB in 20 s). Each is refused naming the file,
// and what nests within reason loads.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "mesh/large_stack.h"
#include "mesh_loader_fixture.h"

namespace deflect::testing_mesh {
namespace {

// One triangle at the node `depth` levels down a chain (each node the child of the one before).
std::string gltf_chain(int depth, const std::string& extra_children = "") {
  std::string nodes;
  for (int i = 0; i < depth; ++i) {
    if (i > 0) nodes += ", ";
    nodes += i + 1 < depth ? fmt::format(R"({{"children": [{}{}]}})", i + 1, i == 0 ? extra_children : "")
                           : std::string(R"({"mesh": 0})");
  }
  // Three float corners (0,0,0), (1,0,0), (0,1,0) in base64.
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [)" + nodes + R"(],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})";
}

std::string collada_nest(int depth) {
  std::string open, close;
  for (int i = 0; i < depth; ++i) open += "<node>", close += "</node>";
  return R"(<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">)"
         R"(<library_visual_scenes><visual_scene id="s">)" + open + close +
         R"(</visual_scene></library_visual_scenes><scene><instance_visual_scene url="#s"/></scene></COLLADA>)";
}

TEST_F(MeshLoader, FilesNestingWithoutEndAreRefused) {
  write("chain.gltf", gltf_chain(3000));
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "chain.gltf"})")).mesh().triangle_count(), 1u)
      << "3,000 levels of nodes are within reason";
  const auto refused = [&](const std::string& name, const std::string& text, const std::string& why) {
    write(name, text);
    const std::string e = error_of(R"({"type": "mesh", "file": ")" + name + R"("})");
    EXPECT_NE(e.find("mesh file '" + (dir_ / name).string() + "': " + why), std::string::npos) << e;
  };
  refused("deep.gltf", gltf_chain(5000), "its node tree is more than 4096 deep");
  refused("deep.dae", collada_nest(10000), "line 1: its elements nest more than 4096 deep");
  refused("arrays.gltf", R"({"asset": {"version": "2.0"}, "x": )" + std::string(100000, '['), "its JSON nests more than 4096 deep");
  // Brackets inside strings are text, not nesting.
  write("strings.gltf", gltf_chain(2).replace(1, 0, R"("extras": ")" + std::string(10000, '[') + R"(", )"));
  EXPECT_EQ(error_of(R"({"type": "mesh", "file": "strings.gltf"})"), "");
  // glTF 2.0 (3.5.2): nodes form disjoint trees.
  refused("shared.gltf", gltf_chain(3, ", 2"), "node 2 is the child of more than one node");
  refused("cycle.gltf", gltf_chain(2).replace(gltf_chain(2).find(R"({"mesh": 0})"), 11, R"({"mesh": 0, "children": [0]})"),
          "node 0 is its own descendant (the nodes form a cycle)");
}

// What no check above knows (other formats' nesting) runs on a stack of
// kImportStackBytes: a recursion far past the main thread's 8 MiB completes.
int deep(int n) {
  volatile char frame[1024];  // kept on the stack: the recursion cannot become a loop
  frame[0] = 1;
  return n == 0 ? 0 : deep(n - 1) + frame[0];
}

TEST(LargeStack, DeepRecursionCompletesAndExceptionsComeBack) {
  int result = 0;
  run_on_large_stack([&] { result = deep(100'000); });  // about 100 MiB of frames
  EXPECT_EQ(result, 100'000);
  EXPECT_THROW(run_on_large_stack([] { throw std::runtime_error("from the thread"); }), std::runtime_error);
}

}  // namespace
}  // namespace deflect::testing_mesh
