// espeak-ng through libespeak-ng: synchronous synthesis with phoneme events.
#include <espeak-ng/speak_lib.h>

#include <cstring>
#include <mutex>
#include <string>

#include "lipcart/tts/tts.h"

namespace lipcart::tts {
namespace {

// libespeak-ng keeps its state in globals (voice, callback, buffers): one mutex serialises
// every use, and the library is initialised once for the process's lifetime.
std::mutex& EspeakMutex() {
  static std::mutex mu;
  return mu;
}

struct Collector {
  std::vector<int16_t> samples;
  std::vector<std::pair<std::string, Ticks>> onsets;
};

int OnSynth(short* wav, int num_samples, espeak_EVENT* events) {
  if (events == nullptr) return 0;
  auto* c = static_cast<Collector*>(events->user_data);
  if (c == nullptr) return 0;
  if (wav != nullptr && num_samples > 0)
    c->samples.insert(c->samples.end(), wav, wav + num_samples);
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    if (e->type != espeakEVENT_PHONEME) continue;
    // id.string is zero-terminated unless the name fills all 8 bytes.
    std::string name(e->id.string, strnlen(e->id.string, sizeof e->id.string));
    c->onsets.emplace_back(std::move(name), static_cast<Ticks>(e->audio_position) * 10'000);
  }
  return 0;  // continue
}

// Returns the sample rate, or -1 when initialisation failed (remembered).
int InitialisedRate() {
  static const int rate = [] {
    const int r = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                    espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
    if (r > 0) espeak_SetSynthCallback(OnSynth);
    return r;
  }();
  return rate;
}

}  // namespace

Result<TtsResult> SynthesizeEspeak(std::string_view text, const EspeakOptions& options) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    return InvalidArgumentError("espeak: the text is empty");
  }
  if (options.rate_wpm < 80 || options.rate_wpm > 450) {
    return OutOfRangeError("espeak: rate " + std::to_string(options.rate_wpm) +
                           " words/min is outside 80..450");
  }
  std::lock_guard<std::mutex> lock(EspeakMutex());
  const int rate = InitialisedRate();
  if (rate <= 0) {
    return InternalError("espeak: espeak_Initialize failed (is espeak-ng-data installed?)");
  }
  if (espeak_SetVoiceByName(options.voice.c_str()) != EE_OK) {
    return NotFoundError("espeak: unknown voice '" + options.voice +
                         "' (espeak-ng --voices lists them)");
  }
  espeak_SetParameter(espeakRATE, options.rate_wpm, 0);
  Collector collector;
  const std::string z(text);  // espeak wants a zero-terminated buffer
  const espeak_ERROR err = espeak_Synth(z.c_str(), z.size() + 1, 0, POS_CHARACTER, 0,
                                        espeakCHARS_UTF8, nullptr, &collector);
  if (err != EE_OK) {
    return InternalError("espeak: espeak_Synth failed with code " + std::to_string(err));
  }
  TtsResult result;
  result.engine = "espeak";
  result.sample_rate_hz = rate;
  result.samples = std::move(collector.samples);
  if (collector.onsets.empty()) {
    return InvalidArgumentError("espeak: no phoneme events for the text (nothing speakable?)");
  }
  auto phones = SymbolsFromOnsets(collector.onsets, result.AudioTicks(), "espeak");
  if (!phones.ok()) return phones.status();
  result.phones = std::move(phones).value();
  LIPCART_RETURN_IF_ERROR(FitPhonesToAudio(result.AudioTicks(), &result.phones));
  return result;
}

}  // namespace lipcart::tts
