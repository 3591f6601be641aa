// libFuzzer target: ParseTextGrid on arbitrary text (long and short forms), then
// LabelsToPhones against the default phone set.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lipcart/corpus.h"
#include "lipcart/labels.h"
#include "lipcart/phone_set.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto labels = lipcart::ParseTextGrid(text, "fuzz.TextGrid");
  if (!labels.ok()) return 0;
  (void)lipcart::LabelsToPhones(*labels, lipcart::DefaultEnglishPhoneSet(), "fuzz.TextGrid");
  return 0;
}
