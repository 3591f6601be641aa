// `lipcart corpus synth`: writes a reference-speaker corpus (TRC + HTK labels).
#include <chrono>
#include <cstdio>

#include "commands.h"
#include "lipcart/refspeaker/reference_speaker.h"

namespace lipcart::cli {
namespace {

struct CorpusArgs {
  std::string out;
  int utterances = 200;
  int words = 8;
  uint64_t seed = 1;
  bool clean = false;
};

int RunCorpusSynth(const CorpusArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  refspeaker::SpeakerOptions options =
      a.clean ? refspeaker::SpeakerOptions::NoiseFree() : refspeaker::SpeakerOptions{};
  int64_t frames = 0;
  for (int i = 0; i < a.utterances; ++i) {
    const uint64_t seed = a.seed * 1000003ull + static_cast<uint64_t>(i);
    char id[32];
    std::snprintf(id, sizeof id, "utt%05d", i);
    const auto phones = refspeaker::RandomPhoneSequence(a.words, seed);
    auto utt = refspeaker::Speak(id, phones, seed, options);
    if (!utt.ok()) return Fail(utt.status().WithContext(id));
    frames += utt->track.num_frames();
    if (auto st = refspeaker::WriteUtterance(*utt, a.out); !st.ok()) return Fail(st);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("wrote %d utterances (%lld frames, %.1f s of speech) to %s in %.2f s\n", a.utterances,
              static_cast<long long>(frames), frames / options.rate.hz(), a.out.c_str(), s);
  return 0;
}

}  // namespace

void AddCorpusCommand(CLI::App& app, int* exit_code) {
  CLI::App* corpus = app.add_subcommand("corpus", "Corpus tools");
  corpus->require_subcommand(1);
  auto args = std::make_shared<CorpusArgs>();
  CLI::App* synth = corpus->add_subcommand(
      "synth",
      "Generate a synthetic reference-speaker corpus (random English-like phone sequences)");
  synth->add_option("--out", args->out, "Output directory")->required();
  synth->add_option("--utterances", args->utterances, "Number of utterances")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  synth->add_option("--words", args->words, "Words per utterance")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  synth->add_option("--seed", args->seed, "Random seed")->capture_default_str();
  synth->add_flag("--clean", args->clean, "No sensor noise or head motion");
  synth->callback([args, exit_code] { *exit_code = RunCorpusSynth(*args); });
}

}  // namespace lipcart::cli
