// libFuzzer target: ParsePho, the MBROLA .pho reader of `--phones`, on arbitrary text, then
// the writer and LabelsToPhones on what parsed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lipcart/corpus.h"
#include "lipcart/phone_input.h"
#include "lipcart/phone_set.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto labels = lipcart::ParsePho(text, "fuzz.pho");
  if (!labels.ok()) return 0;
  (void)lipcart::FormatPho(*labels);
  (void)lipcart::LabelsToPhones(*labels, lipcart::DefaultEnglishPhoneSet(), "fuzz.pho");
  return 0;
}
