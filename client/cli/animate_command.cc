// `lipcart-client animate`: phones file -> server -> any export format written by core's
// WriteTrackFile (lipcart/track_file.h), with the same MarkerTrack as `lipcart synth` builds,
// so the files are byte-identical.
#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "commands.h"
#include "connection_flags.h"
#include "lipcart/marker_track.h"
#include "lipcart/timing.h"
#include "lipcart/track_file.h"

namespace lipcart::client::cli {
namespace {

struct AnimateArgs {
  ConnectionFlags connection;
  std::string phones, out, rate;
  bool int16 = false, stream = false;
  AnimateOptions options;
  PhoneInputOptions input;
};

// AnimateStream: phones pushed one by one while another thread receives, as a TTS engine
// would use it.
Result<Frames> AnimateStreamed(const Client& client, const std::vector<TimedPhone>& phones,
                               const AnimateOptions& options) {
  Frames frames;
  if (options.markers.empty() || !options.output_rate) {
    auto info = client.Info(options.model);
    if (!info.ok()) return info.status();
    frames.marker_names = info->marker_names;
    frames.rate = info->frame_rate;
  }
  if (!options.markers.empty()) frames.marker_names = options.markers;
  if (options.output_rate) frames.rate = *options.output_rate;
  frames.values_per_frame = 3 * static_cast<int>(frames.marker_names.size());
  auto session = client.StartSession(options);
  if (!session.ok()) return session.status();
  Status received;
  std::thread receiver([&] {
    received = session->ReceiveAll([&](const Chunk& c) {
      frames.values.insert(frames.values.end(), c.values.begin(), c.values.end());
      return Status();
    });
  });
  for (const auto& p : phones) {
    if (!session->Push({p}).ok()) break;  // the call ended; the receiver has its status
  }
  (void)session->Finish();
  receiver.join();
  if (!received.ok()) return received;
  return frames;
}

int RunAnimate(AnimateArgs& a) {
  if (const lipcart::Status st = CheckTrackFileExtension(a.out); !st.ok()) {
    return Fail(Status(Code::kInvalidArgument, "--out: " + st.message()));
  }
  if (!a.rate.empty()) {
    FrameRate r;
    if (!ParseFrameRate(a.rate.c_str(), &r)) {
      return Fail(Status(Code::kInvalidArgument, "--rate '" + a.rate + "' is not a frame rate"));
    }
    a.options.output_rate = r;
  }
  a.options.encoding = a.int16 ? Encoding::kInt16 : Encoding::kFloat32;
  auto phones = ReadPhones(a.phones, a.input);
  if (!phones.ok()) return Fail(phones.status());
  auto client = Connect(a.connection);
  if (!client.ok()) return Fail(client.status());
  auto frames =
      a.stream ? AnimateStreamed(*client, *phones, a.options) : client->Animate(*phones, a.options);
  if (!frames.ok()) return Fail(frames.status());

  MarkerTrack track;
  track.marker_names = frames->marker_names;
  track.rate_hz = frames->rate.hz();
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  track.positions = Eigen::Map<const RowMajor>(frames->values.data(), frames->num_frames(),
                                               frames->values_per_frame)
                        .cast<double>();
  // The phones go into .json tracks, with the labels as read (the server normalises case and
  // stress digits, so they can differ in case from `lipcart synth`'s .json).
  TrackFileOptions file_options;
  for (const auto& p : *phones) {
    file_options.phones.push_back({p.name, TicksToSeconds(p.start), TicksToSeconds(p.end)});
  }
  const lipcart::Status st = WriteTrackFile(track, a.out, file_options);
  if (!st.ok()) return Fail(Status(Code::kUnknown, st.ToString()));
  std::printf("wrote %s: %d frames x %d markers at %.5f Hz\n", a.out.c_str(), track.num_frames(),
              track.num_markers(), track.rate_hz);
  return 0;
}

}  // namespace

void AddAnimateCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<AnimateArgs>();
  CLI::App* cmd = app.add_subcommand("animate", "Animate a timed phone file on the server");
  AddConnectionFlags(cmd, &args->connection);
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
  cmd->add_option("--model", args->options.model, "Model name (default: the server's default)");
  cmd->add_flag("--int16", args->int16, "Receive ENCODING_INT16 chunks (decoded; lossy)");
  cmd->add_option("--marker", args->options.markers, "Output only these markers (repeatable)");
  cmd->add_option("--rate", args->rate, "Output frame rate, e.g. 59.94 or 60000/1001");
  cmd->add_option("--frames-per-chunk", args->options.frames_per_chunk,
                  "Frames per chunk (0 = server default)")
      ->check(CLI::Range(0u, 1000u));
  cmd->add_flag("--stream", args->stream, "Use AnimateStream, pushing phones one by one");
  cmd->callback([args, exit_code] { *exit_code = RunAnimate(*args); });
}

}  // namespace lipcart::client::cli
