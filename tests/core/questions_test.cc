#include "lipcart/questions.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace lipcart {
namespace {

const Question* FindQuestion(const QuestionSet& qs, const std::string& name) {
  for (const auto& q : qs) {
    if (q.name == name) return &q;
  }
  return nullptr;
}

TEST(DefaultQuestions, CoverBroadClassesDownToSinglePhonesOnBothSides) {
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  const QuestionSet qs = DefaultQuestions(phones);
  const Question* bilabial = FindQuestion(qs, "R-Bilabial");
  ASSERT_NE(bilabial, nullptr);
  EXPECT_EQ(bilabial->side, ContextSide::kRight);
  for (const char* p : {"p", "b", "m", "em"}) EXPECT_TRUE(bilabial->Asks(*phones.Find(p))) << p;
  EXPECT_FALSE(bilabial->Asks(*phones.Find("f")));
  ASSERT_NE(FindQuestion(qs, "L-Vowel"), nullptr);
  ASSERT_NE(FindQuestion(qs, "L-Rounded"), nullptr);
  ASSERT_NE(FindQuestion(qs, "R-Voiced"), nullptr);
  // Every phone alone is asked about on both sides (under its own name or a class name
  // with the same single member, such as "Labiovelar" for w).
  for (PhoneId p = 0; p < phones.size(); ++p) {
    std::vector<uint8_t> only(static_cast<size_t>(phones.size()), 0);
    only[static_cast<size_t>(p)] = 1;
    for (ContextSide side : {ContextSide::kLeft, ContextSide::kRight}) {
      const bool found = std::any_of(qs.begin(), qs.end(), [&](const Question& q) {
        return q.side == side && q.members == only;
      });
      EXPECT_TRUE(found) << phones.name(p);
    }
  }
}

TEST(HtkQuestions, RoundTripThroughTheQsSyntax) {
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  const QuestionSet qs = DefaultQuestions(phones);
  const std::string text = FormatHtkQuestions(qs, phones);
  EXPECT_NE(text.find("QS \"R-Bilabial\" { *+b,*+p,*+m,*+em }"), std::string::npos);
  auto back = ParseHtkQuestions(text, "q.hed", phones);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), qs.size());
  for (size_t i = 0; i < qs.size(); ++i) {
    EXPECT_EQ((*back)[i].name, qs[i].name);
    EXPECT_EQ((*back)[i].side, qs[i].side);
    EXPECT_EQ((*back)[i].members, qs[i].members);
  }
}

TEST(HtkQuestions, ParsesLeftAndRightPatternsWithCommentsAndStress) {
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  auto qs = ParseHtkQuestions("# mine\n\nQS \"L_Nasal\" { m-*,N-*, ng-* }\nQS 'x' \n", "q", phones);
  EXPECT_FALSE(qs.ok());  // 'x' is not in double quotes
  qs = ParseHtkQuestions(
      "# mine\n\nQS \"L_Nasal\" { m-*,N-*, ng-* }\r\nQS \"R_Open\" { *+AA1,*+ae }\n", "q", phones);
  ASSERT_TRUE(qs.ok()) << qs.status().ToString();
  ASSERT_EQ(qs->size(), 2u);
  EXPECT_EQ((*qs)[0].side, ContextSide::kLeft);
  EXPECT_TRUE((*qs)[0].Asks(*phones.Find("n")));
  EXPECT_EQ((*qs)[1].side, ContextSide::kRight);
  EXPECT_TRUE((*qs)[1].Asks(*phones.Find("aa")));
}

TEST(HtkQuestions, RejectBadInputNamingTheLine) {
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  struct Case {
    const char* text;
    const char* expect;
  } cases[] = {
      {"QS \"a\" { *+p }\nQS \"b\" { *+zz }\n", "q:2: unknown phone 'zz'"},
      {"QS \"a\" { *+p,b-* }\n", "q:1: question \"a\" mixes left and right"},
      {"QS \"a\" { *+p }\nQS \"a\" { *+b }\n", "q:2: question \"a\" is defined twice"},
      {"QS \"a\" { *-p+* }\n", "q:1: pattern '*-p+*'"},
      {"QS \"a\" *+p\n", "q:1: expected {"},
      {"QS \"a\" { *+p,,*+b }\n", "q:1: empty pattern"},
      {"hello\n", "q:1: expected a line starting with QS"},
      {"# only a comment\n", "q: no QS lines"},
      {"", "q: no QS lines"},
  };
  for (const auto& c : cases) {
    auto qs = ParseHtkQuestions(c.text, "q", phones);
    ASSERT_FALSE(qs.ok()) << c.text;
    EXPECT_EQ(qs.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(qs.status().message().find(c.expect), std::string::npos)
        << qs.status().message() << " should contain " << c.expect;
  }
}

}  // namespace
}  // namespace lipcart
