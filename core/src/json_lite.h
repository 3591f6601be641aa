// A small strict JSON reader (RFC 8259) that remembers the line of every value, so the phone
// readers can name the line of a bad field. Internal to lipcart_core.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/status.h"

namespace lipcart::json {

struct Member;

struct Value {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0;
  std::string text;          // kString (UTF-8), and kNumber as written
  std::vector<Value> items;  // kArray
  // kObject, in file order. Not std::pair<std::string, Value>: a pair of an incomplete type is
  // undefined behaviour, and clang 14 (the fuzz build) rejects it.
  std::vector<Member> keys;
  int line = 0;  // 1-based line where the value starts

  // The member named `key` of an object, or nullptr.
  const Value* Find(std::string_view key) const;
};

struct Member {
  std::string key;
  Value value;
};

const char* TypeName(Value::Type type);

// Parses exactly one JSON value (surrounded by optional whitespace). Errors are
// "<source>:<line>: ..." and name what was expected. `first_line` numbers the first line of
// `text` (for JSON lines, where each line is parsed on its own).
Result<Value> Parse(std::string_view text, std::string_view source, int first_line = 1);

// `s` as a JSON string literal, quotes included.
std::string Quote(std::string_view s);

}  // namespace lipcart::json
