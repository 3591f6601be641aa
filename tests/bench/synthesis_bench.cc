// Synthesis throughput: frames per second on one core for 174-dim output, end to end
// (tree walks, spline, inverse KLT), beside its parts so the compute bound is visible.
#include <benchmark/benchmark.h>

#include <memory>

#include "lipcart/corpus.h"
#include "lipcart/refspeaker/reference_speaker.h"
#include "lipcart/synthesizer.h"
#include "lipcart/trainer.h"

namespace lipcart {
namespace {

std::shared_ptr<const Synthesizer> BenchSynthesizer() {
  static std::shared_ptr<const Synthesizer> synth = [] {
    std::vector<Utterance> utts;
    const PhoneSet& phones = DefaultEnglishPhoneSet();
    for (int i = 0; i < 120; ++i) {
      auto u = refspeaker::Speak(std::string("u").append(std::to_string(i)), refspeaker::RandomPhoneSequence(8, i), i);
      auto timed = LabelsToPhones(u->labels, phones, "bench");
      utts.push_back({u->id, std::move(u->track), std::move(timed).value()});
    }
    CorpusOptions copt;
    auto corpus = MakeCorpus(std::move(utts), copt);
    auto model = Train(*corpus, phones, DefaultQuestions(phones), TrainingOptions{});
    return std::make_shared<const Synthesizer>(
        std::make_shared<const Model>(std::move(model).value()));
  }();
  return synth;
}

std::vector<TimedPhone> LongSequence(const PhoneSet& phones, int words) {
  std::vector<TimedPhone> out;
  for (const auto& seg : refspeaker::RandomPhoneSequence(words, 77)) {
    out.push_back({*phones.Find(seg.label), seg.start, seg.end});
  }
  return out;
}

void BM_SynthesisEndToEnd(benchmark::State& state) {
  auto synth = BenchSynthesizer();
  const auto phones = LongSequence(synth->model().phones, 400);
  std::vector<float> frame(static_cast<size_t>(synth->model().output_dims()));
  int64_t frames = 0;
  for (auto _ : state) {
    auto stream = SynthesisStream::Create(synth).value();
    for (const auto& p : phones) (void)stream->Push(p);
    (void)stream->Finish();
    while (stream->Next(frame.data())) ++frames;
    benchmark::DoNotOptimize(frame.data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["dims"] = static_cast<double>(frame.size());
}
BENCHMARK(BM_SynthesisEndToEnd)->Unit(benchmark::kMillisecond);

// The inverse KLT alone (174 x 20 matrix-vector product plus the mean): the bound.
void BM_InverseKltOnly(benchmark::State& state) {
  auto synth = BenchSynthesizer();
  const Eigen::MatrixXf& basis = synth->basis();
  const Eigen::VectorXf& mean = synth->mean();
  Eigen::VectorXf c = Eigen::VectorXf::Random(basis.cols());
  std::vector<float> frame(static_cast<size_t>(basis.rows()));
  for (auto _ : state) {
    Eigen::Map<Eigen::VectorXf> out(frame.data(), basis.rows());
    out.noalias() = basis * c;
    out += mean;
    benchmark::DoNotOptimize(frame.data());
    c(0) += 1e-3f;
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InverseKltOnly);

// Frame pulls only, after the phones are in (spline + inverse KLT per frame).
void BM_SynthesisFramesOnly(benchmark::State& state) {
  auto synth = BenchSynthesizer();
  const auto phones = LongSequence(synth->model().phones, 400);
  std::vector<float> frame(static_cast<size_t>(synth->model().output_dims()));
  int64_t frames = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto stream = SynthesisStream::Create(synth).value();
    for (const auto& p : phones) (void)stream->Push(p);
    (void)stream->Finish();
    state.ResumeTiming();
    while (stream->Next(frame.data())) ++frames;
    benchmark::DoNotOptimize(frame.data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SynthesisFramesOnly)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lipcart

BENCHMARK_MAIN();
