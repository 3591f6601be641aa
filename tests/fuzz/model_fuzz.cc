// libFuzzer target: the model file loader. Each input is parsed twice: as given (almost
// always a checksum mismatch) and with its FNV-1a trailer recomputed, so that mutations
// reach the section parsers and Model::Validate. A model that loads is then used the way
// the server uses one: a Synthesizer and a short stream of phones.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lipcart/model_io.h"
#include "lipcart/synthesizer.h"

namespace {

// Not traced: the loop is the same for every input (see LIPCART_NO_COVERAGE in core).
__attribute__((no_sanitize("coverage"))) void FixChecksum(std::string* bytes) {
  if (bytes->size() < 20) return;
  uint64_t h = 0xcbf29ce484222325ull;
  const size_t n = bytes->size() - 8;
  for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<uint8_t>((*bytes)[i])) * 0x100000001b3ull;
  for (int b = 0; b < 8; ++b) (*bytes)[n + b] = static_cast<char>(h >> (8 * b));
}

void Synthesize(lipcart::Model model) {
  auto synth = std::make_shared<const lipcart::Synthesizer>(
      std::make_shared<const lipcart::Model>(std::move(model)));
  const lipcart::PhoneSet& phones = synth->model().phones;
  std::vector<lipcart::TimedPhone> seq;
  lipcart::Ticks t = 0;
  // Every phone once (bounded), 50 ms each, so every tree is walked.
  for (lipcart::PhoneId p = 0; p < phones.size() && p < 64; ++p, t += 500'000) {
    seq.push_back({p, t, t + 500'000});
  }
  if (seq.empty()) return;
  lipcart::SynthesisOptions options;
  options.max_whole_sequence_frames = 10'000;
  (void)lipcart::SynthesizeFrames(synth, seq, options);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  (void)lipcart::ParseModel(bytes, "fuzz.lcm");
  FixChecksum(&bytes);
  auto model = lipcart::ParseModel(bytes, "fuzz.lcm");
  // Large marker sets make each frame costly; the parse is what is under test there.
  if (model.ok() && model->marker_names.size() <= 256) Synthesize(std::move(model).value());
  return 0;
}
