// One entry point for writing a marker track in any export format, chosen by the file's
// extension, so the CLIs (`lipcart synth`, `lipcart-client animate`, `lipcart say`) share
// one list of formats. docs/viewer.md describes each format, its units and axes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lipcart/marker_track.h"
#include "lipcart/status.h"
#include "lipcart/track_json.h"

namespace lipcart {

struct TrackFileOptions {
  // The utterance's timed phones (seconds). Written by .json only; other formats ignore them.
  std::vector<TrackPhone> phones;
};

// The extensions WriteTrackFile accepts, lowercase with the dot: .trc .csv .json .c3d .gltf .glb.
const std::vector<std::string>& SupportedTrackExtensions();

// Writes `track` to `path` in the format named by its extension, matched in any case:
//   .trc  OpenSim TRC, mm (trc.h)          .csv   time + x/y/z columns, mm (trc.h)
//   .json lipcart track JSON, mm (track_json.h)
//   .c3d  C3D, float data, mm (c3d.h)      .gltf/.glb  glTF 2.0 animation, metres (gltf.h)
// An unknown or missing extension is an InvalidArgument error listing the supported ones.
Status WriteTrackFile(const MarkerTrack& track, const std::filesystem::path& path,
                      const TrackFileOptions& options = {});

// Whether WriteTrackFile would accept `path` (checks only the extension), as an error naming
// the supported extensions; lets a CLI fail before it synthesizes anything.
Status CheckTrackFileExtension(const std::filesystem::path& path);

}  // namespace lipcart
