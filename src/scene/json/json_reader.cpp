#include "scene/json/json_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "scene/json/did_you_mean.h"
#include "scene/json/input_error.h"
#include "scene/json/pointer.h"

namespace deflect {
namespace {

[[noreturn]] void fail_value(const JsonDocument& doc, const std::string& pointer,
                             const std::string& message) {
  fail_at(doc.location(pointer), display_pointer(pointer) + ": " + message);
}

[[noreturn]] void fail_type(const JsonDocument& doc, const std::string& pointer,
                            const nlohmann::json& value, const std::string& expected) {
  fail_value(doc, pointer, "expected " + expected + ", got " + json_type_phrase(value));
}

double number_of(const JsonDocument& doc, const std::string& pointer, const nlohmann::json& value) {
  if (!value.is_number()) fail_type(doc, pointer, value, "a number");
  const double x = value.get<double>();
  // The parser rejects overflowing literals, but values can also arrive
  // through json() edits; NaN or infinity would poison a render silently.
  if (!std::isfinite(x))
    fail_value(doc, pointer, fmt::format("expected a finite number, got {}", x));
  return x;
}

int integer_of(const JsonDocument& doc, const std::string& pointer, const nlohmann::json& value) {
  if (value.is_number_integer()) {
    // Signed or unsigned storage; compare through the matching wide type.
    const bool fits =
        value.is_number_unsigned()
            ? value.get<unsigned long long>() <= static_cast<unsigned long long>(INT_MAX)
            : (value.get<long long>() >= INT_MIN && value.get<long long>() <= INT_MAX);
    if (!fits) fail_value(doc, pointer, "integer " + value.dump() + " is out of range");
    return value.get<int>();
  }
  const double x = number_of(doc, pointer, value);
  // "64.0" is accepted: JSON has one number type and generators write it.
  if (x != std::floor(x)) fail_value(doc, pointer, "expected an integer, got " + value.dump());
  if (x < INT_MIN || x > INT_MAX)
    fail_value(doc, pointer, "integer " + value.dump() + " is out of range");
  return static_cast<int>(x);
}

template <std::size_t N>
Vec<N> vec_of(const JsonDocument& doc, const std::string& pointer, const nlohmann::json& value) {
  const std::string expected = fmt::format("an array of {} numbers", N);
  if (!value.is_array()) fail_type(doc, pointer, value, expected);
  if (value.size() != N) {
    fail_value(doc, pointer,
               fmt::format("expected {}, got an array of {}", expected, value.size()));
  }
  Vec<N> out;
  for (std::size_t i = 0; i < N; ++i)
    out[i] = number_of(doc, element_pointer(pointer, i), value[i]);
  return out;
}

}  // namespace

std::string json_type_phrase(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::array:
      return "an array";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::binary:
      return "binary data";
    case nlohmann::json::value_t::discarded:
      return "nothing";
    default:
      return "a number";
  }
}

const nlohmann::json& value_at(const JsonDocument& doc, const std::string& pointer) {
  const nlohmann::json::json_pointer ptr(pointer);
  if (doc.json().contains(ptr)) return doc.json().at(ptr);
  // Say what is missing in the terms a reader of the file uses.
  const std::string parent = parent_pointer(pointer);
  const nlohmann::json::json_pointer parent_ptr(parent);
  if (doc.json().contains(parent_ptr) && doc.json().at(parent_ptr).is_object()) {
    fail_value(doc, parent, "missing required key \"" + ptr.back() + "\"");
  }
  if (doc.json().contains(parent_ptr) && doc.json().at(parent_ptr).is_array()) {
    fail_value(doc, pointer,
               fmt::format("index {} out of range (the array has {} elements)", ptr.back(),
                           doc.json().at(parent_ptr).size()));
  }
  fail_value(doc, pointer, "missing");
}

double read_number(const JsonDocument& doc, const std::string& pointer) {
  return number_of(doc, pointer, value_at(doc, pointer));
}
int read_integer(const JsonDocument& doc, const std::string& pointer) {
  return integer_of(doc, pointer, value_at(doc, pointer));
}
bool read_boolean(const JsonDocument& doc, const std::string& pointer) {
  const nlohmann::json& value = value_at(doc, pointer);
  if (!value.is_boolean()) fail_type(doc, pointer, value, "true or false");
  return value.get<bool>();
}
std::string read_string(const JsonDocument& doc, const std::string& pointer) {
  const nlohmann::json& value = value_at(doc, pointer);
  if (!value.is_string()) fail_type(doc, pointer, value, "a string");
  return value.get<std::string>();
}
Vec2 read_vec2(const JsonDocument& doc, const std::string& pointer) {
  return vec_of<2>(doc, pointer, value_at(doc, pointer));
}
Vec3 read_vec3(const JsonDocument& doc, const std::string& pointer) {
  return vec_of<3>(doc, pointer, value_at(doc, pointer));
}
std::size_t read_array_size(const JsonDocument& doc, const std::string& pointer) {
  const nlohmann::json& value = value_at(doc, pointer);
  if (!value.is_array()) fail_type(doc, pointer, value, "an array");
  return value.size();
}

ObjectReader::ObjectReader(const JsonDocument& doc, std::string pointer)
    : doc_(doc), pointer_(std::move(pointer)), object_(&value_at(doc, pointer_)) {
  if (!object_->is_object()) fail_type(doc_, pointer_, *object_, "an object");
}

const nlohmann::json* ObjectReader::lookup(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  const auto it = object_->find(key);
  return it == object_->end() ? nullptr : &*it;
}

const nlohmann::json& ObjectReader::lookup_required(const std::string& key) {
  const nlohmann::json* value = lookup(key);
  if (value == nullptr) {
    // A misspelt key is the likeliest cause: point at it rather than the object.
    for (const auto& [name, unused] : object_->items()) {
      if (std::find(known_.begin(), known_.end(), name) != known_.end()) continue;
      if (closest_match(name, {key})) {
        fail_at(doc_.key_location(child_pointer(pointer_, name)),
                fmt::format("{}: unknown key \"{}\"; did you mean \"{}\"? (\"{}\" is required)",
                            display_pointer(child_pointer(pointer_, name)), name, key, key));
      }
    }
    fail_at(doc_.location(pointer_),
            display_pointer(pointer_) + ": missing required key \"" + key + "\"");
  }
  return *value;
}

bool ObjectReader::has(const std::string& key) { return lookup(key) != nullptr; }

double ObjectReader::number(const std::string& key, double fallback) {
  const nlohmann::json* v = lookup(key);
  return v ? number_of(doc_, child_pointer(pointer_, key), *v) : fallback;
}
double ObjectReader::required_number(const std::string& key) {
  return number_of(doc_, child_pointer(pointer_, key), lookup_required(key));
}
int ObjectReader::integer(const std::string& key, int fallback) {
  const nlohmann::json* v = lookup(key);
  return v ? integer_of(doc_, child_pointer(pointer_, key), *v) : fallback;
}
int ObjectReader::required_integer(const std::string& key) {
  return integer_of(doc_, child_pointer(pointer_, key), lookup_required(key));
}
bool ObjectReader::boolean(const std::string& key, bool fallback) {
  return lookup(key) ? read_boolean(doc_, child_pointer(pointer_, key)) : fallback;
}
bool ObjectReader::required_boolean(const std::string& key) {
  lookup_required(key);
  return read_boolean(doc_, child_pointer(pointer_, key));
}
std::string ObjectReader::string(const std::string& key, const std::string& fallback) {
  return lookup(key) ? read_string(doc_, child_pointer(pointer_, key)) : fallback;
}
std::string ObjectReader::required_string(const std::string& key) {
  lookup_required(key);
  return read_string(doc_, child_pointer(pointer_, key));
}
Vec2 ObjectReader::vec2(const std::string& key, const Vec2& fallback) {
  const nlohmann::json* v = lookup(key);
  return v ? vec_of<2>(doc_, child_pointer(pointer_, key), *v) : fallback;
}
Vec2 ObjectReader::required_vec2(const std::string& key) {
  return vec_of<2>(doc_, child_pointer(pointer_, key), lookup_required(key));
}
Vec3 ObjectReader::vec3(const std::string& key, const Vec3& fallback) {
  const nlohmann::json* v = lookup(key);
  return v ? vec_of<3>(doc_, child_pointer(pointer_, key), *v) : fallback;
}
Vec3 ObjectReader::required_vec3(const std::string& key) {
  return vec_of<3>(doc_, child_pointer(pointer_, key), lookup_required(key));
}
const nlohmann::json* ObjectReader::find(const std::string& key) { return lookup(key); }
const nlohmann::json& ObjectReader::required(const std::string& key) {
  return lookup_required(key);
}
std::string ObjectReader::pointer(const std::string& key) {
  lookup(key);
  return child_pointer(pointer_, key);
}
void ObjectReader::ignore(const std::string& key) { lookup(key); }
void ObjectReader::expect(std::initializer_list<const char*> keys) {
  for (const char* key : keys) lookup(key);
}

SourceLoc ObjectReader::loc(const std::string& key) const {
  return doc_.location(child_pointer(pointer_, key));
}

void ObjectReader::fail(const std::string& key, const std::string& message) const {
  fail_value(doc_, child_pointer(pointer_, key), message);
}

void ObjectReader::finish() const {
  // nlohmann orders members by key, not by position: pick the earliest in
  // the file so the user is told about the first mistake they would see.
  std::optional<std::pair<std::pair<int, int>, std::string>> first;
  for (const auto& [key, value] : object_->items()) {
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    const SourceLoc at = doc_.key_location(child_pointer(pointer_, key));
    const std::pair<int, int> order{at.line > 0 ? at.line : INT_MAX, at.column};
    if (!first || order < first->first) first.emplace(order, key);
  }
  if (!first) return;
  const std::string& key = first->second;
  std::string message = child_pointer(pointer_, key) + ": unknown key \"" + key + "\"";
  if (const auto suggestion = closest_match(key, known_)) {
    message += "; did you mean \"" + *suggestion + "\"?";
  } else if (!known_.empty() && known_.size() <= 12) {
    message += " (known keys:";
    for (std::size_t i = 0; i < known_.size(); ++i) message += (i ? ", " : " ") + known_[i];
    message += ")";
  }
  fail_at(doc_.key_location(child_pointer(pointer_, key)), message);  // an unknown key: the key itself
}

}  // namespace deflect
