#include "lipcart/render/video.h"

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/tts/subprocess.h"

namespace lipcart::render {

Status EncodeVideo(const MarkerTrack& track, const std::filesystem::path& wav,
                   const std::filesystem::path& mp4, const VideoOptions& options) {
  if (!options.rate.valid()) return InvalidArgumentError("video: invalid frame rate");
  if (std::abs(track.rate_hz - options.rate.hz()) > 1e-6 * options.rate.hz()) {
    return InvalidArgumentError("video: the track is at " + std::to_string(track.rate_hz) +
                                " Hz but the video rate is " + std::to_string(options.rate.hz()) +
                                " Hz");
  }
  if (options.crf < 0 || options.crf > 51) {
    return OutOfRangeError("video: crf " + std::to_string(options.crf) + " is outside 0..51");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(wav, ec)) {
    return NotFoundError("video: audio file " + wav.string() + " does not exist");
  }
  auto renderer = FrameRenderer::Create(track, options.render);
  if (!renderer.ok()) return renderer.status();

  const std::string size =
      std::to_string(renderer->width()) + "x" + std::to_string(renderer->height());
  const std::string rate =
      std::to_string(options.rate.num) + "/" + std::to_string(options.rate.den);
  // Both inputs start at 0; no -shortest, so neither stream is cut (the track covers the
  // audio to within one frame by construction).
  const std::vector<std::string> argv = {options.ffmpeg,
                                         "-hide_banner",
                                         "-loglevel",
                                         "error",
                                         "-y",
                                         "-f",
                                         "rawvideo",
                                         "-pixel_format",
                                         "rgb24",
                                         "-video_size",
                                         size,
                                         "-framerate",
                                         rate,
                                         "-i",
                                         "pipe:0",
                                         "-i",
                                         wav.string(),
                                         "-map",
                                         "0:v:0",
                                         "-map",
                                         "1:a:0",
                                         "-c:v",
                                         "libx264",
                                         "-preset",
                                         options.preset,
                                         "-crf",
                                         std::to_string(options.crf),
                                         "-pix_fmt",
                                         "yuv420p",
                                         "-c:a",
                                         "aac",
                                         "-b:a",
                                         std::to_string(options.audio_kbps) + "k",
                                         "-movflags",
                                         "+faststart",
                                         mp4.string()};
  auto process = tts::Subprocess::Start(argv);
  if (!process.ok()) {
    return NotFoundError("video: " + process.status().message() +
                         " (install ffmpeg, or pass its path)");
  }
  Image image;
  image.Resize(renderer->width(), renderer->height());  // the only frame buffer
  Status write_status;
  for (int f = 0; f < track.num_frames(); ++f) {
    renderer->Render(f, &image);
    write_status = (*process)->Write(
        std::string_view(reinterpret_cast<const char*>(image.rgb.data()), image.rgb.size()),
        options.stall_timeout_s);
    if (!write_status.ok()) break;
  }
  // After a failed write ffmpeg has either exited (its status says why) or hung: no long wait.
  constexpr double kExitAfterFailedWriteS = 1.0;
  const tts::ProcessOutput out =
      (*process)->Wait(write_status.ok() ? options.timeout_s : kExitAfterFailedWriteS);
  if (out.timed_out) {
    if (!write_status.ok()) return write_status.WithContext("video: piping frames to ffmpeg");
    return InternalError("video: ffmpeg did not finish in " + std::to_string(options.timeout_s) +
                         " s");
  }
  if (out.exit_code != 0) {
    const std::string how = out.term_signal
                                ? "was killed by signal " + std::to_string(out.term_signal)
                                : "exited with status " + std::to_string(out.exit_code);
    return InternalError("video: '" + options.ffmpeg + "' " + how + " writing " + mp4.string() +
                         "; its stderr ends: " + out.StderrTail());
  }
  if (!write_status.ok()) return write_status.WithContext("video: piping frames to ffmpeg");
  return Status::Ok();
}

}  // namespace lipcart::render
