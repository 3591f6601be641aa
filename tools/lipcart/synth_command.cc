// `lipcart synth`: timed phones -> frames in any export format (lipcart/track_file.h), offline.
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "lipcart/corpus.h"
#include "lipcart/labels.h"
#include "lipcart/model_io.h"
#include "lipcart/synthesizer.h"
#include "lipcart/track_file.h"

namespace lipcart::cli {
namespace {

struct SynthArgs {
  std::string model, phones, out, rate, interpolation = "catmull-rom";
  std::vector<std::string> markers;
  SynthesisOptions options;
  PhoneInputOptions input;
};

int RunSynth(SynthArgs& a) {
  auto model = LoadModelOrDefault(a.model);
  if (!model.ok()) return Fail(model.status());
  if (const Status st = CheckTrackFileExtension(a.out); !st.ok()) {
    return Fail(st.WithContext("--out"));
  }
  if (!a.rate.empty()) {
    FrameRate r;
    if (!ParseFrameRate(a.rate.c_str(), &r)) {
      return Fail(InvalidArgumentError("--rate '" + a.rate + "' is not a frame rate"));
    }
    a.options.output_rate = r;
  }
  a.options.interpolation =
      a.interpolation == "linear" ? Interpolation::kLinear : Interpolation::kCatmullRom;
  for (const auto& name : a.markers) {
    const auto& names = model->marker_names;
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      return Fail(NotFoundError("--marker '" + name + "' is not in the model"));
    a.options.markers.push_back(static_cast<int>(it - names.begin()));
  }
  auto labels = ReadPhoneFile(a.phones, a.input);
  if (!labels.ok()) return Fail(labels.status());
  auto phones = LabelsToPhones(*labels, model->phones, a.phones);
  if (!phones.ok()) return Fail(phones.status());
  TrackFileOptions file_options;  // the phones go into .json tracks, for the viewer
  for (const TimedPhone& p : *phones) {
    file_options.phones.push_back(
        {model->phones.name(p.phone), TicksToSeconds(p.start), TicksToSeconds(p.end)});
  }
  auto synth =
      std::make_shared<const Synthesizer>(std::make_shared<const Model>(std::move(model).value()));
  auto track = SynthesizeTrack(synth, *phones, a.options);
  if (!track.ok()) return Fail(track.status().WithContext(a.phones));
  const Status st = WriteTrackFile(*track, a.out, file_options);
  if (!st.ok()) return Fail(st);
  std::printf("wrote %s: %d frames x %d markers at %.5f Hz\n", a.out.c_str(), track->num_frames(),
              track->num_markers(), track->rate_hz);
  return 0;
}

}  // namespace

void AddSynthCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand("synth", "Synthesize marker frames for a timed phone file");
  cmd->add_option("--model", args->model, "Model file (default: the bundled default model)");
  cmd->add_option("--phones", args->phones,
                  "Timed phones: .lab (HTK), .TextGrid, .pho (MBROLA), .json, .marks/.jsonl "
                  "(speech marks); docs/phone-input.md")
      ->required();
  cmd->add_option("--phone-map", args->input.phone_map,
                  "Label set of --phones: none (the model's), espeak, festival, timit, ipa, or a "
                  ".tsv table")
      ->capture_default_str();
  cmd->add_option("--last-phone-ms", args->input.speech_marks.last_phone_ms,
                  "Speech marks: duration of the last phoneme (ms)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 60000.0));
  cmd->add_option("--out", args->out, "Output .trc, .csv, .json, .c3d, .gltf or .glb")->required();
  cmd->add_option("--rate", args->rate, "Output frame rate (default: the model's)");
  cmd->add_option("--interpolation", args->interpolation, "catmull-rom or linear")
      ->capture_default_str()
      ->check(CLI::IsMember({"catmull-rom", "linear"}));
  cmd->add_option("--marker", args->markers, "Output only these markers (repeatable)");
  cmd->add_option("--silence-hold", args->options.silence_hold_min_s,
                  "Hold the rest pose in silences longer than this (s); 0 = off")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  cmd->add_option("--gain", args->options.articulation_gain, "Articulation gain (1 = paper)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 10.0));
  cmd->callback([args, exit_code] { *exit_code = RunSynth(*args); });
}

}  // namespace lipcart::cli
