// Timing helpers shared by the adapters, and the mapping of engine symbols to model phones.
#include "lipcart/tts/phones.h"

#include <algorithm>
#include <string>

namespace lipcart::tts {

Ticks TtsResult::AudioTicks() const {
  if (sample_rate_hz <= 0) return 0;
  const auto n = static_cast<int64_t>(samples.size());
  return (n * kTicksPerSecond + sample_rate_hz / 2) / sample_rate_hz;
}

Result<std::vector<TimedSymbol>> SymbolsFromOnsets(
    const std::vector<std::pair<std::string, Ticks>>& onsets, Ticks end, std::string_view source) {
  std::vector<TimedSymbol> out;
  if (onsets.empty()) return InvalidArgumentError(std::string(source) + ": no phones");
  if (onsets.front().second < 0) {
    return InvalidArgumentError(std::string(source) + ": phone 1 ('" + onsets.front().first +
                                "') starts before 0");
  }
  if (onsets.front().second > 0) out.push_back({"", 0, onsets.front().second});
  for (size_t i = 0; i < onsets.size(); ++i) {
    const Ticks start = onsets[i].second;
    const Ticks stop = i + 1 < onsets.size() ? onsets[i + 1].second : std::max(end, start);
    if (stop < start) {
      return InvalidArgumentError(std::string(source) + ": phone " + std::to_string(i + 2) + " ('" +
                                  onsets[i + 1].first + "') starts before phone " +
                                  std::to_string(i + 1));
    }
    if (stop == start) continue;  // espeak reports zero-length phones (stress, word joins)
    out.push_back({onsets[i].first, start, stop});
  }
  if (out.empty()) return InvalidArgumentError(std::string(source) + ": every phone is empty");
  return out;
}

Status FitPhonesToAudio(Ticks audio_end, std::vector<TimedSymbol>* phones) {
  if (audio_end <= 0) return InvalidArgumentError("the engine produced no audio");
  while (!phones->empty() && phones->back().start >= audio_end) phones->pop_back();
  if (phones->empty()) return InvalidArgumentError("every phone starts after the audio ends");
  phones->back().end = audio_end;
  return Status::Ok();
}

std::vector<LabelSegment> SymbolsToSegments(const std::vector<TimedSymbol>& symbols) {
  std::vector<LabelSegment> out;
  out.reserve(symbols.size());
  for (size_t i = 0; i < symbols.size(); ++i) {
    out.push_back({symbols[i].start, symbols[i].end, symbols[i].symbol, static_cast<int>(i + 1)});
  }
  return out;
}

Result<std::vector<LabelSegment>> MapToModelPhones(const TtsResult& result,
                                                   const PhoneSet& phone_set) {
  auto map = PhoneMap::Builtin(result.engine);
  if (!map.ok()) return map.status();
  const std::string source = result.engine + " phones";
  auto mapped = map->Apply(SymbolsToSegments(result.phones), source);
  if (!mapped.ok()) return mapped.status();
  const PhoneId silence = phone_set.silence();
  std::vector<LabelSegment> out;
  out.reserve(mapped->size());
  for (auto& seg : *mapped) {
    if (seg.label.empty()) seg.label = phone_set.name(silence);
    const auto id = phone_set.Find(seg.label);
    if (!id) {
      return NotFoundError(source + ":" + std::to_string(seg.line) + ": the " + result.engine +
                           " map gives '" + seg.label + "', which is not a phone of the model");
    }
    // Engines end with runs of pauses (espeak: `_:` then a 0.1 ms `_`): one silence each.
    if (*id == silence && !out.empty() && phone_set.Find(out.back().label) == silence) {
      out.back().end = seg.end;
      continue;
    }
    out.push_back(std::move(seg));
  }
  return out;
}

}  // namespace lipcart::tts
