#pragma once
// A parsed scene file that remembers where each value came from, so schema
// checks can say "scene.json:12:9: error: ..." instead of just "bad value".
// Comments (// and /* */) are allowed, since scene files are hand-written.
#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/json/source_loc.h"

namespace deflect {

// Arrays and objects nest at most this deep; deeper text is refused before it is parsed.
inline constexpr int kMaxJsonDepth = 128;

// What messages call a scene read from the standard input ("-").
inline constexpr const char* kStdinName = "<stdin>";

class JsonDocument {
 public:
  // Throws InputError "file:line:col: error: <what nlohmann said>".
  static JsonDocument parse(std::string text, std::string file_name);
  // Throws InputError "file: error: cannot open scene file (reason)".
  // "-" reads the standard input, named kStdinName in messages.
  static JsonDocument load(const std::filesystem::path& path);

  const nlohmann::json& json() const { return json_; }
  // Edits made through this are not tracked: changed values keep the
  // location of what was there before (or of their nearest known parent).
  nlohmann::json& json() { return json_; }
  const std::string& file_name() const { return file_name_; }

  // Where the value at `pointer` ("" = root, "/camera/fov") starts. Unknown
  // pointers (e.g. a key that is absent) report their nearest known parent.
  SourceLoc location(const std::string& pointer) const;
  // Where the member's key starts; falls back to location(pointer) for array
  // elements, the root and anything unknown.
  SourceLoc key_location(const std::string& pointer) const;

  // Applies one "--set PATH=JSON" (e.g. "film/width=64", "/a/0/b=[1,2]").
  // PATH segments are '/'-separated JSON pointer tokens; the leading '/' is
  // optional. The last segment may name a new key of an existing object, or
  // index == size (or "-") to append to an array; everything before it must
  // exist. A value that fails to parse and does not look like JSON is taken
  // as a plain string, so "name=foo" works without shell-quoted quotes.
  // Errors throw InputError located at "--set <assignment>"; the values set
  // are located at "--set PATH" afterwards. `flag` names a flag the
  // assignment stands for (--width), which messages then name instead.
  void apply_override(const std::string& assignment, const std::string& flag = "");

 private:
  // A position plus which text it is in: origins_[0] is the file, later
  // entries are the overrides (whose marks have line 0).
  struct Mark {
    int line = 0;
    int column = 0;
    std::size_t origin = 0;
  };

  SourceLoc to_loc(const Mark& mark) const;
  bool is_array_at(const std::string& pointer) const;
  void forget_subtree(const std::string& pointer);

  nlohmann::json json_;
  std::string file_name_;
  std::vector<std::string> origins_;
  std::map<std::string, Mark> values_;
  std::map<std::string, Mark> keys_;
};

}  // namespace deflect
