// libFuzzer target: ParseHtkLabels on arbitrary text, then LabelsToPhones against the
// default phone set (what `lipcart synth` and the corpus loader do with a .lab file).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lipcart/corpus.h"
#include "lipcart/labels.h"
#include "lipcart/phone_set.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto labels = lipcart::ParseHtkLabels(text, "fuzz.lab");
  if (!labels.ok()) return 0;
  (void)lipcart::FormatHtkLabels(*labels);
  (void)lipcart::LabelsToPhones(*labels, lipcart::DefaultEnglishPhoneSet(), "fuzz.lab");
  return 0;
}
