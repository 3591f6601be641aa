// Encodes a marker track as an .mp4 with its audio: frames rendered by FrameRenderer are
// piped as raw rgb24 into `ffmpeg`, which encodes H.264 (libx264, yuv420p) and AAC and muxes
// them with the wav, both starting at 0, so audio and video stay in sync.
#pragma once

#include <filesystem>
#include <string>

#include "lipcart/marker_track.h"
#include "lipcart/render/frame_renderer.h"
#include "lipcart/status.h"
#include "lipcart/timing.h"

namespace lipcart::render {

struct VideoOptions {
  std::string ffmpeg = "ffmpeg";    // executable: a name looked up on PATH, or a path
  FrameRate rate;                   // the track's frame rate, exactly (default 60000/1001)
  std::string preset = "veryfast";  // libx264 preset
  int crf = 23;                     // libx264 quality (0..51, lower is better)
  int audio_kbps = 128;             // AAC bit rate
  double timeout_s = 600.0;         // s ffmpeg may take to finish after the last frame
  double stall_timeout_s = 60.0;    // s ffmpeg may read no frame data before giving up
  RenderOptions render;
};

// Renders every frame of `track` and writes `mp4` with the audio of `wav`. Errors: the
// track's rate disagrees with options.rate, ffmpeg is missing (NotFound, naming the
// executable) or exits non-zero (Internal, with the tail of its stderr), or a frame cannot be
// written because ffmpeg exited or read nothing for options.stall_timeout_s (IoError).
Status EncodeVideo(const MarkerTrack& track, const std::filesystem::path& wav,
                   const std::filesystem::path& mp4, const VideoOptions& options = {});

}  // namespace lipcart::render
