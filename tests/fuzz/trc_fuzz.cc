// libFuzzer target: ParseTrc on arbitrary text, then what the corpus loader does with a
// parsed track: fill its gaps and resample it to the model rate.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lipcart/gap_fill.h"
#include "lipcart/resample.h"
#include "lipcart/trc.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto track = lipcart::ParseTrc(text, "fuzz.trc");
  if (!track.ok()) return 0;
  // Bound the work per input: resampling costs the output length times the rate ratio.
  const double seconds = track->num_frames() / track->rate_hz;
  if (track->rate_hz > 1e4 || seconds > 30 || track->num_markers() > 200) return 0;
  if (!lipcart::FillGaps(&*track, lipcart::GapFillOptions{}).ok()) return 0;
  (void)lipcart::ResampleTrack(*track, lipcart::FrameRate{60000, 1001});
  return 0;
}
