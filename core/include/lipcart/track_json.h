// The lipcart track JSON format: a marker track (and optionally its timed phones) as one JSON
// object, for the browser viewer (client/web) and for tools that would rather not parse TRC.
//
//   {"format":"lipcart-track","version":1,"rate_hz":59.94005994005994,"units":"mm",
//    "markers":["Forehead",...],"frame_count":N,
//    "frames":[[x,y,z, x,y,z, ...], ...],          // N rows of 3 * markers numbers, mm
//    "phones":[{"phone":"b","start":0.12,"end":0.2}, ...]}   // optional, seconds
//
// Frame f is at time f / rate_hz seconds. Coordinates are written as the shortest decimal
// that reads back as the same float (the service streams floats), so a track written and
// read back equals its float-rounded self exactly. A missing sample (NaN) is written as
// `null` and read back as NaN. docs/viewer.md describes the format and its axes.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/marker_track.h"
#include "lipcart/status.h"

namespace lipcart {

// One timed phone of the track's utterance, in seconds.
struct TrackPhone {
  std::string phone;
  double start_s = 0.0;
  double end_s = 0.0;
};

struct TrackWithPhones {
  MarkerTrack track;
  std::vector<TrackPhone> phones;  // empty when the file has no "phones"
};

std::string FormatTrackJson(const MarkerTrack& track, const std::vector<TrackPhone>& phones = {});
Status WriteTrackJsonFile(const MarkerTrack& track, const std::filesystem::path& path,
                          const std::vector<TrackPhone>& phones = {});

// Parses track JSON. Errors have the form "<source>:<line>: <what>" and name the field and
// the frame/marker/phone index. Rejected: malformed JSON (including NaN/Infinity literals and
// truncated files), a "format" other than "lipcart-track", a version other than 1, units
// other than "mm", a missing or non-positive rate, marker names that are empty or repeated,
// a frame_count disagreeing with the frames, a frame whose width is not 3 * markers,
// non-numeric or out-of-float-range coordinates, and phones with negative, reversed or
// non-numeric times or an empty name.
Result<TrackWithPhones> ParseTrackJson(std::string_view text, std::string_view source);
Result<TrackWithPhones> ReadTrackJsonFile(const std::filesystem::path& path);

}  // namespace lipcart
