// Random English-like phone sequences with read-speech durations, for training corpora.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lipcart/refspeaker/reference_speaker.h"
#include "random.h"

namespace lipcart::refspeaker {
namespace {

struct Weighted {
  const char* phones;  // space separated
  double weight;
};

// Rough English frequencies; every CMU phone has a weight high enough to appear within a
// few hundred sentences. hh, w, y only begin syllables; ng only ends them.
constexpr Weighted kOnsets[] = {
    {"t", 6},       {"d", 5},       {"n", 5},     {"s", 5},     {"l", 5},       {"r", 5},
    {"k", 5},       {"m", 5},       {"b", 4},     {"p", 4},     {"dh", 4},      {"w", 4},
    {"hh", 4},      {"f", 4},       {"g", 3},     {"v", 2},     {"y", 2},       {"sh", 2},
    {"ch", 1.5},    {"jh", 1.5},    {"th", 1.5},  {"z", 1},     {"zh", 0.3},    {"p l", 0.8},
    {"b l", 0.8},   {"k l", 0.8},   {"g l", 0.5}, {"f l", 0.6}, {"s l", 0.5},   {"p r", 1},
    {"b r", 1},     {"t r", 1},     {"d r", 0.8}, {"k r", 1},   {"g r", 0.8},   {"f r", 0.8},
    {"th r", 0.4},  {"sh r", 0.2},  {"s p", 0.6}, {"s t", 1},   {"s k", 0.6},   {"s m", 0.4},
    {"s n", 0.3},   {"s w", 0.4},   {"t w", 0.3}, {"k w", 0.6}, {"s t r", 0.4}, {"s p r", 0.2},
    {"s p l", 0.1}, {"s k r", 0.1},
};

constexpr Weighted kCodas[] = {
    {"n", 6},     {"t", 5},      {"d", 4},     {"s", 4},     {"z", 4},     {"l", 4},
    {"r", 4},     {"k", 4},      {"m", 3},     {"ng", 2.5},  {"p", 2},     {"v", 2},
    {"f", 1.5},   {"th", 1},     {"dh", 0.5},  {"sh", 1},    {"ch", 1},    {"jh", 1},
    {"g", 1},     {"b", 1},      {"zh", 0.5},  {"n t", 1},   {"n d", 1},   {"n s", 0.5},
    {"m p", 0.5}, {"ng k", 0.4}, {"s t", 1},   {"s k", 0.3}, {"t s", 0.8}, {"d z", 0.6},
    {"l t", 0.3}, {"l d", 0.4},  {"r t", 0.4}, {"r d", 0.3}, {"r k", 0.2}, {"r n", 0.2},
    {"k s", 0.6}, {"f t", 0.3},  {"k t", 0.4}, {"p t", 0.2},
};

constexpr Weighted kVowels[] = {
    {"ah", 10}, {"ih", 8}, {"iy", 6}, {"eh", 5}, {"ae", 5},   {"aa", 4},   {"er", 4}, {"ey", 3},
    {"ay", 3},  {"ow", 3}, {"uw", 3}, {"ao", 2}, {"aw", 1.5}, {"uh", 1.5}, {"oy", 1},
};

std::vector<std::string> Split(const char* s) {
  std::vector<std::string> out;
  std::string cur;
  for (const char* p = s;; ++p) {
    if (*p == ' ' || *p == '\0') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
      if (*p == '\0') break;
    } else {
      cur.push_back(*p);
    }
  }
  return out;
}

template <size_t N>
const char* Pick(const Weighted (&table)[N], Rng& rng) {
  double total = 0.0;
  for (const auto& w : table) total += w.weight;
  double x = rng.Uniform() * total;
  for (const auto& w : table) {
    if ((x -= w.weight) < 0.0) return w.phones;
  }
  return table[N - 1].phones;
}

bool IsVowel(const std::string& p) {
  const auto id = DefaultEnglishPhoneSet().Find(p);
  return id && DefaultEnglishPhoneSet().phone(*id).features.kind == PhoneKind::kVowel;
}

struct Token {
  std::string phone;
  bool stressed = true;     // vowels: first syllable of the word
  bool word_final = false;  // last phone of a word
};

struct Range {
  double lo, hi;  // s
};

// Duration range by phone class, like read speech at a normal rate.
Range DurationRange(const Token& t) {
  const PhoneSet& set = DefaultEnglishPhoneSet();
  const PhoneFeatures& f = set.phone(*set.Find(t.phone)).features;
  const std::string& p = t.phone;
  if (f.kind == PhoneKind::kVowel) {
    if (!t.stressed || p == "ax" || p == "ix" || p == "axr") return {0.06, 0.09};
    const bool tense = p == "iy" || p == "uw" || p == "aa" || p == "ao" || p == "er" || p == "ae";
    Range r = f.diphthong ? Range{0.13, 0.22} : (tense ? Range{0.10, 0.19} : Range{0.07, 0.14});
    // Word-final vowels lengthen a little, still within read-speech durations.
    if (t.word_final) r = {r.lo * 1.15, std::min(0.22, r.hi * 1.15)};
    return r;
  }
  if (f.syllabic) return {0.08, 0.14};
  if (p == "dh" || p == "hh" || p == "hv") return {0.05, 0.08};
  switch (f.manner) {
    case Manner::kStop:
      return {0.055, 0.10};
    case Manner::kAffricate:
      return {0.08, 0.11};
    case Manner::kFricative:
      return {0.07, 0.11};
    case Manner::kNasal:
      return {0.05, 0.09};
    case Manner::kFlap:
      return {0.025, 0.045};  // a flap is a single tap
    default:
      return {0.05, 0.085};
  }
}

// TIMIT-style variants: reduced vowels, flaps, syllabic consonants.
void ApplyVariants(std::vector<Token>& w, double p, Rng& rng) {
  for (size_t i = 0; i < w.size(); ++i) {
    std::string& ph = w[i].phone;
    const bool v_before = i > 0 && IsVowel(w[i - 1].phone);
    const bool v_after = i + 1 < w.size() && IsVowel(w[i + 1].phone);
    const bool draw = rng.Bernoulli(p);  // one draw per phone keeps the stream aligned
    if (!draw) continue;
    if (!w[i].stressed && ph == "ah" && i + 2 == w.size() &&
        (w[i + 1].phone == "l" || w[i + 1].phone == "n" || w[i + 1].phone == "m")) {
      const std::string& c = w[i + 1].phone;
      w[i + 1].phone = c == "l" ? "el" : (c == "n" ? "en" : "em");
      w.erase(w.begin() + static_cast<std::ptrdiff_t>(i));
    } else if (!w[i].stressed && ph == "ah") {
      ph = "ax";
    } else if (!w[i].stressed && ph == "ih") {
      ph = "ix";
    } else if (!w[i].stressed && ph == "er") {
      ph = "axr";
    } else if (ph == "uw" && i > 0 && (w[i - 1].phone == "t" || w[i - 1].phone == "d")) {
      ph = "ux";
    } else if ((ph == "t" || ph == "d") && v_before && v_after) {
      ph = "dx";
    } else if (ph == "n" && v_before && v_after) {
      ph = "nx";
    } else if (ph == "hh" && v_before && v_after) {
      ph = "hv";
    }
  }
}

std::vector<Token> RandomWord(Rng& rng, const RandomTextOptions& options) {
  const double u = rng.Uniform();
  const int syllables = u < 0.55 ? 1 : (u < 0.85 ? 2 : 3);
  std::vector<Token> w;
  for (int s = 0; s < syllables; ++s) {
    if (rng.Bernoulli(s == 0 ? 0.85 : 0.9)) {
      for (auto& p : Split(Pick(kOnsets, rng))) w.push_back({p, true, false});
    }
    const char* v = Pick(kVowels, rng);
    // Unstressed syllables of longer words mostly reduce to schwa.
    const bool stressed = s == 0;
    w.push_back({!stressed && rng.Bernoulli(0.5) ? "ah" : v, stressed, false});
    if (rng.Bernoulli(s + 1 == syllables ? 0.6 : 0.3)) {
      for (auto& p : Split(Pick(kCodas, rng))) w.push_back({p, true, false});
    }
  }
  // Collapse identical neighbours (a geminate would be one segment in an alignment).
  w.erase(std::unique(w.begin(), w.end(),
                      [](const Token& a, const Token& b) { return a.phone == b.phone; }),
          w.end());
  w.back().word_final = true;
  ApplyVariants(w, options.variant_probability, rng);
  return w;
}

}  // namespace

std::vector<LabelSegment> RandomPhoneSequence(int num_words, uint64_t seed) {
  return RandomPhoneSequence(num_words, seed, RandomTextOptions{});
}

std::vector<LabelSegment> RandomPhoneSequence(int num_words, uint64_t seed,
                                              const RandomTextOptions& options) {
  Rng rng(seed, Stream::kText);
  std::vector<Token> tokens;
  tokens.push_back({"sil", true, false});
  for (int i = 0; i < num_words; ++i) {
    std::vector<Token> word = RandomWord(rng, options);
    if (!tokens.empty() && tokens.back().phone == word.front().phone) {
      tokens.push_back({"sil", true, false});  // a word boundary pause separates them
    } else if (i > 0 && rng.Bernoulli(options.pause_probability)) {
      tokens.push_back({"sil", true, false});
    }
    tokens.insert(tokens.end(), word.begin(), word.end());
  }
  if (num_words > 0) tokens.push_back({"sil", true, false});  // else: one silence only

  constexpr Ticks kResolution = kTicksPerSecond / 1000;  // 1 ms
  std::vector<LabelSegment> labels;
  labels.reserve(tokens.size());
  Ticks t = 0;
  for (size_t i = 0; i < tokens.size(); ++i) {
    const bool edge = i == 0 || i + 1 == tokens.size();
    const Range r = tokens[i].phone != "sil" ? DurationRange(tokens[i])
                                             : (edge ? Range{0.15, 0.5} : Range{0.08, 0.3});
    const Ticks length =
        std::max<Ticks>(1, std::llround(rng.Uniform(r.lo, r.hi) * 1000.0)) * kResolution;
    labels.push_back({t, t + length, tokens[i].phone, static_cast<int>(i) + 1});
    t += length;
  }
  return labels;
}

}  // namespace lipcart::refspeaker
