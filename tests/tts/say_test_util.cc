#include "say_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lipcart::tts::testing {

std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(LIPCART_TEST_WORK_DIR) / ("tmp-" + name);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir);
  return dir;
}

ProcessOutput RunLipcart(const std::vector<std::string>& args, const std::string& path_env) {
  std::vector<std::string> argv;
  if (!path_env.empty()) argv = {"/usr/bin/env", "PATH=" + path_env};
  argv.push_back(LIPCART_CLI);
  argv.insert(argv.end(), args.begin(), args.end());
  auto out = RunProcess(argv, "", 120.0);
  if (!out.ok()) {
    ProcessOutput failed;
    failed.stderr_text = out.status().ToString();
    return failed;
  }
  return *out;
}

std::vector<double> InnerAperture(const MarkerTrack& track) {
  const int up = track.FindMarker("UpperLipInnerCenter");
  const int lo = track.FindMarker("LowerLipInnerCenter");
  std::vector<double> out;
  if (up < 0 || lo < 0) return out;
  for (int f = 0; f < track.num_frames(); ++f) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = track.positions(f, 3 * up + a) - track.positions(f, 3 * lo + a);
      d2 += d * d;
    }
    out.push_back(std::sqrt(d2));
  }
  return out;
}

std::vector<int> FramesIn(const MarkerTrack& track, Ticks start, Ticks end) {
  std::vector<int> out;
  for (int f = 0; f < track.num_frames(); ++f) {
    const double t = f / track.rate_hz;
    if (t >= TicksToSeconds(start) && t < TicksToSeconds(end)) out.push_back(f);
  }
  return out;
}

}  // namespace lipcart::tts::testing
