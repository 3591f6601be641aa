// Track resampling: Gaussian anti-alias filter (downsampling only), then Catmull-Rom reads at
// the exact target frame times. The per-frame interpolation weights are computed once and
// shared by all columns; filtering is done per block of output frames, so the only extra
// memory is a few small buffers.
#include "lipcart/resample.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace lipcart {
namespace {

// Normalized Gaussian taps w[0..2r] for offsets -r..r.
std::vector<double> GaussianKernel(double sigma, int* radius) {
  const int r = static_cast<int>(std::ceil(4.0 * sigma));
  std::vector<double> w(2 * r + 1);
  double sum = 0;
  for (int k = -r; k <= r; ++k) {
    w[k + r] = std::exp(-0.5 * (static_cast<double>(k) * k) / (sigma * sigma));
    sum += w[k + r];
  }
  for (double& x : w) x /= sum;
  *radius = r;
  return w;
}

constexpr double kMaxRateRatio = 1e4;

struct Tap {
  int64_t i[4];  // source sample indices, already clamped to the track
  double w[4];   // Catmull-Rom weights for them
};

}  // namespace

Result<MarkerTrack> ResampleTrack(const MarkerTrack& track, FrameRate target) {
  const int64_t n = track.num_frames();
  const double src_hz = track.rate_hz;
  if (n == 0 || track.positions.cols() == 0) {
    return InvalidArgumentError("cannot resample an empty track");
  }
  if (track.positions.cols() != 3 * static_cast<int64_t>(track.num_markers())) {
    return InvalidArgumentError("track has " + std::to_string(track.positions.cols()) +
                                " columns for " + std::to_string(track.num_markers()) +
                                " markers; expected 3 per marker");
  }
  if (!std::isfinite(src_hz) || src_hz <= 0) {
    return InvalidArgumentError("cannot resample a track with non-positive rate " +
                                std::to_string(src_hz) + " Hz");
  }
  if (!target.valid()) {
    return InvalidArgumentError("invalid target frame rate " + std::to_string(target.num) + "/" +
                                std::to_string(target.den));
  }
  const double dst_hz = target.hz();
  // Past these limits the filter or the output would be absurdly large: rates this far
  // apart mean the header's rate is wrong, not that the caller wants the result.
  if (src_hz > kMaxRateRatio * dst_hz || src_hz * kMaxRateRatio < dst_hz) {
    return OutOfRangeError("source rate " + std::to_string(src_hz) + " Hz is too far from the " +
                           "target rate " + std::to_string(dst_hz) + " Hz to resample");
  }
  MarkerTrack out;
  out.marker_names = track.marker_names;
  out.rate_hz = dst_hz;
  if (std::abs(src_hz - dst_hz) <= 1e-9 * dst_hz) {
    out.positions = track.positions;  // same rate: no filtering, no interpolation error
    return out;
  }

  // Output frames: every n with FrameSeconds(n) <= last source time (+1e-9 for rounding).
  const double last_time = static_cast<double>(n - 1) / src_hz + 1e-9;
  if (last_time * dst_hz >= std::numeric_limits<int>::max() - 1) {
    return OutOfRangeError("resampled track would have more than 2^31 frames");
  }
  int64_t last = static_cast<int64_t>(std::floor(last_time * dst_hz));
  while (last > 0 && target.FrameSeconds(last) > last_time) --last;
  while (target.FrameSeconds(last + 1) <= last_time) ++last;
  const int64_t out_frames = last + 1;

  std::vector<Tap> taps(static_cast<size_t>(out_frames));
  for (int64_t f = 0; f < out_frames; ++f) {
    const double u = target.FrameSeconds(f) * src_hz;  // position in source samples
    const double base = std::floor(u);
    const double t = u - base;
    const auto i1 = static_cast<int64_t>(base);
    Tap& tap = taps[f];
    for (int k = 0; k < 4; ++k) tap.i[k] = std::clamp<int64_t>(i1 - 1 + k, 0, n - 1);
    const double t2 = t * t, t3 = t2 * t;
    tap.w[0] = 0.5 * (-t + 2 * t2 - t3);
    tap.w[1] = 0.5 * (2 - 5 * t2 + 3 * t3);
    tap.w[2] = 0.5 * (t + 4 * t2 - 3 * t3);
    tap.w[3] = 0.5 * (-t2 + t3);
  }

  const bool downsample = src_hz > dst_hz;
  int radius = 0;
  std::vector<double> kernel{1.0};
  // sigma = 0.5 / target_hz seconds, in source samples.
  if (downsample) kernel = GaussianKernel(0.5 / dst_hz * src_hz, &radius);

  // Blocks of output frames, all columns per block: the taps, the source span and its
  // filtered copy stay in cache, and only the samples the cubic reads are filtered.
  constexpr int64_t kBlock = 1024;
  std::vector<double> padded, filtered;
  out.positions.resize(out_frames, track.positions.cols());
  for (int64_t b = 0; b < out_frames; b += kBlock) {
    const int64_t e = std::min(out_frames, b + kBlock);
    const int64_t lo = taps[b].i[0], hi = taps[e - 1].i[3];  // indices never decrease
    const int64_t span = hi - lo + 1;
    padded.resize(static_cast<size_t>(span + 2 * radius));
    filtered.resize(static_cast<size_t>(span));
    for (Eigen::Index c = 0; c < track.positions.cols(); ++c) {
      const double* column = track.positions.col(c).data();
      // padded[m] = column[clamp(lo - radius + m)]: ends repeat past either edge.
      for (int64_t m = 0; m < span + 2 * radius; ++m) {
        padded[m] = column[std::clamp<int64_t>(lo - radius + m, 0, n - 1)];
      }
      // Tap-major order: each inner loop is a vectorizable axpy.
      std::fill(filtered.begin(), filtered.end(), 0.0);
      for (int k = 0; k <= 2 * radius; ++k) {
        const double wk = kernel[k];
        const double* src = padded.data() + k;
        for (int64_t j = 0; j < span; ++j) filtered[j] += wk * src[j];
      }
      const double* x = filtered.data();  // x[i - lo] is filtered source sample i
      double* dst = out.positions.col(c).data();
      for (int64_t f = b; f < e; ++f) {
        const Tap& tap = taps[f];
        dst[f] = tap.w[0] * x[tap.i[0] - lo] + tap.w[1] * x[tap.i[1] - lo] +
                 tap.w[2] * x[tap.i[2] - lo] + tap.w[3] * x[tap.i[3] - lo];
      }
    }
  }
  return out;
}

}  // namespace lipcart
