// libFuzzer target: ParseC3d on arbitrary bytes (header, parameter section and data are all
// offsets the file itself gives), then the C3D writer and reader on what parsed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lipcart/c3d.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto track = lipcart::ParseC3d(bytes, "fuzz.c3d");
  if (!track.ok()) return 0;
  auto written = lipcart::FormatC3d(*track);
  if (written.ok()) (void)lipcart::ParseC3d(*written, "again.c3d");
  return 0;
}
