// Text-to-speech adapters: text in, audio and the engine's timed phone symbols out.
//
// Both adapters return a TtsResult whose phones tile [0, audio end) exactly: the last symbol
// ends at the last audio sample, so a frame track synthesized from them covers the audio.
// Symbols are the engine's own (espeak-ng mnemonics, Festival radio phones); MapToModelPhones
// (phones.h) translates them with core's phone maps.
//
// Thread safety: SynthesizeEspeak may be called from any thread; calls are serialised
// because libespeak-ng is process-global and not thread-safe. SynthesizeFestival runs one
// `festival` process per call and is safe to call concurrently.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/status.h"
#include "lipcart/timing.h"

namespace lipcart::tts {

// One engine symbol over [start, end), in 100 ns ticks (HTK units).
struct TimedSymbol {
  std::string symbol;
  Ticks start = 0;
  Ticks end = 0;
};

struct TtsResult {
  std::string engine;            // "espeak" or "festival": also the name of its phone map
  std::vector<int16_t> samples;  // mono PCM
  int sample_rate_hz = 0;
  std::vector<TimedSymbol> phones;  // contiguous from 0, the last ending at the audio end

  // Length of the audio in ticks, rounded to the nearest tick.
  Ticks AudioTicks() const;
};

struct EspeakOptions {
  std::string voice = "en-us";  // espeak-ng voice name (espeak-ng --voices)
  int rate_wpm = 175;           // speaking rate, words per minute (80..450)
};

// Synthesizes `text` (UTF-8) with libespeak-ng, initialised once per process for
// synchronous output with phoneme events. Errors: empty text, an unknown voice, a rate out
// of range, a library failure, or no phoneme events.
Result<TtsResult> SynthesizeEspeak(std::string_view text, const EspeakOptions& options = {});

struct FestivalOptions {
  // The interpreter: a name looked up on PATH, or a path.
  std::string executable = "festival";
  // Festival voice, selected with (voice_<name>); the Debian festvox-kallpc16k voice.
  std::string voice = "kal_diphone";
  // Where the per-call temporary directory is made; empty = $TMPDIR or /tmp.
  std::string temp_parent;
  double timeout_s = 60.0;  // the festival process is killed after this long
};

// Synthesizes `text` by running `festival --batch` on a generated Scheme script in a fresh
// temporary directory (removed afterwards), reading the Segment relation's names and end
// times from its output and the wave it saves (16 kHz for kal_diphone). Errors say whether
// the executable is missing, failed (with its stderr's tail) or printed nothing usable.
Result<TtsResult> SynthesizeFestival(std::string_view text, const FestivalOptions& options = {});

// Builds contiguous symbols from onsets (espeak events give only starts): symbol i spans
// [onset i, onset i+1), the last ends at `end`. Onsets must not decrease; zero-length
// symbols are dropped; a first onset after 0 gets a leading silence (empty symbol). Exposed
// for tests.
Result<std::vector<TimedSymbol>> SymbolsFromOnsets(
    const std::vector<std::pair<std::string, Ticks>>& onsets, Ticks end, std::string_view source);

// Makes `phones` end exactly at `audio_end`: the last symbol is stretched or, when symbols
// run past the audio, those beyond it are cut (a symbol that would become empty is dropped).
// Fails when nothing is left. Exposed for tests.
Status FitPhonesToAudio(Ticks audio_end, std::vector<TimedSymbol>* phones);

}  // namespace lipcart::tts
