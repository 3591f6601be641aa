// Praat TextGrid reader for the long ("xmin = 0") and short (values only) text forms. Both
// forms carry the same sequence of values, so the file is first reduced to a list of
// numbers, strings and <flags>, each with its line, and then read in the order Praat writes
// it. UTF-16 files (older Praat versions wrote them for non-ASCII text) are converted.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "lipcart/labels.h"
#include "text_util.h"

namespace lipcart {
namespace {

Status Error(std::string_view source, int line, const std::string& what) {
  return text::LineError(source, line, what);
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.7g s", s);
  return buf;
}

void AppendUtf8(uint32_t cp, std::string* out) {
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

// Converts UTF-16 bytes (after the BOM) to UTF-8; false on odd length or a lone surrogate.
bool Utf16ToUtf8(std::string_view bytes, bool big_endian, std::string* out) {
  if (bytes.size() % 2 != 0) return false;
  auto unit = [&](size_t i) -> uint32_t {
    const auto a = static_cast<unsigned char>(bytes[i]);
    const auto b = static_cast<unsigned char>(bytes[i + 1]);
    return big_endian ? (a << 8 | b) : (b << 8 | a);
  };
  out->reserve(bytes.size() / 2);
  for (size_t i = 0; i < bytes.size(); i += 2) {
    uint32_t cp = unit(i);
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      if (i + 2 >= bytes.size()) return false;
      const uint32_t low = unit(i + 2);
      if (low < 0xDC00 || low > 0xDFFF) return false;
      cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
      i += 2;
    } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
      return false;
    }
    AppendUtf8(cp, out);
  }
  return true;
}

enum class Kind { kNumber, kString, kFlag, kBad };

struct Value {
  Kind kind;
  std::string text;  // string contents (quotes removed, "" unescaped) or the raw word
  double number = 0;
  int line = 0;
};

struct Lexed {
  std::vector<std::string> header;  // the first two strings: file type and object class
  std::vector<Value> values;        // everything after them
  int last_line = 1;                // the last line with a token, for end-of-file errors
};

bool ParseNumber(std::string_view word, double* out) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), *out);
  return !word.empty() && ec == std::errc() && ptr == word.data() + word.size() &&
         std::isfinite(*out);
}

// Splits the text into strings, '=' signs and bare words. In the long form only the word
// right after an '=' is a value (so "item [1]:" and "intervals:" are skipped); in the short
// form every bare word is a value. '!' starts a comment, as in Praat.
Status Lex(std::string_view text, std::string_view source, Lexed* lexed) {
  struct Raw {
    Kind kind;
    std::string text;
    int line;
    bool after_equals;
  };
  std::vector<Raw> raw;
  bool any_equals_after_header = false;
  int line = 1;
  bool equals_pending = false;  // an '=' was the last token on this line
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      equals_pending = false;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else if (c == '!') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '=') {
      equals_pending = true;
      if (lexed->header.size() >= 2) any_equals_after_header = true;
      ++i;
    } else if (c == '"') {
      const int start_line = line;
      std::string s;
      ++i;
      while (true) {
        if (i >= text.size()) return Error(source, start_line, "unterminated string");
        if (text[i] == '"') {
          if (i + 1 < text.size() && text[i + 1] == '"') {
            s += '"';  // "" is an escaped quote
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        if (text[i] == '\n') ++line;
        s += text[i++];
      }
      lexed->last_line = line;
      if (lexed->header.size() < 2) {
        lexed->header.push_back(std::move(s));
      } else {
        raw.push_back({Kind::kString, std::move(s), start_line, false});
      }
      equals_pending = false;
    } else {
      const size_t start = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r' &&
             text[i] != '\n' && text[i] != '=' && text[i] != '"') {
        ++i;
      }
      lexed->last_line = line;
      if (lexed->header.size() >= 2) {
        raw.push_back(
            {Kind::kBad, std::string(text.substr(start, i - start)), line, equals_pending});
      }
      equals_pending = false;
    }
  }
  for (Raw& r : raw) {
    Value v{r.kind, std::move(r.text), 0, r.line};
    if (v.kind == Kind::kBad) {
      if (v.text.size() >= 2 && v.text.front() == '<' && v.text.back() == '>') {
        v.kind = Kind::kFlag;
      } else if (any_equals_after_header && !r.after_equals) {
        continue;  // a long-form name such as "xmin", "item [1]:" or "intervals:"
      } else if (ParseNumber(v.text, &v.number)) {
        v.kind = Kind::kNumber;
      }
    }
    lexed->values.push_back(std::move(v));
  }
  return Status::Ok();
}

// Reads values in order, with errors that name the line and what was expected.
class ValueReader {
 public:
  ValueReader(const Lexed& lexed, std::string_view source) : lexed_(lexed), source_(source) {}

  Status Next(Kind kind, const std::string& what, const Value** out) {
    if (pos_ >= lexed_.values.size()) {
      return Error(source_, lexed_.last_line, "file ends where " + what + " was expected");
    }
    const Value& v = lexed_.values[pos_];
    if (v.kind != kind) {
      const char* expected = kind == Kind::kNumber ? "a number" : "a quoted string";
      const std::string found = v.kind == Kind::kString ? "\"" + v.text + "\"" : v.text;
      return Error(source_, v.line, "expected " + what + " (" + expected + "), found " + found);
    }
    ++pos_;
    *out = &v;
    return Status::Ok();
  }
  Status Count(const std::string& what, int64_t* out) {
    const Value* v = nullptr;
    LIPCART_RETURN_IF_ERROR(Next(Kind::kNumber, what, &v));
    if (v->number < 0 || v->number != std::floor(v->number) ||
        v->number > static_cast<double>(lexed_.values.size())) {
      return Error(source_, v->line, what + " " + v->text + " is not a plausible count");
    }
    *out = static_cast<int64_t>(v->number);
    return Status::Ok();
  }
  const Value* Peek() const { return pos_ < lexed_.values.size() ? &lexed_.values[pos_] : nullptr; }
  void Skip() { ++pos_; }

 private:
  const Lexed& lexed_;
  std::string_view source_;
  size_t pos_ = 0;
};

struct Interval {
  double xmin = 0, xmax = 0;
  std::string text;
  int line = 0;
};

struct Tier {
  std::string name;
  int line = 0;
  std::vector<Interval> intervals;
};

bool IsPhoneTierName(std::string name) {
  for (char& c : name) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return name == "phones" || name == "phone" || name == "phonemes" || name == "segments" ||
         name == "phon";
}

Status ReadTiers(const Lexed& lexed, std::string_view source, std::vector<Tier>* tiers,
                 int* size_line) {
  ValueReader r(lexed, source);
  const Value* v = nullptr;
  LIPCART_RETURN_IF_ERROR(r.Next(Kind::kNumber, "the TextGrid xmin", &v));
  LIPCART_RETURN_IF_ERROR(r.Next(Kind::kNumber, "the TextGrid xmax", &v));
  if (const Value* flag = r.Peek(); flag != nullptr && flag->kind == Kind::kFlag) {
    if (flag->text != "<exists>") return Error(source, flag->line, "the TextGrid has no tiers");
    r.Skip();
  }
  int64_t num_tiers = 0;
  *size_line = r.Peek() != nullptr ? r.Peek()->line : lexed.last_line;
  LIPCART_RETURN_IF_ERROR(r.Count("the number of tiers", &num_tiers));
  for (int64_t t = 1; t <= num_tiers; ++t) {
    const std::string tier = "tier " + std::to_string(t);
    const Value* cls = nullptr;
    const Value* name = nullptr;
    LIPCART_RETURN_IF_ERROR(r.Next(Kind::kString, tier + " class", &cls));
    LIPCART_RETURN_IF_ERROR(r.Next(Kind::kString, tier + " name", &name));
    LIPCART_RETURN_IF_ERROR(r.Next(Kind::kNumber, tier + " xmin", &v));
    LIPCART_RETURN_IF_ERROR(r.Next(Kind::kNumber, tier + " xmax", &v));
    int64_t count = 0;
    LIPCART_RETURN_IF_ERROR(r.Count(tier + " size", &count));
    const bool interval_tier = cls->text == "IntervalTier";
    if (!interval_tier && cls->text != "TextTier") {
      return Error(source, cls->line, "unsupported tier class \"" + cls->text + "\"");
    }
    Tier out{name->text, name->line, {}};
    for (int64_t k = 1; k <= count; ++k) {
      const std::string item =
          tier + (interval_tier ? " interval " : " point ") + std::to_string(k);
      const Value* a = nullptr;
      const Value* b = nullptr;
      const Value* s = nullptr;
      LIPCART_RETURN_IF_ERROR(
          r.Next(Kind::kNumber, item + (interval_tier ? " xmin" : " time"), &a));
      if (interval_tier) LIPCART_RETURN_IF_ERROR(r.Next(Kind::kNumber, item + " xmax", &b));
      LIPCART_RETURN_IF_ERROR(
          r.Next(Kind::kString, item + (interval_tier ? " text" : " mark"), &s));
      if (interval_tier) out.intervals.push_back({a->number, b->number, s->text, a->line});
    }
    if (interval_tier) tiers->push_back(std::move(out));
  }
  return Status::Ok();
}

Result<std::vector<LabelSegment>> ToSegments(const Tier& tier, std::string_view source) {
  if (tier.intervals.empty()) {
    return Error(source, tier.line, "phone tier \"" + tier.name + "\" has no intervals");
  }
  std::vector<LabelSegment> segments;
  segments.reserve(tier.intervals.size());
  for (const Interval& in : tier.intervals) {
    LabelSegment seg{std::llround(in.xmin * 1e7), std::llround(in.xmax * 1e7), in.text, in.line};
    if (seg.start < 0)
      return Error(source, in.line, "interval starts at negative time " + Seconds(in.xmin));
    if (seg.end <= seg.start) {
      return Error(
          source, in.line,
          "interval xmax " + Seconds(in.xmax) + " is not after its xmin " + Seconds(in.xmin));
    }
    if (!segments.empty()) {
      const LabelSegment& prev = segments.back();
      const std::string prev_line = " (line " + std::to_string(prev.line) + ")";
      if (seg.start < prev.start) {
        return Error(source, in.line,
                     "intervals are not sorted: this one starts at " + Seconds(in.xmin) +
                         ", before the previous one" + prev_line);
      }
      if (seg.start < prev.end) {
        return Error(
            source, in.line,
            "interval starting at " + Seconds(in.xmin) + " overlaps the previous one" + prev_line);
      }
      if (seg.start > prev.end) {
        return Error(source, in.line,
                     "gap before the interval starting at " + Seconds(in.xmin) +
                         ": the previous one" + prev_line + " ends at " +
                         Seconds(TicksToSeconds(prev.end)) + "; intervals must be contiguous");
      }
    }
    segments.push_back(std::move(seg));
  }
  return segments;
}

}  // namespace

Result<std::vector<LabelSegment>> ParseTextGrid(std::string_view text, std::string_view source) {
  std::string converted;
  if (text.size() >= 2 && (text.substr(0, 2) == "\xFE\xFF" || text.substr(0, 2) == "\xFF\xFE")) {
    if (!Utf16ToUtf8(text.substr(2), text[0] == '\xFE', &converted)) {
      return Error(source, 1, "malformed UTF-16 TextGrid; save it as UTF-8");
    }
    text = converted;
  } else if (text.size() >= 2 && (text[0] == '\0' || text[1] == '\0')) {
    return Error(source, 1,
                 "UTF-16 TextGrid without a byte-order mark is not supported; save as UTF-8");
  }
  text = text::StripBom(text);
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    return Error(source, 1, "empty file");
  }
  if (text.substr(0, 12) == "ooBinaryFile") {
    return Error(source, 1, "binary TextGrid not supported; save it as a text file");
  }
  Lexed lexed;
  LIPCART_RETURN_IF_ERROR(Lex(text, source, &lexed));
  if (lexed.header.size() < 2 || lexed.header[0].rfind("ooTextFile", 0) != 0) {
    return Error(source, 1, "not a Praat text file: expected File type = \"ooTextFile\"");
  }
  if (lexed.header[1] != "TextGrid") {
    return Error(source, 2, "Object class is \"" + lexed.header[1] + "\", expected \"TextGrid\"");
  }
  std::vector<Tier> tiers;
  int size_line = 0;
  LIPCART_RETURN_IF_ERROR(ReadTiers(lexed, source, &tiers, &size_line));
  for (const Tier& tier : tiers) {
    if (IsPhoneTierName(tier.name)) return ToSegments(tier, source);
  }
  if (tiers.size() == 1) return ToSegments(tiers[0], source);
  std::string names;
  for (const Tier& tier : tiers) names += (names.empty() ? "\"" : ", \"") + tier.name + "\"";
  return Error(source, size_line,
               "no phone tier: expected an IntervalTier named phones, phone, phonemes, segments "
               "or phon, or exactly one IntervalTier; found " +
                   std::to_string(tiers.size()) + (names.empty() ? "" : " (" + names + ")"));
}

Result<std::vector<LabelSegment>> ReadTextGridFile(const std::filesystem::path& path) {
  LIPCART_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  return ParseTextGrid(text, path.string());
}

}  // namespace lipcart
