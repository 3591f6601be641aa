// Engine symbols -> the model's phones, through core's phone maps (models/phonemaps/*.tsv,
// docs/phone-input.md). An engine's map has the engine's name ("espeak", "festival").
#pragma once

#include <string_view>
#include <vector>

#include "lipcart/labels.h"
#include "lipcart/phone_map.h"
#include "lipcart/phone_set.h"
#include "lipcart/status.h"
#include "lipcart/synthesizer.h"
#include "lipcart/tts/tts.h"

namespace lipcart::tts {

// The symbols as label segments (line = 1-based symbol index, for messages).
std::vector<LabelSegment> SymbolsToSegments(const std::vector<TimedSymbol>& symbols);

// Maps `result.phones` with the built-in map named result.engine, then checks every label
// against `phone_set`. Empty symbols and the engines' pauses become the set's silence, and
// consecutive silences one segment. An
// unmappable symbol is an error naming it, its index ("<engine> phones:<index>") and the
// table. The segments keep the symbols' times, so the last still ends at the audio end.
Result<std::vector<LabelSegment>> MapToModelPhones(const TtsResult& result,
                                                   const PhoneSet& phone_set);

}  // namespace lipcart::tts
