// What the mesh loader checks in a file before assimp reads it, with files
// written byte by byte here: ASCII and binary PLY and OFF data walked against
// their headers, text encodings assimp cannot read, and glTF 2.0 data walked
// against their JSON. Each broken file is refused, naming the file and what
// is wrong; the same files, whole, load with the triangles written.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "mesh_loader_fixture.h"

namespace deflect {
namespace {

using namespace testing_mesh;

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
  // Triangle strips: assimp kept each strip's last triangle only, without a word.
  write("strips.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                      "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n" +
                          ply_vertices + "4 0 1 3 2\n");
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
      {"strips.ply", "' is a PLY file of triangle strips (element \"tristrips\"), which its reader cannot take whole"},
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
  // A UTF-8 mark: assimp's OBJ reader dropped the first statement ("v ...":
  // every face then named the wrong corners) and its PLY reader refuses the
  // file. Refused, unless the first line is a comment, which it may drop.
  write("bom.obj", "\xEF\xBB\xBF" + square);
  const std::string obj = error_of(R"({"type": "mesh", "file": "bom.obj"})");
  EXPECT_NE(obj.find("starts with a UTF-8 byte-order mark, which assimp's OBJ reader reads as part of the first "
                     "statement, which it then drops; remove the mark"),
            std::string::npos)
      << obj;
  write("bom.ply", "\xEF\xBB\xBFply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                   "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const std::string ply = error_of(R"({"type": "mesh", "file": "bom.ply"})");
  EXPECT_NE(ply.find("assimp's PLY reader does not accept; remove the mark"), std::string::npos) << ply;
  write("commented.obj", "\xEF\xBB\xBF# made by hand\n" + square);
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "commented.obj"})")).mesh().triangle_count(), 3u);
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
      // A name that is not UTF-8 (assimp reads it; the walk must too): the
      // strip without POSITION made assimp ask for 64 GB (found by the fuzzer).
      {"{\"name\": \"\xff\xfe\", \"mode\": 5, \"attributes\": {\"EPOSITION\": 0}}",
       "': mesh 0 (primitive 0) has no POSITION attribute"},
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

// A Collada square, with the index list and the coordinates' array as given.
std::string collada_square(const std::string& p, const std::string& array_count = "12",
                           const std::string& accessor = R"(count="4" stride="3")") {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count=")" + array_count + R"(">-1 -1 0 1 -1 0 1 1 0 -1 1 0</float_array>
      <technique_common><accessor source="#pa" )" + accessor + R"(><param name="X" type="float"/>
        <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <!-- a comment <p>x</p> is not data -->
    <triangles count="2"><input semantic="VERTEX" source="#v" offset="0"/><p>)" + p + R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene>
  </library_visual_scenes><scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

// assimp trusted a Collada file's number lists: a word among the indices
// took minutes and 12 GB, a short float_array was read past its end (stray
// memory as coordinates), a negative index dropped a triangle. Each is
// refused, naming the file and the line; the whole file loads.
TEST_F(MeshLoader, ColladaNumberListsMustHoldWhatTheyDeclare) {
  write("whole.dae", collada_square("0 1 2 0 2 3"));
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "whole.dae"})")).mesh().triangle_count(), 2u);
  write("comma.dae", collada_square("0 1 2 0 2 3").replace(collada_square("").find("-1 -1 0"), 7, "-1,0 -1 0"));
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "comma.dae"})")).mesh().triangle_count(), 2u)
      << "a decimal comma, as assimp reads it";
  // What assimp reads and the check must let through: a '+', a count with
  // blanks, a list with a character reference inside.
  for (const std::string& ok : {collada_square("+0 1 2 0 2 3", " 12 "), collada_square("0&#32;1 2 0 2 3")}) {
    write("ok.dae", ok);
    EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "ok.dae"})")).mesh().triangle_count(), 2u) << ok;
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {collada_square("0 1 2 e 2 3"), "line 9: <p> holds \"e\", which is not an index"},
      {collada_square("0 1 2 0 2 -1"), "line 9: <p> holds \"-1\", which is not an index"},
      {collada_square("0 1 2 0 2 1e9"), "<p> holds \"1e9\""},
      {collada_square("0 1 2 0 2 4"), "<p> holds index 4, but no source of the file has that many elements (the largest has 4)"},
      {collada_square("0 1 2 0 2 3", "9"), "line 4: <float_array id=\"pa\"> declares 9 numbers but holds 12"},
      {collada_square("0 1 2 0 2 3", "twelve"), "has a count of \"twelve\""},
      {collada_square("0 1 2 0 2 3", "12", R"(count="5" stride="3")"),
       "line 5: <accessor> reads 5 elements of 3 numbers from array 'pa', which holds 12"},
      {collada_square("0 1 2 0 2 3", "12", R"(count="4" stride="3" offset="1")"),
       "reads 4 elements of 3 numbers from number 1 from array 'pa'"},
      // Without its count assimp crashed (SIGSEGV).
      {std::regex_replace(collada_square("0 1 2 0 2 3"), std::regex(R"( count="12")"), ""),
       "line 4: <float_array id=\"pa\"> has no count attribute"},
  };
  // A polygon list: 4 corners load; 4,000,000,000 made assimp allocate for them.
  const auto polylist = [](const std::string& vcount) {
    std::string poly = collada_square("0 1 2 3");
    poly = std::regex_replace(poly, std::regex(R"(<triangles count="2">)"), R"(<polylist count="1">)");
    poly = std::regex_replace(poly, std::regex("</triangles>"), "</polylist>");
    return std::regex_replace(poly, std::regex("<p>0"), "<vcount>" + vcount + "</vcount><p>0");
  };
  write("poly.dae", polylist("4"));
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "poly.dae"})")).mesh().triangle_count(), 2u);
  write("bad.dae", polylist("4000000000"));
  EXPECT_NE(error_of(R"({"type": "mesh", "file": "bad.dae"})")
                .find("<vcount> gives a polygon 4000000000 corners, but the file's index lists hold only 4 indices"),
            std::string::npos);
  for (const auto& [text, what] : cases) {
    write("bad.dae", text);
    const std::string e = error_of(R"({"type": "mesh", "file": "bad.dae"})");
    EXPECT_NE(e.find("mesh file '" + (dir_ / "bad.dae").string() + "': " + (what.rfind("line", 0) == 0 ? "" : "line ")),
              std::string::npos) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  }
}

// assimp passed over an OBJ face without corners and over normal and
// texture indices naming no line (making the normal up); every corner must
// name lines the file has, counted from 1 or back from -1.
TEST_F(MeshLoader, ObjFaceCornersMustNameLinesTheFileHas) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\n";
  write("good.obj", head + "f 1/1/1 2//1 -1/-1/-1\nf 1 2 \\\n +3\n");
  EXPECT_EQ(mesh_of(load(R"({"type": "mesh", "file": "good.obj"})")).mesh().triangle_count(), 2u);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "f\n", "line 6: a face without corners (\"f\" alone)"},
      {head + "f 1//1 2//1 3//9\n", "line 6: face corner \"3//9\" names normal 9, but the file has 1 (\"vn\" lines)"},
      {head + "f 1/1 2/5 3/1\n", "face corner \"2/5\" names texture coordinate 5, but the file has 1"},
      {head + "f 1 2 4\n", "names vertex 4, but the file has 3"},
      {"v 0 0 0\nf 1 -2 -1\nv 1 0 0\nv 1 1 0\n", "line 2: face corner \"-2\" names vertex -2, counted back, but only 1 come"},
      {head + "f 1 2 x\n", "face corner \"x\" is not \"v\""},
      {head + "f 1 2 0\n", "face corner \"0\" is not"},
      {head + "f 1 2 3/1/1/1\n", "has more than three indices"},
      {head + "f 1 2 3 # why\n", "line 6: a comment after a face's corners, which assimp cannot read"},
      {head + "f 1 2 +\n", "face corner \"+\" is not"},
  };
  for (const auto& [text, what] : cases) {
    write("bad.obj", text);
    const std::string e = error_of(R"({"type": "mesh", "file": "bad.obj"})");
    EXPECT_NE(e.find("mesh file '" + (dir_ / "bad.obj").string() + "': line "), std::string::npos) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace deflect
