// Recursive-descent JSON with line tracking. Strict on purpose: no comments, no trailing
// commas, no NaN, no duplicate keys, so a malformed phone file fails where it is malformed.
#include "json_lite.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>
#include <tuple>

#include "text_util.h"

namespace lipcart::json {
namespace {

constexpr int kMaxDepth = 64;

class Parser {
 public:
  Parser(std::string_view text, std::string_view source, int first_line)
      : s_(text), source_(source), line_(first_line) {}

  Status Document(Value* out) {
    SkipSpace();
    if (pos_ >= s_.size()) return Error("empty input: expected a JSON value");
    LIPCART_RETURN_IF_ERROR(ParseValue(out, 0));
    SkipSpace();
    if (pos_ < s_.size()) return Error("unexpected text after the JSON value: " + Near());
    return Status::Ok();
  }

 private:
  Status Error(const std::string& what) const { return text::LineError(source_, line_, what); }

  std::string Near() const {
    const std::string_view rest = s_.substr(pos_, 12);
    const size_t nl = rest.find('\n');
    // Appending, not "'" + std::string(...), avoids GCC 12's false -Wrestrict warning.
    std::string near = "'";
    near += rest.substr(0, nl);
    near += '\'';
    return near;
  }

  void SkipSpace() {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (c != ' ' && c != '\t' && c != '\r') {
        return;
      }
      ++pos_;
    }
  }

  Status ParseValue(Value* v, int depth) {
    if (depth > kMaxDepth) return Error("JSON nested deeper than 64 levels");
    SkipSpace();
    if (pos_ >= s_.size()) return Error("file ends where a JSON value was expected (truncated?)");
    v->line = line_;
    const char c = s_[pos_];
    if (c == '{') return ParseObject(v, depth);
    if (c == '[') return ParseArray(v, depth);
    if (c == '"') {
      v->type = Value::Type::kString;
      return ParseString(&v->text);
    }
    if (c == '-' || (c >= '0' && c <= '9')) return ParseNumber(v);
    for (const auto& [word, type, b] : {std::tuple{"true", Value::Type::kBool, true},
                                        std::tuple{"false", Value::Type::kBool, false},
                                        std::tuple{"null", Value::Type::kNull, false}}) {
      if (s_.substr(pos_, std::string_view(word).size()) == word) {
        pos_ += std::string_view(word).size();
        v->type = type;
        v->boolean = b;
        return Status::Ok();
      }
    }
    return Error("expected a JSON value, found " + Near());
  }

  Status ParseObject(Value* v, int depth) {
    v->type = Value::Type::kObject;
    ++pos_;
    SkipSpace();
    if (pos_ < s_.size() && s_[pos_] == '}') {
      ++pos_;
      return Status::Ok();
    }
    while (true) {
      SkipSpace();
      if (pos_ >= s_.size()) return Error("file ends inside an object (truncated?)");
      if (s_[pos_] != '"') return Error("expected a quoted key, found " + Near());
      std::string key;
      LIPCART_RETURN_IF_ERROR(ParseString(&key));
      if (v->Find(key)) return Error("key \"" + key + "\" appears twice in one object");
      SkipSpace();
      if (pos_ >= s_.size() || s_[pos_] != ':') return Error("expected ':' after \"" + key + "\"");
      ++pos_;
      Value member;
      LIPCART_RETURN_IF_ERROR(ParseValue(&member, depth + 1));
      v->keys.push_back({std::move(key), std::move(member)});
      SkipSpace();
      if (pos_ >= s_.size()) return Error("file ends inside an object (truncated?)");
      if (s_[pos_] == '}') {
        ++pos_;
        return Status::Ok();
      }
      if (s_[pos_] != ',') return Error("expected ',' or '}' in an object, found " + Near());
      ++pos_;
    }
  }

  Status ParseArray(Value* v, int depth) {
    v->type = Value::Type::kArray;
    ++pos_;
    SkipSpace();
    if (pos_ < s_.size() && s_[pos_] == ']') {
      ++pos_;
      return Status::Ok();
    }
    while (true) {
      Value item;
      LIPCART_RETURN_IF_ERROR(ParseValue(&item, depth + 1));
      v->items.push_back(std::move(item));
      SkipSpace();
      if (pos_ >= s_.size()) return Error("file ends inside an array (truncated?)");
      if (s_[pos_] == ']') {
        ++pos_;
        return Status::Ok();
      }
      if (s_[pos_] != ',') return Error("expected ',' or ']' in an array, found " + Near());
      ++pos_;
    }
  }

  static void AppendUtf8(uint32_t cp, std::string* out) {
    if (cp < 0x80) {
      *out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      *out += static_cast<char>(0xC0 | (cp >> 6));
      *out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      *out += static_cast<char>(0xE0 | (cp >> 12));
      *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      *out += static_cast<char>(0xF0 | (cp >> 18));
      *out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  Status Hex4(uint32_t* out) {
    if (pos_ + 4 > s_.size()) return Error("truncated \\u escape");
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = s_[pos_++];
      v <<= 4;
      if (c >= '0' && c <= '9') {
        v |= static_cast<uint32_t>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        v |= static_cast<uint32_t>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        v |= static_cast<uint32_t>(c - 'A' + 10);
      } else {
        return Error("bad hex digit in \\u escape");
      }
    }
    *out = v;
    return Status::Ok();
  }

  Status ParseString(std::string* out) {
    ++pos_;  // opening quote
    while (true) {
      if (pos_ >= s_.size()) return Error("unterminated string (truncated?)");
      const char c = s_[pos_++];
      if (c == '"') return Status::Ok();
      if (static_cast<unsigned char>(c) < 0x20) {
        return Error("control character inside a string (unterminated string?)");
      }
      if (c != '\\') {
        *out += c;
        continue;
      }
      if (pos_ >= s_.size()) return Error("unterminated string (truncated?)");
      const char e = s_[pos_++];
      switch (e) {
        case '"':
          *out += '"';
          break;
        case '\\':
          *out += '\\';
          break;
        case '/':
          *out += '/';
          break;
        case 'b':
          *out += '\b';
          break;
        case 'f':
          *out += '\f';
          break;
        case 'n':
          *out += '\n';
          break;
        case 'r':
          *out += '\r';
          break;
        case 't':
          *out += '\t';
          break;
        case 'u': {
          uint32_t cp = 0;
          LIPCART_RETURN_IF_ERROR(Hex4(&cp));
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            uint32_t low = 0;
            if (s_.substr(pos_, 2) != "\\u") return Error("lone surrogate in \\u escape");
            pos_ += 2;
            LIPCART_RETURN_IF_ERROR(Hex4(&low));
            if (low < 0xDC00 || low > 0xDFFF) return Error("lone surrogate in \\u escape");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            return Error("lone surrogate in \\u escape");
          }
          AppendUtf8(cp, out);
          break;
        }
        default:
          return Error(std::string("unknown escape '\\") + e + "' in a string");
      }
    }
  }

  Status ParseNumber(Value* v) {
    const size_t start = pos_;
    if (s_[pos_] == '-') ++pos_;
    auto digits = [&] {
      const size_t d = pos_;
      while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
      return pos_ - d;
    };
    const size_t int_start = pos_;
    if (digits() == 0) return Error("malformed number " + std::string(s_.substr(start, 12)));
    if (s_[int_start] == '0' && pos_ - int_start > 1) {
      return Error("number with a leading zero: " + std::string(s_.substr(start, pos_ - start)));
    }
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      if (digits() == 0) return Error("malformed number: no digits after '.'");
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
      if (digits() == 0) return Error("malformed number: no digits in the exponent");
    }
    v->type = Value::Type::kNumber;
    v->text = std::string(s_.substr(start, pos_ - start));
    const auto [ptr, ec] = std::from_chars(s_.data() + start, s_.data() + pos_, v->number);
    if (ec != std::errc() || !std::isfinite(v->number)) {
      return Error("number " + v->text + " is out of range");
    }
    return Status::Ok();
  }

  std::string_view s_;
  std::string_view source_;
  int line_;
  size_t pos_ = 0;
};

}  // namespace

const Value* Value::Find(std::string_view key) const {
  for (const auto& [k, v] : keys) {
    if (k == key) return &v;
  }
  return nullptr;
}

const char* TypeName(Value::Type type) {
  switch (type) {
    case Value::Type::kNull:
      return "null";
    case Value::Type::kBool:
      return "a boolean";
    case Value::Type::kNumber:
      return "a number";
    case Value::Type::kString:
      return "a string";
    case Value::Type::kArray:
      return "an array";
    case Value::Type::kObject:
      return "an object";
  }
  return "?";
}

Result<Value> Parse(std::string_view text, std::string_view source, int first_line) {
  text = text::StripBom(text);
  Value v;
  Parser p(text, source, first_line);
  LIPCART_RETURN_IF_ERROR(p.Document(&v));
  return v;
}

std::string Quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace lipcart::json
