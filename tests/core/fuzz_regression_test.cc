// Inputs the fuzz targets (tests/fuzz/) found crashing, each fixed and kept here; the same
// bytes are in tests/fuzz/corpus/<target>/crash-*.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "lipcart/phone_input.h"

namespace lipcart {
namespace {

using ::testing::HasSubstr;

// fuzz_pho: a 3.3e16 ms duration overflowed the tick count; FormatPho then negated INT64_MIN.
TEST(FuzzRegression, PhoRejectsADurationBeyondTheLongestUtterance) {
  const std::string crash = "+\v+33333333333334334";
  const auto r = ParsePho(crash, "a.pho");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("a.pho:1: duration 3.333333e+16 ms"));
  EXPECT_THAT(r.status().message(), HasSubstr("the longest utterance lipcart handles"));
}

TEST(FuzzRegression, PhoRejectsDurationsWhoseSumPassesTheLongestUtterance) {
  const auto r = ParsePho("a 60000000\nb 60000000\n", "a.pho");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("a.pho:2: duration 6e+07 ms ends the phones"));
  // Just inside the limit still parses.
  EXPECT_TRUE(ParsePho("a 60000000\nb 40000000\n", "a.pho").ok());
}

// fuzz_phone_json: a start of 3e87 ms rounded to INT64_MIN, and end - start overflowed.
TEST(FuzzRegression, PhoneJsonRejectsATimeBeyondTheLongestUtterance) {
  const std::string crash = "{\"units\": \"ms\", \"phones\": [{\"phone\": \"a\", \"start\": 3" +
                            std::string(86, '0') + ", \"end\": 400.5}]}\n";
  const auto r = ParsePhoneJson(crash, "a.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("a.json:1: \"start\" time 3000"));
  EXPECT_THAT(r.status().message(), HasSubstr("the longest utterance lipcart handles"));
  EXPECT_FALSE(ParsePhoneJson("[{\"phone\": \"a\", \"start\": 0, \"end\": 1e300}]", "a.json").ok());
}

// fuzz_speech_marks: "time": 15E19 was converted to int64 (undefined beyond its range).
TEST(FuzzRegression, SpeechMarksRejectATimeBeyondTheLongestUtterance) {
  const std::string crash =
      "{\"time\":0,\"type\":\"viseme\",\"value\":\"p\"}\n"
      "{\"time\":15E19,\"type\":\"viseme\",\"valu333e\":\"s\"}\n";
  const auto r = ParseSpeechMarks(crash, "a.marks");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("a.marks:2: \"time\" 15E19 ms is after"));
}

}  // namespace
}  // namespace lipcart
