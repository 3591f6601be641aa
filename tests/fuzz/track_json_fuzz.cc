// libFuzzer target: ParseTrackJson (the viewer's track format, read back by tools), then every
// writer on what parsed: the track JSON again (which must parse), C3D and glTF.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "lipcart/c3d.h"
#include "lipcart/gltf.h"
#include "lipcart/track_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto parsed = lipcart::ParseTrackJson(text, "fuzz.json");
  if (!parsed.ok()) return 0;
  const std::string again = lipcart::FormatTrackJson(parsed->track, parsed->phones);
  // What the reader accepted, the writer must write in a form the reader accepts.
  if (!lipcart::ParseTrackJson(again, "again.json").ok()) std::abort();
  (void)lipcart::FormatC3d(parsed->track);
  (void)lipcart::FormatGltf(parsed->track, lipcart::GltfContainer::kGlb);
  return 0;
}
