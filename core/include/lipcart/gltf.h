// glTF 2.0 export (Khronos glTF 2.0 specification): a marker track as an animated scene that
// Blender, three.js and any glTF viewer can play.
//
// The scene has one root node "lipcart_track" (rotation none: glTF is +Y up and its assets face
// +Z, the same as lipcart's head frame, x = speaker's left) with one child node per marker,
// named after it. Each marker node references one small shared icosahedron mesh (radius
// `marker_radius_m`) and is moved by one animation, "track", with a LINEAR translation
// channel per node over a shared time accessor (seconds, f / rate_hz, with min/max). glTF's
// unit is the metre, so mm are divided by 1000. glTF cannot store a missing sample: a NaN
// sample holds the marker's previous valid position (its first valid one at the start; a
// marker with no valid sample stays at the origin).
#pragma once

#include <filesystem>
#include <string>

#include "lipcart/marker_track.h"
#include "lipcart/status.h"

namespace lipcart {

enum class GltfContainer {
  kGltf,  // .gltf: JSON with the binary buffer embedded as a base64 data URI
  kGlb,   // .glb: the binary container (JSON chunk + BIN chunk)
};

struct GltfOptions {
  double marker_radius_m = 0.0015;  // radius of the marker sphere (m)
};

// The bytes of the file. Errors (InvalidArgument): no markers, no frames, a non-positive rate,
// a finite coordinate outside the float range.
Result<std::string> FormatGltf(const MarkerTrack& track, GltfContainer container,
                               const GltfOptions& options = {});
Status WriteGltfFile(const MarkerTrack& track, const std::filesystem::path& path,
                     GltfContainer container, const GltfOptions& options = {});

}  // namespace lipcart
