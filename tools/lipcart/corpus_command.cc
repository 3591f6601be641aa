// `lipcart corpus synth`: writes a reference-speaker corpus (TRC + HTK labels), either from
// random English-like phone sequences or from a directory of timed phone files (--labels).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "lipcart/labels.h"
#include "lipcart/refspeaker/reference_speaker.h"

namespace lipcart::cli {
namespace {

namespace fs = std::filesystem;

struct CorpusArgs {
  std::string out;
  std::string labels;  // directory of .lab files; empty for random text
  int utterances = 200;
  int words = 8;
  uint64_t seed = 1;
  bool clean = false;
  // Nuisance levels (SpeakerOptions); negative: the generator's default.
  double smile_probability = -1, head_rotation_deg = -1, head_translation_mm = -1;
  // Set when --utterances or --words was given (they only apply to random text).
  const CLI::Option* utterances_opt = nullptr;
  const CLI::Option* words_opt = nullptr;
};

// The speaker seed of utterance `id`: FNV-1a over the 8 bytes of `seed` (little-endian) and
// then the id. It depends on the id, not on the file's position in the directory, so adding
// or removing a label file leaves every other utterance's track unchanged.
uint64_t UtteranceSeed(uint64_t seed, const std::string& id) {
  uint64_t h = 0xcbf29ce484222325ull;
  auto add = [&h](unsigned char byte) {
    h ^= byte;
    h *= 0x100000001b3ull;
  };
  for (int i = 0; i < 8; ++i) add(static_cast<unsigned char>(seed >> (8 * i)));
  for (char c : id) add(static_cast<unsigned char>(c));
  return h;
}

struct Totals {
  int utterances = 0;
  int64_t frames = 0;
};

Status SpeakAndWrite(const std::string& id, const std::vector<LabelSegment>& phones, uint64_t seed,
                     const refspeaker::SpeakerOptions& options, const std::string& out,
                     Totals* totals) {
  auto utt = refspeaker::Speak(id, phones, seed, options);
  if (!utt.ok()) return utt.status();
  LIPCART_RETURN_IF_ERROR(refspeaker::WriteUtterance(*utt, out));
  ++totals->utterances;
  totals->frames += utt->track.num_frames();
  return Status::Ok();
}

Status SynthRandom(const CorpusArgs& a, const refspeaker::SpeakerOptions& options, Totals* totals) {
  for (int i = 0; i < a.utterances; ++i) {
    const uint64_t seed = a.seed * 1000003ull + static_cast<uint64_t>(i);
    char id[32];
    std::snprintf(id, sizeof id, "utt%05d", i);
    const auto phones = refspeaker::RandomPhoneSequence(a.words, seed);
    LIPCART_RETURN_IF_ERROR(
        SpeakAndWrite(id, phones, seed, options, a.out, totals).WithContext(id));
  }
  return Status::Ok();
}

// Every DIR/*.lab in name order; the file stem is the utterance id.
Status SynthFromLabels(const CorpusArgs& a, const refspeaker::SpeakerOptions& options,
                       Totals* totals) {
  std::error_code ec;
  if (!fs::is_directory(a.labels, ec)) {
    return NotFoundError("--labels " + a.labels + " is not a directory");
  }
  // Writing into the label directory would replace its files by the rescaled labels.
  if (fs::exists(a.out, ec) && fs::equivalent(a.labels, a.out, ec)) {
    return InvalidArgumentError("--out must not be the --labels directory " + a.labels);
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(a.labels, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".lab") {
      files.push_back(entry.path());
    }
  }
  if (ec) return IoError("cannot list " + a.labels + ": " + ec.message());
  if (files.empty()) return NotFoundError("no .lab files in " + a.labels);
  std::sort(files.begin(), files.end());
  for (const fs::path& path : files) {
    const std::string id = path.stem().string();
    auto labels = ReadHtkLabelFile(path);
    if (!labels.ok()) return labels.status();
    LIPCART_RETURN_IF_ERROR(
        SpeakAndWrite(id, *labels, UtteranceSeed(a.seed, id), options, a.out, totals)
            .WithContext(path.string()));
  }
  return Status::Ok();
}

int RunCorpusSynth(const CorpusArgs& a) {
  if (!a.labels.empty() && (a.utterances_opt->count() > 0 || a.words_opt->count() > 0)) {
    return Fail(InvalidArgumentError(
        "--labels takes the utterances from the label files; it cannot be combined with "
        "--utterances or --words (those are for random text)"));
  }
  const auto t0 = std::chrono::steady_clock::now();
  refspeaker::SpeakerOptions options =
      a.clean ? refspeaker::SpeakerOptions::NoiseFree() : refspeaker::SpeakerOptions{};
  if (a.smile_probability >= 0) options.smile_probability = a.smile_probability;
  if (a.head_rotation_deg >= 0) options.head_rotation_deg = a.head_rotation_deg;
  if (a.head_translation_mm >= 0) options.head_translation_mm = a.head_translation_mm;
  Totals totals;
  const Status st =
      a.labels.empty() ? SynthRandom(a, options, &totals) : SynthFromLabels(a, options, &totals);
  if (!st.ok()) return Fail(st);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double speech_s = static_cast<double>(totals.frames) / options.rate.hz();
  std::printf("wrote %d utterances (%lld frames, %.1f s = %.1f min of speech) to %s in %.2f s\n",
              totals.utterances, static_cast<long long>(totals.frames), speech_s, speech_s / 60.0,
              a.out.c_str(), s);
  return 0;
}

}  // namespace

void AddCorpusCommand(CLI::App& app, int* exit_code) {
  CLI::App* corpus = app.add_subcommand("corpus", "Corpus tools");
  corpus->require_subcommand(1);
  auto args = std::make_shared<CorpusArgs>();
  CLI::App* synth = corpus->add_subcommand(
      "synth",
      "Generate a synthetic reference-speaker corpus, from the timed phones of --labels DIR "
      "(one utterance per DIR/*.lab, id = file name) or from random English-like phone "
      "sequences");
  synth->add_option("--out", args->out, "Output directory")->required();
  synth->add_option("--labels", args->labels,
                    "Directory of HTK .lab files to speak (e.g. models/refspeaker/labels)");
  args->utterances_opt =
      synth->add_option("--utterances", args->utterances, "Number of random utterances")
          ->capture_default_str()
          ->check(CLI::Range(1, 1000000));
  args->words_opt = synth->add_option("--words", args->words, "Words per random utterance")
                        ->capture_default_str()
                        ->check(CLI::Range(1, 1000));
  synth->add_option("--seed", args->seed, "Random seed")->capture_default_str();
  synth->add_flag("--clean", args->clean, "No sensor noise or head motion");
  synth
      ->add_option("--smile-probability", args->smile_probability,
                   "Share of utterances with a smile (default 0.06)")
      ->check(CLI::Range(0.0, 1.0));
  synth
      ->add_option("--head-rotation", args->head_rotation_deg,
                   "Peak head rotation per axis, deg (default 0.5)")
      ->check(CLI::Range(0.0, 30.0));
  synth
      ->add_option("--head-translation", args->head_translation_mm,
                   "Peak head translation per axis, mm (default 0.5)")
      ->check(CLI::Range(0.0, 100.0));
  synth->callback([args, exit_code] { *exit_code = RunCorpusSynth(*args); });
}

}  // namespace lipcart::cli
