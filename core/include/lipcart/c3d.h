// C3D motion-capture files (the C3D User Guide, c3d.org): the standard binary format of
// motion-capture and biomechanics tools. docs/viewer.md says which readers this writer's output
// was checked with (and which were not available).
//
// The writer produces an Intel (processor type 84), floating-point C3D: a 512-byte header
// block, the parameter section (groups POINT, ANALOG with USED = 0, and TRIAL), then one
// record per frame of x, y, z, residual floats per marker, in mm. A marker with a NaN
// coordinate in a frame is written as an invalid point: 0, 0, 0 and residual -1, as the
// guide specifies; every other point has residual 0. More than 65535 frames do not fit the
// 16-bit POINT:FRAMES and header fields: the writer then stores 65535 there and the real
// frame range in TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD (two 16-bit words, low first),
// the convention the guide documents for long trials.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "lipcart/marker_track.h"
#include "lipcart/status.h"

namespace lipcart {

// The bytes of a C3D file. Errors (InvalidArgument): no markers, a non-positive or
// non-finite rate, more than 255 markers (POINT:LABELS is one parameter, whose dimensions are
// bytes), a marker name longer than 255 bytes, more frames than 2^31 - 1, or a finite
// coordinate outside the float range.
Result<std::string> FormatC3d(const MarkerTrack& track);
Status WriteC3dFile(const MarkerTrack& track, const std::filesystem::path& path);

// Reads C3D written by FormatC3d and by other tools that write Intel floating-point or
// integer 3-D data (analog data is skipped), in mm (POINT:UNITS mm, cm or m; other units are
// an error). Invalid points (negative residual) read as NaN.
// For round-trip tests and for importing mocap; errors (DataLoss) name the byte offset.
Result<MarkerTrack> ParseC3d(std::string_view bytes, std::string_view source);
Result<MarkerTrack> ReadC3dFile(const std::filesystem::path& path);

}  // namespace lipcart
