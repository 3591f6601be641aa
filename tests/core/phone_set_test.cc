#include "lipcart/phone_set.h"

#include <gtest/gtest.h>

namespace lipcart {
namespace {

TEST(PhoneSet, DefaultEnglishHasCmu39PlusExtensionsPlusSilence) {
  const PhoneSet& s = DefaultEnglishPhoneSet();
  EXPECT_EQ(s.size(), 39 + 10 + 1);
  for (const char* p :
       {"aa", "ae",  "ah", "ao", "aw", "ay", "b",  "ch", "d",  "dh", "eh", "er", "ey",
        "f",  "g",   "hh", "ih", "iy", "jh", "k",  "l",  "m",  "n",  "ng", "ow", "oy",
        "p",  "r",   "s",  "sh", "t",  "th", "uh", "uw", "v",  "w",  "y",  "z",  "zh",
        "ax", "axr", "ix", "ux", "dx", "el", "em", "en", "nx", "hv"}) {
    EXPECT_TRUE(s.Find(p).has_value()) << p;
  }
  EXPECT_EQ(s.phone(*s.Find("uw")).features.rounded, true);
  EXPECT_EQ(s.phone(*s.Find("b")).features.place, Place::kBilabial);
  EXPECT_EQ(s.phone(*s.Find("iy")).features.height, VowelHeight::kHigh);
  EXPECT_FALSE(s.phone(*s.Find("s")).features.voiced);
}

TEST(NormalizePhoneLabel, LowerCasesStripsStressAndMapsSilences) {
  EXPECT_EQ(NormalizePhoneLabel("AH0"), "ah");
  EXPECT_EQ(NormalizePhoneLabel("EY2"), "ey");
  EXPECT_EQ(NormalizePhoneLabel("Iy1"), "iy");
  for (const char* s : {"sil", "SIL", "pau", "sp", "h#", "#", ""}) {
    EXPECT_EQ(NormalizePhoneLabel(s), "sil") << s;
  }
  const PhoneSet& set = DefaultEnglishPhoneSet();
  EXPECT_EQ(set.Find("pau"), set.silence());
  EXPECT_FALSE(set.Find("xx").has_value());
}

TEST(PhoneSet, ValidateRejectsDuplicatesAndMissingSilence) {
  Phone a{"aa", {}};
  Phone sil{"sil", {}};
  sil.features.kind = PhoneKind::kSilence;
  EXPECT_EQ(PhoneSet::Validate({a, sil}), "");
  EXPECT_NE(PhoneSet::Validate({a, a, sil}), "");
  EXPECT_NE(PhoneSet::Validate({a}), "");
  EXPECT_NE(PhoneSet::Validate({}), "");
  EXPECT_NE(PhoneSet::Validate({Phone{"AA", {}}, sil}), "");
}

}  // namespace
}  // namespace lipcart
