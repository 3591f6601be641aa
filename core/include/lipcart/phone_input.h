// Timed-phone input formats beyond HTK and TextGrid (MBROLA .pho, a JSON phone list, Amazon
// Polly-style speech marks), and one entry point that picks a reader by file extension and
// applies a phone map. Every reader yields LabelSegments that tile the utterance; errors are
// InvalidArgument "<source>:<line>: ..." (docs/phone-input.md describes the formats).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/labels.h"
#include "lipcart/status.h"

namespace lipcart {

// MBROLA .pho: `phone duration_ms [pos% Hz]...` per line, `;` starts a comment, a line that
// is only `#` (MBROLA's flush) is skipped. Times accumulate from 0. `_` is silence. Pitch
// points are checked (0 <= pos <= 100, Hz > 0, complete pairs) and then dropped: the model
// has no pitch. Durations must be numbers of at least 1 ms (a smaller one is reported as
// probably seconds).
Result<std::vector<LabelSegment>> ParsePho(std::string_view text, std::string_view source);
// Writes `label duration_ms` lines (ms to 4 decimals, exact for 100 ns ticks); a leading
// gap before the first segment becomes `_`, empty labels become `_`.
std::string FormatPho(const std::vector<LabelSegment>& segments);

// JSON phone list: `[{"phone": "hh", "start": 0.25, "end": 0.33}, ...]` in seconds, or an
// object `{"units": "s"|"ms", "phones": [...]}`. Other keys are ignored. Segments must be
// contiguous like HTK labels; one longer than 60 s is reported as probably milliseconds.
Result<std::vector<LabelSegment>> ParsePhoneJson(std::string_view text, std::string_view source);
std::string FormatPhoneJson(const std::vector<LabelSegment>& segments);  // array form, seconds

struct SpeechMarkOptions {
  // Duration of the last phoneme, which speech marks do not give (ms, > 0).
  double last_phone_ms = 100.0;
};

// Speech-mark JSON lines, one `{"time": ms, "type": ..., "value": ...}` per line. Phones
// come from "phoneme" marks, or from "viseme" marks when there is no phoneme mark; each ends
// at the next one's onset, the last one after options.last_phone_ms. "word", "sentence" and
// "ssml" marks are checked and ignored. Time is an integer of ms and must not decrease; a
// first onset after 0 gets a leading silence.
Result<std::vector<LabelSegment>> ParseSpeechMarks(std::string_view text, std::string_view source,
                                                   const SpeechMarkOptions& options = {});
// Phoneme marks at each segment's start, rounded to the nearest ms.
std::string FormatSpeechMarks(const std::vector<LabelSegment>& segments);

enum class PhoneFileFormat { kHtk, kTextGrid, kPho, kJson, kSpeechMarks };

// By extension, in any case: .TextGrid, .pho, .json, .marks/.jsonl, else HTK (.lab and
// anything unrecognised, as before).
PhoneFileFormat PhoneFileFormatFor(const std::filesystem::path& path);

struct PhoneInputOptions {
  // "none" (labels already in the model's set), "espeak", "festival", "timit", "ipa", or a
  // path to a .tsv table in the models/phonemaps format.
  std::string phone_map = "none";
  SpeechMarkOptions speech_marks;
};

// Reads `path` with the reader its extension selects and maps its labels.
Result<std::vector<LabelSegment>> ReadPhoneInput(const std::filesystem::path& path,
                                                 const PhoneInputOptions& options = {});

}  // namespace lipcart
