#include "scene/json/location_scanner.h"

#include <nlohmann/json.hpp>
#include <vector>

#include "scene/json/pointer.h"

namespace deflect {
namespace {

// A read position that keeps line and column up to date as it moves, so no
// offset-to-line conversion is needed afterwards.
class Cursor {
 public:
  explicit Cursor(std::string_view text) : text_(text) {
    // nlohmann skips a UTF-8 byte order mark; editors do not show it.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  }

  bool done() const { return pos_ >= text_.size(); }
  std::size_t offset() const { return pos_; }
  TextPos pos() const { return pos_now_; }
  char peek(std::size_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
  }

  void advance() {
    if (done()) return;
    const auto c = static_cast<unsigned char>(text_[pos_++]);
    if (c == '\n') {
      ++pos_now_.line;
      pos_now_.column = 1;
    } else if ((c & 0xC0) != 0x80) {
      // Only lead bytes start a new character; continuation bytes do not.
      ++pos_now_.column;
    }
  }

  void skip_space_and_comments() {
    while (!done()) {
      const char c = peek();
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        advance();
      } else if (c == '/' && peek(1) == '/') {
        while (!done() && peek() != '\n') advance();
      } else if (c == '/' && peek(1) == '*') {
        advance();
        advance();
        while (!done() && !(peek() == '*' && peek(1) == '/')) advance();
        advance();
        advance();
      } else {
        return;
      }
    }
  }

  // At an opening quote: moves past the closing one and returns the literal,
  // quotes included. Escapes are skipped whole so "\"" does not end it.
  std::string_view skip_string() {
    const std::size_t start = pos_;
    advance();
    while (!done() && peek() != '"') {
      if (peek() == '\\') advance();
      advance();
    }
    advance();
    return text_.substr(start, pos_ - start);
  }

  // Numbers, true, false, null: everything up to a delimiter.
  void skip_literal() {
    while (!done()) {
      const char c = peek();
      if (c == ',' || c == ']' || c == '}' || c == ' ' || c == '\t' || c == '\n' || c == '\r' ||
          c == '/') {
        return;
      }
      advance();
    }
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  TextPos pos_now_;
};

// A repeated key replaces the earlier value, so positions recorded under the
// earlier one (and its children) must go.
void erase_subtree(std::map<std::string, TextPos>& map, const std::string& pointer) {
  map.erase(pointer);
  const std::string prefix = pointer + "/";
  auto it = map.lower_bound(prefix);
  while (it != map.end() && it->first.compare(0, prefix.size(), prefix) == 0) it = map.erase(it);
}

}  // namespace

ScannedLocations scan_locations(std::string_view text) {
  ScannedLocations out;
  Cursor cur(text);

  struct Frame {
    std::string pointer;
    bool is_object;
    std::size_t next_index;
  };
  std::vector<Frame> stack;  // explicit, so deep nesting cannot overflow the call stack
  enum class Expect { Value, MemberOrClose, Key, CommaOrClose };
  Expect expect = Expect::Value;
  std::string pointer;  // of the value about to be read

  auto start_member = [&] {
    Frame& top = stack.back();
    if (top.is_object) {
      expect = Expect::Key;
    } else {
      pointer = element_pointer(top.pointer, top.next_index++);
      expect = Expect::Value;
    }
  };

  while (true) {
    cur.skip_space_and_comments();
    if (cur.done()) break;
    const char c = cur.peek();
    switch (expect) {
      case Expect::Value:
        out.values[pointer] = cur.pos();
        if (c == '{' || c == '[') {
          cur.advance();
          stack.push_back({pointer, c == '{', 0});
          expect = Expect::MemberOrClose;
        } else {
          if (c == '"') {
            cur.skip_string();
          } else {
            cur.skip_literal();
          }
          expect = Expect::CommaOrClose;
        }
        break;
      case Expect::MemberOrClose:
        if (c == '}' || c == ']') {
          cur.advance();
          stack.pop_back();
          expect = Expect::CommaOrClose;
        } else {
          start_member();
        }
        break;
      case Expect::Key: {
        if (c != '"') return out;
        const TextPos key_pos = cur.pos();
        const std::string_view literal = cur.skip_string();
        std::string key;
        try {
          // Let nlohmann decode escapes (\u00e9, surrogate pairs) so the key
          // matches the one in the parsed document byte for byte.
          key = nlohmann::json::parse(literal).get<std::string>();
        } catch (const nlohmann::json::exception&) {
          return out;
        }
        pointer = child_pointer(stack.back().pointer, key);
        if (const auto earlier = out.keys.find(pointer); earlier != out.keys.end() && !out.repeated_key)
          out.repeated_key = ScannedLocations::Repeat{key, earlier->second, key_pos};
        erase_subtree(out.values, pointer);
        erase_subtree(out.keys, pointer);
        out.keys[pointer] = key_pos;
        cur.skip_space_and_comments();
        if (cur.peek() != ':') return out;
        cur.advance();
        expect = Expect::Value;
        break;
      }
      case Expect::CommaOrClose:
        if (stack.empty()) return out;
        if (c == ',') {
          cur.advance();
          start_member();
        } else if (c == '}' || c == ']') {
          cur.advance();
          stack.pop_back();
        } else {
          return out;
        }
        break;
    }
  }
  return out;
}

TextPos position_at(std::string_view text, std::size_t offset) {
  Cursor cur(text);
  while (!cur.done() && cur.offset() < offset) cur.advance();
  return cur.pos();
}

}  // namespace deflect
