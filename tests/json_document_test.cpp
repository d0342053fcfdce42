// Scene-file JSON layer: source locations, syntax errors, --set overrides,
// spelling suggestions and the schema reader. Expected lines and columns were
// counted by hand in the texts below (column = character, 1-based).
#include "scene/json/json_document.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/json/did_you_mean.h"
#include "scene/json/input_error.h"
#include "scene/json/json_reader.h"
#include "scene/json/location_scanner.h"
#include "scene/scene_loader.h"

namespace deflect {
namespace {

// Line numbers are in the comments; the string is one line per row.
const char* const kScene =
    "{\n"                                                                      // 1
    "  // comment with { brace and \"quote\n"                                  // 2
    "  \"camera\": {\n"                                                        // 3
    "    \"fov\": 40, /* block } comment */ \"name\": \"a \\\"b\\\" {c}\",\n"  // 4
    "    \"position\": [0, 1.5, -3]\n"                                         // 5
    "  },\n"                                                                   // 6
    "  \"objects\": [\n"                                                       // 7
    "    {\"radius\": 2},\n"                                                   // 8
    "    {\"tag\": \"\xC3\xA9\", \"radius\": 3}\n"                             // 9 (é is 2 bytes)
    "  ]\n"                                                                    // 10
    "}\n";                                                                     // 11

std::string where(const SourceLoc& loc) { return loc.str(); }

// Runs `f`, which must throw InputError, and returns the message.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

TEST(JsonDocument, ParsesWithCommentsAndKeepsValues) {
  const JsonDocument doc = JsonDocument::parse(kScene, "s.json");
  EXPECT_EQ(doc.json()["camera"]["fov"], 40);
  EXPECT_EQ(doc.json()["camera"]["name"], "a \"b\" {c}");
  EXPECT_EQ(doc.json()["objects"][1]["radius"], 3);
  EXPECT_EQ(doc.file_name(), "s.json");
}

TEST(JsonDocument, ValueLocations) {
  const JsonDocument doc = JsonDocument::parse(kScene, "s.json");
  EXPECT_EQ(where(doc.location("")), "s.json:1:1");
  EXPECT_EQ(where(doc.location("/camera")), "s.json:3:13");
  EXPECT_EQ(where(doc.location("/camera/fov")), "s.json:4:12");
  EXPECT_EQ(where(doc.location("/camera/name")), "s.json:4:46");
  EXPECT_EQ(where(doc.location("/camera/position")), "s.json:5:17");
  EXPECT_EQ(where(doc.location("/camera/position/0")), "s.json:5:18");
  EXPECT_EQ(where(doc.location("/camera/position/1")), "s.json:5:21");
  EXPECT_EQ(where(doc.location("/camera/position/2")), "s.json:5:26");
  EXPECT_EQ(where(doc.location("/objects")), "s.json:7:14");
  EXPECT_EQ(where(doc.location("/objects/0")), "s.json:8:5");
  EXPECT_EQ(where(doc.location("/objects/0/radius")), "s.json:8:16");
  EXPECT_EQ(where(doc.location("/objects/1")), "s.json:9:5");
  EXPECT_EQ(where(doc.location("/objects/1/tag")), "s.json:9:13");
  EXPECT_EQ(where(doc.location("/objects/1/radius")), "s.json:9:28");
}

TEST(JsonDocument, KeyLocations) {
  const JsonDocument doc = JsonDocument::parse(kScene, "s.json");
  EXPECT_EQ(where(doc.key_location("/camera")), "s.json:3:3");
  EXPECT_EQ(where(doc.key_location("/camera/fov")), "s.json:4:5");
  EXPECT_EQ(where(doc.key_location("/camera/name")), "s.json:4:38");
  EXPECT_EQ(where(doc.key_location("/camera/position")), "s.json:5:5");
  EXPECT_EQ(where(doc.key_location("/objects")), "s.json:7:3");
  EXPECT_EQ(where(doc.key_location("/objects/1/radius")), "s.json:9:18");
  // Array elements have no key: their own position.
  EXPECT_EQ(where(doc.key_location("/objects/0")), "s.json:8:5");
}

TEST(JsonDocument, UnknownPointersFallBackToNearestParent) {
  const JsonDocument doc = JsonDocument::parse(kScene, "s.json");
  EXPECT_EQ(where(doc.location("/camera/aperture")), "s.json:3:13");
  EXPECT_EQ(where(doc.key_location("/camera/aperture")), "s.json:3:13");
  EXPECT_EQ(where(doc.location("/nothing/at/all")), "s.json:1:1");
}

TEST(JsonDocument, EscapedKeysAndDuplicates) {
  // Line 2: `  "a/b~": 1,` -> key at col 3, value at col 11.
  const JsonDocument doc = JsonDocument::parse("{\n  \"a/b~\": 1,\n  \"d\": [7]\n}", "e.json");
  EXPECT_EQ(where(doc.key_location("/a~1b~0")), "e.json:2:3");
  EXPECT_EQ(where(doc.location("/a~1b~0")), "e.json:2:11");
  // Line 3: `  "d": {"x": 1}, "d": [7]`: the scanner keeps the second "d" (key col
  // 18, value col 23), as nlohmann does, and notes the repeat...
  const std::string twice = "{\n  \"a/b~\": 1,\n  \"d\": {\"x\": 1}, \"d\": [7]\n}";
  const ScannedLocations scanned = scan_locations(twice);
  EXPECT_EQ(scanned.keys.at("/d").column, 18);
  EXPECT_EQ(scanned.values.at("/d").column, 23);
  EXPECT_EQ(scanned.values.count("/d/x"), 0u) << "belonged to the discarded first value";
  ASSERT_TRUE(scanned.repeated_key);
  EXPECT_EQ(scanned.repeated_key->key, "d");
  // ...and a scene with it is refused at the second key, naming the first.
  EXPECT_EQ(error_of([&] { JsonDocument::parse(twice, "e.json"); }),
            "e.json:3:18: error: key \"d\" appears twice in one object (first at line 3, column 3); give each key once");
  // The same key in different objects is no repeat.
  EXPECT_NO_THROW(JsonDocument::parse(R"({"a": {"x": 1}, "b": {"x": 2}})", "f.json"));
}

TEST(JsonDocument, SourceLocStr) {
  EXPECT_EQ((SourceLoc{"f.json", 3, 7}.str()), "f.json:3:7");
  EXPECT_EQ((SourceLoc{"--set a/b", 0, 0}.str()), "--set a/b");
}

TEST(JsonDocument, SyntaxErrorsGiveLineAndColumn) {
  // Missing comma: nlohmann stops after reading the whole string "b", so the
  // last character read is its closing quote, line 3 column 5.
  EXPECT_EQ(error_of([] {
              JsonDocument::parse("{\n  \"a\": 1\n  \"b\": 2\n}", "x.json");
            }).rfind("x.json:3:5: error: syntax error while parsing object", 0),
            0u);
  // Invalid literal: fails on the newline after "tru", line 3 column 11.
  EXPECT_EQ(error_of([] {
              JsonDocument::parse("{\n  \"a\": 1,\n  \"b\": tru\n}", "x.json");
            }).rfind("x.json:3:11: error: syntax error while parsing value - invalid literal", 0),
            0u);
  // A trailing comma says what is wrong with it, at the bracket.
  const std::string trailing = error_of([] { JsonDocument::parse("{\"a\": [1, 2, ],\n \"b\": 1,\n}", "x.json"); });
  EXPECT_EQ(trailing.rfind("x.json:1:14: error: ", 0), 0u) << trailing;
  EXPECT_NE(trailing.find("(JSON allows no comma before a closing bracket)"), std::string::npos) << trailing;
  const std::string object = error_of([] { JsonDocument::parse("{\"a\": 1,\n}", "x.json"); });
  EXPECT_EQ(object.rfind("x.json:2:1: error: ", 0), 0u) << object;
  EXPECT_NE(object.find("(JSON allows no comma before a closing bracket)"), std::string::npos) << object;
  // An overflowing number points at its first character.
  EXPECT_EQ(error_of([] { JsonDocument::parse("{\"x\": 1e999}", "x.json"); }),
            "x.json:1:7: error: number overflow parsing '1e999'");
  EXPECT_EQ(error_of([] { JsonDocument::parse("", "x.json"); }).rfind("x.json:1:1: error: ", 0),
            0u);
  // Unterminated comment.
  EXPECT_NE(error_of([] { JsonDocument::parse("{ /* no end", "x.json"); }).find("x.json:1:"),
            std::string::npos);
  // A pointer's '~' escapes only 0 and 1 (RFC 6901).
  EXPECT_EQ(error_of([] { JsonDocument::parse("{}", "x.json").apply_override("camera/~2=1"); }),
            "--set camera/~2=1: error: 'camera/~2': '~' must be followed by 0 (for a ~ in a key) or 1 (for a /)");
  // The reader stopped at a NUL as at the end: what followed it was never read.
  EXPECT_EQ(error_of([] { JsonDocument::parse(std::string("{}\n \0garbage", 12), "x.json"); }),
            "x.json:2:2: error: a NUL byte: a scene is JSON text");
}

TEST(JsonDocument, LoadReadsFileAndReportsMissingFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("deflect_json_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "scene.json";
  std::ofstream(file) << "{\n  \"a\": 5\n}\n";
  const JsonDocument doc = JsonDocument::load(file);
  EXPECT_EQ(doc.json()["a"], 5);
  EXPECT_EQ(where(doc.location("/a")), file.string() + ":2:8");

  const auto missing = dir / "missing.json";
  EXPECT_EQ(error_of([&] { JsonDocument::load(missing); }),
            missing.string() + ": error: cannot open scene file (No such file or directory)");
  EXPECT_EQ(error_of([&] { JsonDocument::load(dir); }),
            dir.string() + ": error: cannot open scene file (it is a folder)");
  std::filesystem::remove_all(dir);
}

const char* const kDeflectors =
    "{\"deflectors\": [{\"gravity\": [0, 1, 0]}, {\"gravity\": [1, 0, 0]}],\n"
    " \"film\": {\"width\": 32, \"height\": 16}}";

TEST(JsonDocument, NestingDeeperThanTheLimitIsRefusedWhereItGoesTooDeep) {
  const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(JsonDocument::parse(ok, "x.json"));
  // One level more (the 128th "[" inside the object, line 2 column 7 + 127);
  // brackets inside strings and comments do not count.
  const std::string deep = "{\"s\": \"[[[\", // [[[\n \"a\": " + std::string(kMaxJsonDepth, '[') + "]}";
  EXPECT_EQ(error_of([&] { JsonDocument::parse(deep, "x.json"); }),
            "x.json:2:" + std::to_string(7 + kMaxJsonDepth - 1) + ": error: nested deeper than " +
                std::to_string(kMaxJsonDepth) + " levels (the limit on JSON nesting)");
  // A million levels fail fast instead of overflowing the stack.
  EXPECT_NE(error_of([] { JsonDocument::parse(std::string(1'000'000, '['), "x.json"); }).find("nested deeper"),
            std::string::npos);
  JsonDocument doc = JsonDocument::parse("{}", "x.json");
  EXPECT_NE(error_of([&] { doc.apply_override("a=" + std::string(100'000, '[')); }).find("value nested deeper"),
            std::string::npos);
}

TEST(JsonOverride, SetsNestedValueAndLocatesIt) {
  JsonDocument doc = JsonDocument::parse(kDeflectors, "d.json");
  doc.apply_override("deflectors/0/gravity=[0,0.3,0]");
  EXPECT_EQ(doc.json()["deflectors"][0]["gravity"], nlohmann::json::parse("[0,0.3,0]"));
  EXPECT_EQ(where(doc.location("/deflectors/0/gravity")), "--set deflectors/0/gravity");
  EXPECT_EQ(where(doc.location("/deflectors/0/gravity/1")), "--set deflectors/0/gravity");
  EXPECT_EQ(where(doc.key_location("/deflectors/0/gravity")), "--set deflectors/0/gravity");
  // Untouched neighbours keep their file positions.
  EXPECT_EQ(where(doc.location("/deflectors/1/gravity")), "d.json:1:53");

  doc.apply_override("/film/width=64");
  EXPECT_EQ(doc.json()["film"]["width"], 64);
  EXPECT_EQ(where(doc.location("/film/width")), "--set /film/width");
  EXPECT_EQ(where(doc.location("/film/height")), "d.json:2:34");
  // An assignment standing for a flag (--height 48) is located at the flag.
  doc.apply_override("film/height=48", "--height 48");
  EXPECT_EQ(where(doc.location("/film/height")), "--height 48");
}

// An array of the file with an element set on the command line: a problem
// with the array as a whole (the fold-over bound, a centre out of range) is
// named at the override, the last one; its other elements, and objects with
// members set, keep the file's positions.
TEST(JsonOverride, AnArrayWithAnElementSetIsLocatedAtTheOverride) {
  JsonDocument doc = JsonDocument::parse(kDeflectors, "d.json");
  const std::string object = where(doc.location("/deflectors/1"));
  const std::string first = where(doc.location("/deflectors/1/gravity/0"));
  doc.apply_override("deflectors/1/gravity/1=0.9");
  EXPECT_EQ(where(doc.location("/deflectors/1/gravity")), "--set deflectors/1/gravity/1");
  EXPECT_EQ(where(doc.location("/deflectors/1/gravity/1")), "--set deflectors/1/gravity/1");
  EXPECT_EQ(where(doc.location("/deflectors/1/gravity/0")), first);
  EXPECT_EQ(where(doc.location("/deflectors/1")), object);
  doc.apply_override("deflectors/1/gravity/2=0.1");
  EXPECT_EQ(where(doc.location("/deflectors/1/gravity")), "--set deflectors/1/gravity/2");
}

TEST(JsonOverride, NewKeysAppendsAndPlainStrings) {
  JsonDocument doc = JsonDocument::parse(kDeflectors, "d.json");
  doc.apply_override("film/name=foo");
  EXPECT_EQ(doc.json()["film"]["name"], "foo");
  doc.apply_override("film/label=\"quoted\"");
  EXPECT_EQ(doc.json()["film"]["label"], "quoted");
  doc.apply_override("film/flag=true");
  EXPECT_EQ(doc.json()["film"]["flag"], true);
  doc.apply_override("deflectors/2={\"gravity\": [0, 0, 1]}");
  doc.apply_override("deflectors/-={}");
  ASSERT_EQ(doc.json()["deflectors"].size(), 4u);
  EXPECT_EQ(doc.json()["deflectors"][2]["gravity"][2], 1);
  EXPECT_EQ(where(doc.location("/deflectors/2/gravity")), "--set deflectors/2");
}

TEST(JsonOverride, Errors) {
  JsonDocument doc = JsonDocument::parse(kDeflectors, "d.json");
  EXPECT_EQ(error_of([&] { doc.apply_override("deflectors/9/gravity=[0]"); }),
            "--set deflectors/9/gravity=[0]: error: deflectors/9: index 9 out of range "
            "(the array has 2 elements)");
  EXPECT_EQ(error_of([&] { doc.apply_override("deflectors/3=[0]"); }),
            "--set deflectors/3=[0]: error: deflectors/3: index 3 out of range "
            "(the array has 2 elements; 2 appends)");
  EXPECT_EQ(error_of([&] { doc.apply_override("film/widht/x=1"); }),
            "--set film/widht/x=1: error: film/widht: no such key; did you mean \"width\"?");
  EXPECT_EQ(error_of([&] { doc.apply_override("film/width/x=1"); }),
            "--set film/width/x=1: error: film/width/x: film/width is a number, which has no "
            "members");
  EXPECT_EQ(error_of([&] { doc.apply_override("deflectors/first/gravity=1"); }),
            "--set deflectors/first/gravity=1: error: deflectors/first: expected an array "
            "index, got \"first\"");
  EXPECT_EQ(error_of([&] { doc.apply_override("film/width"); }),
            "--set film/width: error: expected PATH=JSON (no '=' found)");
  EXPECT_EQ(error_of([&] { doc.apply_override("=3"); }),
            "--set =3: error: missing path before '='");
  EXPECT_EQ(error_of([&] { doc.apply_override("film//width=3"); }),
            "--set film//width=3: error: 'film//width': empty path segment");
  EXPECT_EQ(error_of([&] {
              doc.apply_override("film/background=[1,2");
            }).rfind("--set film/background=[1,2: error: film/background: invalid JSON value: ", 0),
            0u);
  // What looks like JSON but is not: perhaps text, which then needs quotes.
  EXPECT_NE(error_of([&] { doc.apply_override("objects/0/file=../a.obj"); })
                .find("; if it is text, quote it: --set 'objects/0/file=\"...\"'"),
            std::string::npos);
  // Nothing above changed the document.
  EXPECT_EQ(doc.json(), JsonDocument::parse(kDeflectors, "d.json").json());
}

TEST(DidYouMean, Distances) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("ab", "ba"), 1u);   // one swap
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);  // restricted: no edits inside a swap
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("Radius", "radius"), 0u);
}

TEST(DidYouMean, Suggestions) {
  const std::vector<std::string> keys{"position", "radius", "fov", "up"};
  EXPECT_EQ(closest_match("raduis", keys), "radius");
  EXPECT_EQ(closest_match("fvo", keys), "fov");
  EXPECT_EQ(closest_match("postion", keys), "position");
  EXPECT_EQ(closest_match("RADIUS", keys), "radius");
  EXPECT_EQ(closest_match("colour", keys), std::nullopt);
  EXPECT_EQ(closest_match("x", keys), std::nullopt);
  EXPECT_EQ(closest_match("anything", {}), std::nullopt);
}

// Line 2: `  "camera": {` (object at col 13); line 3: `    "fvo": 40,` (key col 5);
// line 4: `    "position": [0, 0, "5"],` ("5" at col 24);
// line 5: `    "width": 2.5, "height": 64.0, "on": 1, "title": 7` (2.5 at col 14,
// 1 at col 41).
const char* const kCamera =
    "{\n"
    "  \"camera\": {\n"
    "    \"fvo\": 40,\n"
    "    \"position\": [0, 0, \"5\"],\n"
    "    \"width\": 2.5, \"height\": 64.0, \"on\": 1, \"title\": 7\n"
    "  },\n"
    "  \"list\": [1, 2]\n"
    "}\n";

TEST(JsonReader, TypeErrorsCarryLocationAndPath) {
  const JsonDocument doc = JsonDocument::parse(kCamera, "c.json");
  ObjectReader cam(doc, "/camera");
  EXPECT_EQ(cam.number("fov", 30.0), 30.0);
  EXPECT_EQ(error_of([&] { cam.required_vec3("position"); }),
            "c.json:4:24: error: /camera/position/2: expected a number, got a string");
  EXPECT_EQ(error_of([&] { cam.vec2("position", {}); }),
            "c.json:4:17: error: /camera/position: expected an array of 2 numbers, got an array "
            "of 3");
  EXPECT_EQ(error_of([&] { cam.integer("width", 1); }),
            "c.json:5:14: error: /camera/width: expected an integer, got 2.5");
  EXPECT_EQ(cam.integer("height", 1), 64);
  EXPECT_EQ(error_of([&] { cam.boolean("on", false); }),
            "c.json:5:41: error: /camera/on: expected true or false, got a number");
  EXPECT_NE(error_of([&] {
              cam.string("title", "");
            }).find("/camera/title: expected a string, got a number"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { ObjectReader(doc, "/list"); }),
            "c.json:7:11: error: /list: expected an object, got an array");
}

TEST(JsonReader, MissingRequiredKey) {
  const JsonDocument doc = JsonDocument::parse(kCamera, "c.json");
  ObjectReader cam(doc, "/camera");
  EXPECT_EQ(error_of([&] { cam.required_number("aperture"); }),
            "c.json:2:13: error: /camera: missing required key \"aperture\"");
  EXPECT_EQ(error_of([&] { ObjectReader(doc, "/film"); }),
            "c.json:1:1: error: /: missing required key \"film\"");
  EXPECT_EQ(error_of([&] { read_number(doc, "/list/2"); }),
            "c.json:7:11: error: /list/2: index 2 out of range (the array has 2 elements)");
  ObjectReader root(doc, "");
  EXPECT_EQ(error_of([&] { root.required("film"); }),
            "c.json:1:1: error: /: missing required key \"film\"");
}

// A required key that is missing is not blamed on a sibling the object may
// hold (a box's "max" looks like a misspelt "min" before "max" is read), and
// a key that is truly unknown is still found.
TEST(JsonReader, AMissingRequiredKeyIsNotBlamedOnAValidSibling) {
  const auto scene_error = [](const std::string& object) {
    return error_of([&] { (void)load_scene_text("{\"objects\": [" + object + "]}", "s.json", ".", {}); });
  };
  EXPECT_EQ(scene_error(R"({"type": "box", "max": [1, 1, 1]})"),
            "s.json:1:14: error: /objects/0: missing required key \"min\"");
  EXPECT_EQ(scene_error(R"({"type": "box", "min": [0, 0, 0]})"),
            "s.json:1:14: error: /objects/0: missing required key \"max\"");
  EXPECT_EQ(scene_error(R"({"type": "torus", "minor_radius": 0.2, "foo": 1})"),
            "s.json:1:14: error: /objects/0: missing required key \"major_radius\"");
  EXPECT_EQ(scene_error(R"({"type": "quadric", "coefficients": [1, 1, 1, 0, 0, 0, 0, 0, 0, -1], "clip": {"max": [1, 1, 1]}})"),
            "s.json:1:91: error: /objects/0/clip: missing required key \"min\"");
  // A misspelling is still named as one.
  EXPECT_EQ(scene_error(R"({"type": "box", "mni": [0, 0, 0], "max": [1, 1, 1]})"),
            "s.json:1:30: error: /objects/0/mni: unknown key \"mni\"; did you mean \"min\"? (\"min\" is required)");
  EXPECT_EQ(scene_error(R"({"type": "torus", "major_radius": 1, "minor_radius": 0.2, "foo": 1})")
                .rfind("s.json:1:72: error: /objects/0/foo: unknown key \"foo\" (known keys: ", 0),
            0u);
}

TEST(JsonReader, FinishReportsFirstUnknownKeyWithSuggestion) {
  const JsonDocument doc = JsonDocument::parse(kCamera, "c.json");
  ObjectReader cam(doc, "/camera");
  cam.number("fov", 40);
  cam.has("position");
  cam.ignore("width");
  cam.ignore("height");
  cam.ignore("on");
  cam.ignore("title");
  EXPECT_EQ(error_of([&] { cam.finish(); }),
            "c.json:3:5: error: /camera/fvo: unknown key \"fvo\"; did you mean \"fov\"?");
  cam.ignore("fvo");
  EXPECT_NO_THROW(cam.finish());
}

TEST(JsonReader, FinishUsesDocumentOrderAndListsKnownKeys) {
  // "zeta" comes first in the file although nlohmann sorts it last.
  const JsonDocument doc = JsonDocument::parse("{\"zeta\": 1,\n \"alpha\": 2}", "o.json");
  ObjectReader obj(doc, "");
  obj.number("width", 1);
  obj.number("height", 1);
  EXPECT_EQ(error_of([&] { obj.finish(); }),
            "o.json:1:2: error: /zeta: unknown key \"zeta\" (known keys: width, height)");
}

TEST(JsonReader, ValuesAndNonFiniteNumbers) {
  JsonDocument doc = JsonDocument::parse(
      "{\"p\": [1, 2.5, -3], \"uv\": [0.5, 1], \"n\": 4, \"s\": \"hi\", \"b\": true}", "v.json");
  {
    ObjectReader obj(doc, "");
    EXPECT_EQ(obj.required_vec3("p"), (Vec3{{1, 2.5, -3}}));
    EXPECT_EQ(obj.vec2("uv", {}), (Vec2{{0.5, 1}}));
    EXPECT_EQ(obj.required_integer("n"), 4);
    EXPECT_EQ(obj.string("s", ""), "hi");
    EXPECT_TRUE(obj.boolean("b", false));
    EXPECT_EQ(obj.pointer("p"), "/p");
    EXPECT_EQ(where(obj.loc("uv")), "v.json:1:27");  // its value: a bad value points there
    EXPECT_NO_THROW(obj.finish());
  }
  EXPECT_EQ(read_array_size(doc, "/p"), 3u);
  EXPECT_EQ(read_number(doc, "/p/1"), 2.5);
  // Values edited in through json() are still checked for finiteness.
  doc.json()["p"][1] = std::numeric_limits<double>::infinity();
  doc.json()["n"] = std::nan("");
  ObjectReader obj(doc, "");
  EXPECT_EQ(error_of([&] { obj.required_vec3("p"); }),
            "v.json:1:11: error: /p/1: expected a finite number, got inf");
  EXPECT_EQ(error_of([&] { obj.number("n", 0); }),
            "v.json:1:42: error: /n: expected a finite number, got nan");
}

}  // namespace
}  // namespace deflect
