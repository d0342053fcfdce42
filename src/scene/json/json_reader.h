#pragma once
// Schema-checking reads from a JsonDocument. Every failure throws InputError
// with the source location and JSON path, e.g.
//   scene.json:4:12: error: /camera/fov: expected a number, got a string
// The reader knows nothing about scenes: callers name the keys they expect
// and finish() rejects the rest, with a spelling suggestion.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/vec.h"
#include "scene/json/json_document.h"
#include "scene/json/source_loc.h"

namespace deflect {

// "a number", "a string", "an array", ... for "expected X, got Y" messages.
std::string json_type_phrase(const nlohmann::json& value);

// Typed reads of the value at a pointer, for values outside any object
// (array elements, the root). The value must exist. Numbers must be finite.
const nlohmann::json& value_at(const JsonDocument& doc, const std::string& pointer);
double read_number(const JsonDocument& doc, const std::string& pointer);
int read_integer(const JsonDocument& doc, const std::string& pointer);
bool read_boolean(const JsonDocument& doc, const std::string& pointer);
std::string read_string(const JsonDocument& doc, const std::string& pointer);
Vec2 read_vec2(const JsonDocument& doc, const std::string& pointer);
Vec3 read_vec3(const JsonDocument& doc, const std::string& pointer);
// Checks the value is an array and returns its length.
std::size_t read_array_size(const JsonDocument& doc, const std::string& pointer);

// Reads the members of one object and remembers which keys were asked for.
// The document must outlive the reader and stay unmodified meanwhile.
class ObjectReader {
 public:
  // Throws unless the value at `pointer` is an object.
  ObjectReader(const JsonDocument& doc, std::string pointer);

  // Every accessor below counts `key` as known, present or not.
  bool has(const std::string& key);
  double number(const std::string& key, double fallback);
  double required_number(const std::string& key);
  int integer(const std::string& key, int fallback);
  int required_integer(const std::string& key);
  bool boolean(const std::string& key, bool fallback);
  bool required_boolean(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  std::string required_string(const std::string& key);
  Vec2 vec2(const std::string& key, const Vec2& fallback);
  Vec2 required_vec2(const std::string& key);
  Vec3 vec3(const std::string& key, const Vec3& fallback);
  Vec3 required_vec3(const std::string& key);
  // The raw member (nullptr when absent), for shapes the typed reads lack.
  const nlohmann::json* find(const std::string& key);
  // Like find() but the key must be present.
  const nlohmann::json& required(const std::string& key);
  // The member's JSON pointer, to read it with another reader.
  std::string pointer(const std::string& key);
  // Marks keys as known without reading them (e.g. a "comment" key).
  void ignore(const std::string& key);
  // Declares keys the caller reads further on, before a required key they
  // resemble: a box's missing "min" must not be blamed on its "max" (taken
  // for a misspelling of "min" while "max" was not yet asked about).
  void expect(std::initializer_list<const char*> keys);

  // Where the key's value is written (a bad value points at the value), or
  // the object when the key is absent.
  SourceLoc loc(const std::string& key) const;
  const std::string& path() const { return pointer_; }
  const JsonDocument& document() const { return doc_; }
  // Throws "<loc of key's value>: error: <path>/<key>: <message>"; for
  // checks the reader cannot express (ranges, enum names, ...).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  // Throws on the first (in document order) key no accessor asked about:
  // "/camera/fvo: unknown key "fvo"; did you mean "fov"?".
  void finish() const;

 private:
  // Records `key` as known and returns the member, or nullptr.
  const nlohmann::json* lookup(const std::string& key);
  const nlohmann::json& lookup_required(const std::string& key);

  const JsonDocument& doc_;
  std::string pointer_;
  const nlohmann::json* object_;
  std::vector<std::string> known_;  // in the order asked, for suggestions
};

}  // namespace deflect
