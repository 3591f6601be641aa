// `lipcart say "TEXT" --out DIR`: text -> TTS engine (espeak-ng or Festival) -> timed phones
// in the model's set -> frames (offline, or through a lipcart server) -> wav, lab, trc, csv,
// json and an mp4 of the face with the audio. docs/say.md.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "lipcart/corpus.h"
#include "lipcart/labels.h"
#include "lipcart/phone_set.h"
#include "lipcart/render/video.h"
#include "lipcart/synthesizer.h"
#include "lipcart/track_file.h"
#include "lipcart/tts/phones.h"
#include "lipcart/tts/tts.h"
#include "lipcart/tts/wav.h"
#ifdef LIPCART_HAVE_CLIENT
#include "lipcart/client/client.h"
#endif

namespace lipcart::cli {
namespace {

struct SayArgs {
  std::string text, out, tts = "espeak", server, model, voice, basename = "say";
  std::string festival = "festival", ffmpeg = "ffmpeg", preset = "veryfast";
  int rate_wpm = 175;
  double connect_timeout_s = 5.0;
  bool no_video = false;
};

Result<tts::TtsResult> Speak(const SayArgs& a) {
  if (a.tts == "espeak") {
    tts::EspeakOptions o;
    if (!a.voice.empty()) o.voice = a.voice;
    o.rate_wpm = a.rate_wpm;
    return tts::SynthesizeEspeak(a.text, o);
  }
  if (a.tts == "festival") {
    tts::FestivalOptions o;
    o.executable = a.festival;
    if (!a.voice.empty()) o.voice = a.voice;
    return tts::SynthesizeFestival(a.text, o);
  }
  return InvalidArgumentError("--tts must be espeak or festival, got '" + a.tts + "'");
}

// Frames for `labels` with the local model.
Result<MarkerTrack> OfflineTrack(const SayArgs& a, const Model& model,
                                 const std::vector<LabelSegment>& labels) {
  auto phones = LabelsToPhones(labels, model.phones, a.tts + " phones");
  if (!phones.ok()) return phones.status();
  auto synth = std::make_shared<const Synthesizer>(std::make_shared<const Model>(model));
  return SynthesizeTrack(synth, *phones);
}

#ifdef LIPCART_HAVE_CLIENT
Status FromClient(const client::Status& s, const std::string& address) {
  return {s.code() == client::Code::kInvalidArgument ? StatusCode::kInvalidArgument
          : s.code() == client::Code::kNotFound      ? StatusCode::kNotFound
                                                     : StatusCode::kIoError,
          "server " + address + ": " + s.ToString()};
}

// Frames for `labels` from the server at a.server; *rate is the served rate.
Result<MarkerTrack> ServedTrack(const SayArgs& a, const std::vector<LabelSegment>& labels,
                                FrameRate* rate) {
  client::ClientOptions options;
  options.connect_timeout =
      std::chrono::milliseconds(static_cast<int64_t>(a.connect_timeout_s * 1000.0));
  auto c = client::Client::Connect(a.server, options);
  if (!c.ok()) return FromClient(c.status(), a.server);
  std::vector<client::TimedPhone> phones;
  phones.reserve(labels.size());
  for (const auto& l : labels) phones.push_back({l.label, l.start, l.end});
  client::AnimateOptions animate;
  animate.model = a.model;
  auto frames = c->Animate(phones, animate);
  if (!frames.ok()) return FromClient(frames.status(), a.server);
  MarkerTrack track;
  track.marker_names = frames->marker_names;
  track.rate_hz = frames->rate.hz();
  *rate = frames->rate;
  const auto n = static_cast<Eigen::Index>(frames->num_frames());
  track.positions.resize(n, frames->values_per_frame);
  for (Eigen::Index f = 0; f < n; ++f) {
    for (int v = 0; v < frames->values_per_frame; ++v) {
      track.positions(f, v) = frames->values[static_cast<size_t>(f) * frames->values_per_frame + v];
    }
  }
  return track;
}
#endif

int RunSay(const SayArgs& a) {
  namespace fs = std::filesystem;
  if (a.text.find_first_not_of(" \t\r\n") == std::string::npos) {
    return Fail(InvalidArgumentError("the text to say is empty"));
  }
  if (a.basename.empty() || a.basename.find('/') != std::string::npos || a.basename == "." ||
      a.basename == "..") {
    return Fail(InvalidArgumentError("--basename '" + a.basename + "' must be a file name"));
  }
#ifndef LIPCART_HAVE_CLIENT
  if (!a.server.empty()) {
    return Fail(
        FailedPreconditionError("--server: this lipcart was built without the client "
                                "(LIPCART_BUILD_SERVICE=OFF)"));
  }
#endif
  // Fail on an unusable output directory before any synthesis.
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec || !fs::is_directory(a.out)) {
    return Fail(IoError("--out " + a.out + ": cannot create the directory: " +
                        (ec ? ec.message() : "not a directory")));
  }
  const fs::path base = fs::path(a.out) / a.basename;
  auto file = [&](const char* ext) { return fs::path(base.string() + ext); };
  const Status probe = WriteTextFile(file(".lab"), "");
  if (!probe.ok()) return Fail(probe.WithContext("--out " + a.out + " is not writable"));

  Model model;
  if (a.server.empty()) {
    auto m = LoadModelOrDefault(a.model);
    if (!m.ok()) return Fail(m.status());
    model = std::move(m).value();
  }
  auto spoken = Speak(a);
  if (!spoken.ok()) return Fail(spoken.status());
  // With --server the server checks the phones against its model; the mapping targets the
  // default English set, which the bundled models use.
  const PhoneSet& phone_set = a.server.empty() ? model.phones : DefaultEnglishPhoneSet();
  auto labels = tts::MapToModelPhones(*spoken, phone_set);
  if (!labels.ok()) return Fail(labels.status());

  FrameRate rate = model.frame_rate;
  Result<MarkerTrack> track = InternalError("no track");
#ifdef LIPCART_HAVE_CLIENT
  if (!a.server.empty()) track = ServedTrack(a, *labels, &rate);
#endif
  if (a.server.empty()) track = OfflineTrack(a, model, *labels);
  if (!track.ok()) return Fail(track.status());

  // The .json track carries the phones too (core's track_file.h picks the format).
  TrackFileOptions track_options;
  for (const auto& l : *labels) {
    track_options.phones.push_back({l.label, TicksToSeconds(l.start), TicksToSeconds(l.end)});
  }
  for (const Status& st : {tts::WriteWavFile(file(".wav"), spoken->samples, spoken->sample_rate_hz),
                           WriteTextFile(file(".lab"), FormatHtkLabels(*labels)),
                           WriteTrackFile(*track, file(".trc"), track_options),
                           WriteTrackFile(*track, file(".csv"), track_options),
                           WriteTrackFile(*track, file(".json"), track_options)}) {
    if (!st.ok()) return Fail(st);
  }
  if (!a.no_video) {
    render::VideoOptions video;
    video.ffmpeg = a.ffmpeg;
    video.rate = rate;
    video.preset = a.preset;
    const Status st = render::EncodeVideo(*track, file(".wav"), file(".mp4"), video);
    if (!st.ok()) return Fail(st);
  }
  std::printf(
      "wrote %s.{wav,lab,trc,csv,json%s}: %s, %zu phones, %.3f s of audio at %d Hz, %d "
      "frames at %.5f Hz%s\n",
      base.string().c_str(), a.no_video ? "" : ",mp4", spoken->engine.c_str(), labels->size(),
      TicksToSeconds(spoken->AudioTicks()), spoken->sample_rate_hz, track->num_frames(),
      track->rate_hz, a.server.empty() ? "" : (" from " + a.server).c_str());
  return 0;
}

}  // namespace

void AddSayCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<SayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "say", "Speak TEXT with a TTS engine and write its audio, phones, frames and a video");
  cmd->add_option("text", args->text, "The text to say")->required();
  cmd->add_option("--out", args->out, "Output directory (created if needed)")->required();
  cmd->add_option("--tts", args->tts, "TTS engine: espeak (libespeak-ng) or festival")
      ->capture_default_str()
      ->check(CLI::IsMember({"espeak", "festival"}));
  cmd->add_option("--server", args->server,
                  "Animate through the lipcart server at this address (default: offline)");
  cmd->add_option("--model", args->model,
                  "Offline: model file (default: the bundled model); with --server: the "
                  "server's model name (default: its default)");
  cmd->add_option("--voice", args->voice, "TTS voice (espeak: en-us; festival: kal_diphone)");
  cmd->add_option("--wpm", args->rate_wpm, "espeak speaking rate (words per minute)")
      ->capture_default_str()
      ->check(CLI::Range(80, 450));
  cmd->add_option("--connect-timeout", args->connect_timeout_s,
                  "With --server: how long to wait for the server (s)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 600.0));
  cmd->add_option("--basename", args->basename, "Output file name stem")->capture_default_str();
  cmd->add_option("--festival", args->festival, "Festival executable (name on PATH or path)")
      ->capture_default_str();
  cmd->add_option("--ffmpeg", args->ffmpeg, "ffmpeg executable (name on PATH or path)")
      ->capture_default_str();
  cmd->add_option("--preset", args->preset, "libx264 preset")->capture_default_str();
  cmd->add_flag("--no-video", args->no_video, "Write everything but the .mp4");
  cmd->callback([args, exit_code] { *exit_code = RunSay(*args); });
}

}  // namespace lipcart::cli
