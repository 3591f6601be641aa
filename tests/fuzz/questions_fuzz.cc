// libFuzzer target: ParseHtkQuestions (the `train --questions` file) on arbitrary text,
// and a round trip through FormatHtkQuestions of whatever parsed.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "lipcart/phone_set.h"
#include "lipcart/questions.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const lipcart::PhoneSet& phones = lipcart::DefaultEnglishPhoneSet();
  auto questions = lipcart::ParseHtkQuestions(text, "fuzz.hed", phones);
  if (!questions.ok()) return 0;
  // What was accepted must format to a file that parses again.
  const std::string again = lipcart::FormatHtkQuestions(*questions, phones);
  if (!lipcart::ParseHtkQuestions(again, "again.hed", phones).ok()) std::abort();
  return 0;
}
