// Phonetic-context questions for tree clustering, in HTK `QS` syntax:
//   QS "R-Bilabial" { *+p,*+b,*+m }     right neighbour is p, b or m
//   QS "L-Vowel"    { aa-*,ae-*,... }   left neighbour is a vowel
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "lipcart/phone_set.h"
#include "lipcart/status.h"

namespace lipcart {

enum class ContextSide : uint8_t { kLeft = 0, kRight = 1 };
inline constexpr ContextSide kMaxContextSide = ContextSide::kRight;

struct Question {
  std::string name;
  ContextSide side = ContextSide::kRight;
  std::vector<uint8_t> members;  // indexed by PhoneId: 1 if that neighbour answers "yes"

  bool Asks(PhoneId neighbour) const { return members[static_cast<size_t>(neighbour)] != 0; }
};

using QuestionSet = std::vector<Question>;

// Broad classes built from the phone features (Vowel, Consonant, Silence, each place, manner,
// height, backness, Rounded, Voiced, ...) down to single phones, each asked of the left and
// of the right neighbour. Classes with identical membership are emitted once; classes that
// contain every phone or no phone are skipped.
QuestionSet DefaultQuestions(const PhoneSet& phones);

// Parses an HTK question file. Patterns are `*+X` (right neighbour X) and `X-*` (left
// neighbour X); other wildcard forms are rejected. Every X is normalised and must be in
// `phones`. Blank lines and `#` comment lines are skipped. Errors name
// the source and line: unknown phone, mixed sides in one question, duplicate question names,
// malformed syntax, empty files.
Result<QuestionSet> ParseHtkQuestions(std::string_view text, std::string_view source,
                                      const PhoneSet& phones);
std::string FormatHtkQuestions(const QuestionSet& questions, const PhoneSet& phones);

}  // namespace lipcart
