// Corpus input speed: TRC parsing and resampling, for sizes a training corpus has.
#include <benchmark/benchmark.h>

#include "lipcart/resample.h"
#include "lipcart/trc.h"

namespace lipcart {
namespace {

MarkerTrack Ramp(int frames, double rate) {
  MarkerTrack t;
  for (int m = 0; m < 58; ++m) t.marker_names.push_back(std::string("M").append(std::to_string(m)));
  t.rate_hz = rate;
  t.positions = Eigen::VectorXd::LinSpaced(frames, -50, 50).replicate(1, 3 * 58);
  return t;
}

// Ten minutes of 58 markers at 60 Hz.
void BM_ParseTrc(benchmark::State& state) {
  const std::string text = FormatTrc(Ramp(10 * 60 * 60, 60.0), "bench.trc");
  for (auto _ : state) {
    auto r = ParseTrc(text, "bench.trc");
    benchmark::DoNotOptimize(r);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_ParseTrc)->Unit(benchmark::kMillisecond);

// Ten minutes of 58 markers from 100 Hz to 59.94 Hz (low-pass and cubic).
void BM_ResampleTrack(benchmark::State& state) {
  const MarkerTrack in = Ramp(10 * 60 * 100, 100.0);
  for (auto _ : state) {
    auto r = ResampleTrack(in, FrameRate{});
    benchmark::DoNotOptimize(r);
  }
  state.counters["source frames/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 60000, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ResampleTrack)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lipcart
