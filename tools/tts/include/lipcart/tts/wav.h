// RIFF/WAVE files of 16-bit PCM, mono: the audio `lipcart say` writes and muxes into its
// video. The reader accepts what common tools write (extra chunks such as LIST, odd-sized
// chunks with their pad byte, WAVE_FORMAT_EXTENSIBLE with the PCM subformat) and, for
// multi-channel files, keeps the first channel.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "lipcart/status.h"

namespace lipcart::tts {

struct WavAudio {
  std::vector<int16_t> samples;  // mono
  int sample_rate_hz = 0;
  double seconds() const {
    return sample_rate_hz > 0 ? static_cast<double>(samples.size()) / sample_rate_hz : 0.0;
  }
};

// The bytes of a canonical 44-byte-header mono 16-bit PCM file.
std::string FormatWav(const std::vector<int16_t>& samples, int sample_rate_hz);
Status WriteWavFile(const std::filesystem::path& path, const std::vector<int16_t>& samples,
                    int sample_rate_hz);

// Errors (DataLoss for truncation, InvalidArgument otherwise) name `source` and the byte
// offset: not RIFF/WAVE, a chunk running past the end, a missing fmt or data chunk, a format
// other than 16-bit integer PCM, zero channels or sample rate, a data size that is not a
// whole number of frames.
Result<WavAudio> ParseWav(std::string_view bytes, std::string_view source);
Result<WavAudio> ReadWavFile(const std::filesystem::path& path);

}  // namespace lipcart::tts
