// Helpers for the `lipcart say` tests: run the CLI, read its outputs, measure the lips.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lipcart/labels.h"
#include "lipcart/marker_track.h"
#include "lipcart/tts/subprocess.h"

namespace lipcart::tts::testing {

inline constexpr char kSentence[] = "The birch canoe slid on the smooth planks.";

// A fresh (emptied) directory in the build tree's test work dir, named after `name`.
std::filesystem::path FreshDir(const std::string& name);

// Runs the lipcart CLI with `args` (optionally with PATH set to `path_env`); never fails:
// a process that cannot start comes back with exit_code -1 and the reason in stderr_text.
ProcessOutput RunLipcart(const std::vector<std::string>& args, const std::string& path_env = "");

// Lip aperture per frame: the 3-D distance between UpperLipInnerCenter and
// LowerLipInnerCenter (the inner contour's midline, where the lips touch), in mm.
std::vector<double> InnerAperture(const MarkerTrack& track);

// Frames whose time lies in [start, end).
std::vector<int> FramesIn(const MarkerTrack& track, Ticks start, Ticks end);

}  // namespace lipcart::tts::testing
