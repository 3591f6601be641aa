// libFuzzer target: ParseExpressionSpans (the corpus's <id>.expr files) on arbitrary text.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lipcart/expression_screen.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto spans = lipcart::ParseExpressionSpans(text, "fuzz.expr");
  if (spans.ok()) (void)lipcart::FormatExpressionSpans(*spans);
  return 0;
}
