// OpenSim TRC marker files (PathFileType 4), as written by OpenSim's TRCFileAdapter and by
// motion-capture exporters: five header lines, then one row per frame of
// `Frame#  Time  x1 y1 z1  x2 y2 z2 ...`, tab separated.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "lipcart/marker_track.h"
#include "lipcart/status.h"

namespace lipcart {

// Parses TRC text. Any number of markers, any sample rate. Positions are converted to mm
// from the header's Units (mm, cm, m). `source` names the file in error messages, which
// have the form "<source>:<line>: <what>". Rejected: empty input, a missing or malformed
// header, NumMarkers or NumFrames disagreeing with the data, wrong column counts, numbers
// that do not parse, infinite samples, non-positive rates, unknown units. A missing sample,
// written as NaN or (in tab-separated rows) as an empty field, is kept as NaN: the corpus
// loader fills short gaps and excludes long ones (gap_fill.h).
Result<MarkerTrack> ParseTrc(std::string_view text, std::string_view source);
Result<MarkerTrack> ReadTrcFile(const std::filesystem::path& path);

// Formats a track as TRC in mm with 6 decimals; `file_name` goes on the first line.
// Row f's time column is f / rate_hz.
std::string FormatTrc(const MarkerTrack& track, std::string_view file_name);
Status WriteTrcFile(const MarkerTrack& track, const std::filesystem::path& path);

// CSV with a header `time,<m>_x,<m>_y,<m>_z,...` and one row per frame, times in seconds.
std::string FormatMarkerCsv(const MarkerTrack& track);
Status WriteMarkerCsvFile(const MarkerTrack& track, const std::filesystem::path& path);

}  // namespace lipcart
