// Phone maps: parsing the tables, IPA normalisation, and mapping segments with the two
// timing rules (one symbol to n phones splits its span evenly; a closure joins the next
// segment when the table says so).
#include "lipcart/phone_map.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "lipcart/labels.h"
#include "phone_map_tables.h"
#include "text_util.h"

namespace lipcart {
namespace {

Status Error(std::string_view source, int line, const std::string& what) {
  return text::LineError(source, line, what);
}

std::vector<std::string> Words(std::string_view s) {
  std::vector<std::string> out;
  for (std::string_view w : text::SplitBlanks(s)) out.emplace_back(w);
  return out;
}

// Decodes one UTF-8 code point at s[*i], advancing *i; a malformed byte comes back as itself.
uint32_t NextCodePoint(std::string_view s, size_t* i) {
  const auto b = static_cast<unsigned char>(s[*i]);
  const size_t n = (b & 0xE0) == 0xC0 ? 1 : (b & 0xF0) == 0xE0 ? 2 : (b & 0xF8) == 0xF0 ? 3 : 0;
  if (n == 0 || *i + n >= s.size()) {  // ASCII, malformed, or truncated at the end
    ++*i;
    return b;
  }
  uint32_t cp = n == 1 ? (b & 0x1F) : n == 2 ? (b & 0x0F) : (b & 0x07);
  for (size_t k = 1; k <= n; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[*i + k]) & 0x3F);
  *i += n + 1;
  return cp;
}

// IPA marks that do not change which model phone a symbol is: stress, length, tie bars,
// aspiration and other modifier letters, and combining diacritics, except the syllabic mark
// (n̩ is the model's en) and the rhotic hook (ɚ may be written ə˞).
bool IsStrippedIpaMark(uint32_t cp) {
  if (cp == 0x0329 || cp == 0x030D) return false;         // syllabic below / above
  if (cp >= 0x0300 && cp <= 0x036F) return true;          // combining diacritics, tie bars
  if (cp == 0x02DE) return false;                         // rhotic hook
  if (cp == 0x02C8 || cp == 0x02CC) return true;          // primary, secondary stress
  if (cp == 0x02D0 || cp == 0x02D1) return true;          // long, half long
  if (cp >= 0x02B0 && cp <= 0x02FF) return true;          // ʰ ʷ ʲ ˠ ˤ and other modifiers
  if (cp == 0x1D4A || cp == 0x207F) return true;          // superscript schwa, n (release marks)
  if (cp == '.' || cp == '\'' || cp == ':') return true;  // syllable break; ASCII stress, length
  return false;
}

}  // namespace

Result<PhoneMap> PhoneMap::Parse(std::string_view text, std::string_view name,
                                 std::string_view source) {
  PhoneMap map;
  map.name_ = std::string(name);
  map.source_ = std::string(source);
  text::LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    const int line_no = lines.line_no();
    if (line.substr(0, 2) == "#!") {
      const std::string directive(text::Trim(line.substr(2)));
      if (directive == "fold-case") {
        map.fold_case_ = true;
      } else if (directive == "ipa") {
        map.ipa_ = true;
      } else {
        return Error(source, line_no, "unknown directive '#! " + directive + "'");
      }
      continue;
    }
    if (text::Trim(line).empty() || text::Trim(line).front() == '#') continue;
    std::vector<std::string_view> cols;
    for (size_t p = 0;;) {
      const size_t tab = line.find('\t', p);
      cols.push_back(line.substr(p, tab == std::string_view::npos ? line.npos : tab - p));
      if (tab == std::string_view::npos) break;
      p = tab + 1;
    }
    if (cols.size() < 2 || cols.size() > 3) {
      return Error(source, line_no,
                   "expected 'symbol<TAB>phones[<TAB>merges-into]', found " +
                       std::to_string(cols.size()) + " tab-separated columns");
    }
    const std::string_view symbol = text::Trim(cols[0]);
    Entry entry;
    entry.line = line_no;
    entry.phones = Words(cols[1]);
    if (cols.size() == 3) {
      for (const std::string& w : Words(cols[2])) entry.merge_before.push_back(map.Normalize(w));
    }
    if (symbol.empty()) return Error(source, line_no, "empty symbol");
    if (entry.phones.empty()) {
      return Error(source, line_no, "symbol '" + std::string(symbol) + "' maps to no phone");
    }
    const std::string key = map.Normalize(symbol);
    if (const auto it = map.entries_.find(key); it != map.entries_.end()) {
      return Error(source, line_no,
                   "symbol '" + std::string(symbol) + "' already mapped on line " +
                       std::to_string(it->second.line));
    }
    map.entries_.emplace(key, std::move(entry));
  }
  if (map.entries_.empty())
    return Error(source, std::max(lines.line_no(), 1), "phone map has no entries");
  return map;
}

std::string PhoneMap::Normalize(std::string_view symbol) const {
  std::string s;
  if (ipa_) {
    for (size_t i = 0; i < symbol.size();) {
      const size_t start = i;
      const uint32_t cp = NextCodePoint(symbol, &i);
      if (!IsStrippedIpaMark(cp)) s.append(symbol.substr(start, i - start));
    }
  } else {
    s = std::string(symbol);
  }
  if (fold_case_) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

const PhoneMap::Entry* PhoneMap::Find(std::string_view symbol) const {
  auto it = entries_.find(Normalize(symbol));
  if (it == entries_.end() && ipa_) {
    // A syllabic mark on a symbol the table lists without one (e.g. ɹ̩) is dropped last.
    std::string bare = Normalize(symbol);
    for (const char* mark : {"\xCC\xA9", "\xCC\x8D"}) {
      for (size_t p; (p = bare.find(mark)) != std::string::npos;) bare.erase(p, 2);
    }
    it = entries_.find(bare);
  }
  return it == entries_.end() ? nullptr : &it->second;
}

Result<std::vector<LabelSegment>> PhoneMap::Apply(const std::vector<LabelSegment>& segments,
                                                  std::string_view source) const {
  std::vector<LabelSegment> out;
  out.reserve(segments.size());
  Ticks carried_start = -1;  // start of a closure waiting for its release
  for (size_t i = 0; i < segments.size(); ++i) {
    const LabelSegment& seg = segments[i];
    const Ticks start = carried_start >= 0 ? carried_start : seg.start;
    carried_start = -1;
    if (seg.label.empty()) {  // silence (empty TextGrid interval, .pho `_`)
      out.push_back({start, seg.end, "", seg.line});
      continue;
    }
    const Entry* e = Find(seg.label);
    if (!e) {
      return Error(source, seg.line,
                   "no " + name_ + " phone-map entry for symbol '" + seg.label + "' (table " +
                       source_ + ")");
    }
    if (i + 1 < segments.size() && !segments[i + 1].label.empty() && !e->merge_before.empty() &&
        segments[i + 1].start == seg.end) {
      const std::string next = Normalize(segments[i + 1].label);
      if (std::find(e->merge_before.begin(), e->merge_before.end(), next) !=
          e->merge_before.end()) {
        carried_start = start;  // the release's segment will span both
        continue;
      }
    }
    // n phones share the span evenly; the last takes the rounding remainder.
    const Ticks n = static_cast<Ticks>(e->phones.size());
    const Ticks span = seg.end - start;
    if (span < n) {
      return Error(source, seg.line,
                   "segment '" + seg.label + "' is too short to split into " + std::to_string(n) +
                       " phones");
    }
    for (Ticks k = 0; k < n; ++k) {
      const Ticks a = start + span * k / n;
      const Ticks b = k + 1 == n ? seg.end : start + span * (k + 1) / n;
      out.push_back({a, b, e->phones[static_cast<size_t>(k)], seg.line});
    }
  }
  return out;
}

Result<PhoneMap> PhoneMap::Builtin(std::string_view name) {
  for (int i = 0; i < internal::kNumEmbeddedPhoneMaps; ++i) {
    const internal::EmbeddedPhoneMap& m = internal::kEmbeddedPhoneMaps[i];
    if (name == m.name) return Parse(m.text, m.name, m.source);
  }
  std::string names;
  for (const std::string& n : BuiltinNames()) names += (names.empty() ? "" : ", ") + n;
  return NotFoundError("no built-in phone map '" + std::string(name) + "' (have: " + names +
                       "; or give a .tsv path)");
}

std::vector<std::string> PhoneMap::BuiltinNames() {
  std::vector<std::string> out;
  for (int i = 0; i < internal::kNumEmbeddedPhoneMaps; ++i) {
    out.emplace_back(internal::kEmbeddedPhoneMaps[i].name);
  }
  return out;
}

Result<std::optional<PhoneMap>> LoadPhoneMap(std::string_view name_or_path) {
  if (name_or_path.empty() || name_or_path == "none") return std::optional<PhoneMap>();
  const std::filesystem::path path(name_or_path);
  if (path.extension() == ".tsv") {
    LIPCART_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
    LIPCART_ASSIGN_OR_RETURN(PhoneMap map,
                             PhoneMap::Parse(text, path.stem().string(), path.string()));
    return std::optional<PhoneMap>(std::move(map));
  }
  LIPCART_ASSIGN_OR_RETURN(PhoneMap map, PhoneMap::Builtin(name_or_path));
  return std::optional<PhoneMap>(std::move(map));
}

}  // namespace lipcart
