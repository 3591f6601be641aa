#include "lipcart/questions.h"

#include <functional>
#include <map>
#include <set>

#include "text_util.h"

namespace lipcart {
namespace {

using text::Trim;

struct PhoneClass {
  std::string name;
  std::vector<uint8_t> members;
};

std::vector<PhoneClass> FeatureClasses(const PhoneSet& phones) {
  const int n = phones.size();
  std::vector<PhoneClass> classes;
  auto add = [&](std::string name, const std::function<bool(const PhoneFeatures&)>& pred) {
    PhoneClass c{std::move(name), std::vector<uint8_t>(static_cast<size_t>(n), 0)};
    for (PhoneId p = 0; p < n; ++p)
      c.members[static_cast<size_t>(p)] = pred(phones.phone(p).features);
    classes.push_back(std::move(c));
  };
  using F = PhoneFeatures;
  add("Silence", [](const F& f) { return f.kind == PhoneKind::kSilence; });
  add("Vowel", [](const F& f) { return f.kind == PhoneKind::kVowel; });
  add("Consonant", [](const F& f) { return f.kind == PhoneKind::kConsonant; });
  add("Speech", [](const F& f) { return f.kind != PhoneKind::kSilence; });
  add("Voiced", [](const F& f) { return f.voiced; });
  add("Unvoiced", [](const F& f) { return f.kind == PhoneKind::kConsonant && !f.voiced; });
  add("Rounded", [](const F& f) { return f.rounded; });
  add("Unrounded-Vowel", [](const F& f) { return f.kind == PhoneKind::kVowel && !f.rounded; });
  add("Rounded-Vowel", [](const F& f) { return f.kind == PhoneKind::kVowel && f.rounded; });
  add("Rounded-Consonant", [](const F& f) { return f.kind == PhoneKind::kConsonant && f.rounded; });
  add("Diphthong", [](const F& f) { return f.diphthong; });
  add("Rhotic", [](const F& f) { return f.rhotic; });
  add("Syllabic", [](const F& f) { return f.syllabic; });
  add("Labial", [](const F& f) {
    return f.place == Place::kBilabial || f.place == Place::kLabiodental ||
           f.place == Place::kLabiovelar;
  });
  add("Coronal", [](const F& f) {
    return f.place == Place::kDental || f.place == Place::kAlveolar ||
           f.place == Place::kPostalveolar;
  });
  add("Dorsal", [](const F& f) { return f.place == Place::kPalatal || f.place == Place::kVelar; });
  add("Obstruent", [](const F& f) {
    return f.manner == Manner::kStop || f.manner == Manner::kFricative ||
           f.manner == Manner::kAffricate;
  });
  add("Sonorant-Consonant", [](const F& f) {
    return f.kind == PhoneKind::kConsonant &&
           (f.manner == Manner::kNasal || f.manner == Manner::kApproximant ||
            f.manner == Manner::kLateral || f.manner == Manner::kFlap);
  });
  add("Sibilant", [](const F& f) {
    return f.manner != Manner::kNone &&
           (f.manner == Manner::kAffricate ||
            (f.manner == Manner::kFricative &&
             (f.place == Place::kAlveolar || f.place == Place::kPostalveolar)));
  });
  for (auto p : {Place::kBilabial, Place::kLabiodental, Place::kDental, Place::kAlveolar,
                 Place::kPostalveolar, Place::kPalatal, Place::kVelar, Place::kGlottal,
                 Place::kLabiovelar}) {
    add(PlaceName(p), [p](const F& f) { return f.place == p; });
  }
  for (auto m : {Manner::kStop, Manner::kFricative, Manner::kAffricate, Manner::kNasal,
                 Manner::kApproximant, Manner::kLateral, Manner::kFlap}) {
    add(MannerName(m), [m](const F& f) { return f.manner == m; });
  }
  for (auto h : {VowelHeight::kHigh, VowelHeight::kMid, VowelHeight::kLow}) {
    add(std::string(HeightName(h)) + "-Vowel", [h](const F& f) { return f.height == h; });
  }
  for (auto b : {VowelBackness::kFront, VowelBackness::kCentral, VowelBackness::kBack}) {
    add(std::string(BacknessName(b)) + "-Vowel", [b](const F& f) { return f.backness == b; });
  }
  // Place crossed with manner and height with backness give the in-between classes.
  for (auto p : {Place::kBilabial, Place::kAlveolar, Place::kPostalveolar, Place::kVelar}) {
    for (auto m : {Manner::kStop, Manner::kFricative, Manner::kNasal}) {
      add(std::string(PlaceName(p)) + "-" + MannerName(m),
          [p, m](const F& f) { return f.place == p && f.manner == m; });
    }
  }
  for (auto h : {VowelHeight::kHigh, VowelHeight::kMid, VowelHeight::kLow}) {
    for (auto b : {VowelBackness::kFront, VowelBackness::kCentral, VowelBackness::kBack}) {
      add(std::string(HeightName(h)) + "-" + BacknessName(b) + "-Vowel",
          [h, b](const F& f) { return f.height == h && f.backness == b; });
    }
  }
  for (PhoneId p = 0; p < n; ++p) {
    PhoneClass c{phones.name(p), std::vector<uint8_t>(static_cast<size_t>(n), 0)};
    c.members[static_cast<size_t>(p)] = 1;
    classes.push_back(std::move(c));
  }
  return classes;
}

}  // namespace

QuestionSet DefaultQuestions(const PhoneSet& phones) {
  QuestionSet out;
  std::set<std::vector<uint8_t>> seen;
  for (auto& c : FeatureClasses(phones)) {
    int count = 0;
    for (uint8_t m : c.members) count += m;
    if (count == 0 || count == phones.size()) continue;
    if (!seen.insert(c.members).second) continue;
    out.push_back({"L-" + c.name, ContextSide::kLeft, c.members});
    out.push_back({"R-" + c.name, ContextSide::kRight, std::move(c.members)});
  }
  return out;
}

Result<QuestionSet> ParseHtkQuestions(std::string_view text, std::string_view source,
                                      const PhoneSet& phones) {
  QuestionSet out;
  std::set<std::string> names;
  text::LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    const int line_no = lines.line_no();
    line = Trim(line);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = std::string(source) + ":" + std::to_string(line_no) + ": ";
    if (line.substr(0, 2) != "QS") {
      return InvalidArgumentError(where + "expected a line starting with QS");
    }
    const size_t q1 = line.find('"');
    const size_t q2 = q1 == std::string_view::npos ? q1 : line.find('"', q1 + 1);
    if (q2 == std::string_view::npos) {
      return InvalidArgumentError(where + "question name must be in double quotes");
    }
    std::string name(line.substr(q1 + 1, q2 - q1 - 1));
    if (name.empty()) return InvalidArgumentError(where + "empty question name");
    if (!names.insert(name).second) {
      return InvalidArgumentError(where + "question \"" + name + "\" is defined twice");
    }
    const size_t b1 = line.find('{', q2);
    const size_t b2 = b1 == std::string_view::npos ? b1 : line.find('}', b1);
    if (b2 == std::string_view::npos || !Trim(line.substr(b2 + 1)).empty()) {
      return InvalidArgumentError(where + "expected { pattern,pattern,... } after the name");
    }
    Question q{name, ContextSide::kRight,
               std::vector<uint8_t>(static_cast<size_t>(phones.size()), 0)};
    int side = -1;
    std::string_view body = line.substr(b1 + 1, b2 - b1 - 1);
    size_t start = 0;
    while (start <= body.size()) {
      const size_t comma = body.find(',', start);
      std::string_view pat = Trim(body.substr(
          start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      start = comma == std::string_view::npos ? body.size() + 1 : comma + 1;
      if (pat.empty()) {
        return InvalidArgumentError(where + "empty pattern in question \"" + name + "\"");
      }
      int this_side;
      std::string_view phone;
      if (pat.size() > 2 && pat.substr(0, 2) == "*+") {
        this_side = 1;
        phone = pat.substr(2);
      } else if (pat.size() > 2 && pat.substr(pat.size() - 2) == "-*") {
        this_side = 0;
        phone = pat.substr(0, pat.size() - 2);
      } else {
        return InvalidArgumentError(where + "pattern '" + std::string(pat) +
                                    "' is neither *+PHONE (right) nor PHONE-* (left)");
      }
      if (side != -1 && side != this_side) {
        return InvalidArgumentError(where + "question \"" + name +
                                    "\" mixes left and right context patterns");
      }
      side = this_side;
      const auto id = phones.Find(phone);
      if (!id) {
        return InvalidArgumentError(where + "unknown phone '" + std::string(phone) +
                                    "' in question \"" + name + "\"");
      }
      q.members[static_cast<size_t>(*id)] = 1;
    }
    q.side = side == 0 ? ContextSide::kLeft : ContextSide::kRight;
    out.push_back(std::move(q));
  }
  if (out.empty()) return InvalidArgumentError(std::string(source) + ": no QS lines found");
  return out;
}

std::string FormatHtkQuestions(const QuestionSet& questions, const PhoneSet& phones) {
  std::string out;
  for (const auto& q : questions) {
    out += "QS \"" + q.name + "\" { ";
    bool first = true;
    for (PhoneId p = 0; p < phones.size(); ++p) {
      if (!q.Asks(p)) continue;
      if (!first) out += ",";
      first = false;
      out += q.side == ContextSide::kRight ? "*+" + phones.name(p) : phones.name(p) + "-*";
    }
    out += " }\n";
  }
  return out;
}

}  // namespace lipcart
