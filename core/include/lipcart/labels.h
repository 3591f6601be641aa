// Phone label files: HTK `.lab` and Praat TextGrid. Both yield raw labelled segments; the
// phone set decides later whether a label is a known phone.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/status.h"
#include "lipcart/timing.h"

namespace lipcart {

struct LabelSegment {
  Ticks start = 0;    // 100 ns units
  Ticks end = 0;      // 100 ns units, > start
  std::string label;  // as written in the file
  int line = 0;       // 1-based line of the file it came from, for error messages
};

// HTK label text: one `start end label` per line, integer times in 100 ns units. A fourth
// column (score) and anything after it is ignored, as are blank lines and `#` comments.
// Rejected with "<source>:<line>: ...": wrong column counts, non-integer or negative times,
// end <= start, segments that are unsorted, overlapping or leave gaps, and empty files.
Result<std::vector<LabelSegment>> ParseHtkLabels(std::string_view text, std::string_view source);
Result<std::vector<LabelSegment>> ReadHtkLabelFile(const std::filesystem::path& path);
std::string FormatHtkLabels(const std::vector<LabelSegment>& segments);

// Praat TextGrid (long "ooTextFile" form, and the short form), interval tiers only. The
// phone tier is the first IntervalTier named "phones", "phone", "phonemes", "segments" or
// "phon" (case-insensitive), else the only interval tier. Times in seconds are rounded to
// the nearest 100 ns. Empty-text intervals are kept with an empty label (callers treat them
// as silence). Same contiguity rules as HTK labels; errors name the line.
Result<std::vector<LabelSegment>> ParseTextGrid(std::string_view text, std::string_view source);
Result<std::vector<LabelSegment>> ReadTextGridFile(const std::filesystem::path& path);

// Reads the whole file; a clear IoError naming the path when it cannot.
Result<std::string> ReadTextFile(const std::filesystem::path& path);
Status WriteTextFile(const std::filesystem::path& path, std::string_view text);

}  // namespace lipcart
