#include "lipcart/tts/wav.h"

#include <cstring>
#include <string>

#include "lipcart/labels.h"

namespace lipcart::tts {
namespace {

void PutU32(std::string* s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void PutU16(std::string* s, uint16_t v) {
  s->push_back(static_cast<char>(v & 0xff));
  s->push_back(static_cast<char>(v >> 8));
}
uint32_t GetU32(std::string_view b, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(b[at + static_cast<size_t>(i)]);
  return v;
}
uint16_t GetU16(std::string_view b, size_t at) {
  return static_cast<uint16_t>(static_cast<uint8_t>(b[at]) |
                               (static_cast<uint8_t>(b[at + 1]) << 8));
}

Status Bad(std::string_view source, size_t offset, const std::string& what) {
  return InvalidArgumentError(std::string(source) + ": byte " + std::to_string(offset) + ": " +
                              what);
}
Status Truncated(std::string_view source, size_t offset, const std::string& what) {
  return DataLossError(std::string(source) + ": byte " + std::to_string(offset) +
                       ": truncated WAV file: " + what);
}

constexpr uint16_t kFormatPcm = 1;
constexpr uint16_t kFormatExtensible = 0xfffe;

}  // namespace

std::string FormatWav(const std::vector<int16_t>& samples, int sample_rate_hz) {
  const uint32_t data_bytes = static_cast<uint32_t>(samples.size() * 2);
  std::string s;
  s.reserve(44 + data_bytes);
  s += "RIFF";
  PutU32(&s, 36 + data_bytes);
  s += "WAVEfmt ";
  PutU32(&s, 16);
  PutU16(&s, kFormatPcm);
  PutU16(&s, 1);  // mono
  PutU32(&s, static_cast<uint32_t>(sample_rate_hz));
  PutU32(&s, static_cast<uint32_t>(sample_rate_hz) * 2);  // byte rate
  PutU16(&s, 2);                                          // block align
  PutU16(&s, 16);                                         // bits per sample
  s += "data";
  PutU32(&s, data_bytes);
  for (int16_t v : samples) PutU16(&s, static_cast<uint16_t>(v));
  return s;
}

Status WriteWavFile(const std::filesystem::path& path, const std::vector<int16_t>& samples,
                    int sample_rate_hz) {
  if (sample_rate_hz <= 0) {
    return InvalidArgumentError(path.string() + ": sample rate must be > 0, got " +
                                std::to_string(sample_rate_hz));
  }
  if (samples.size() > (0xffffffffu - 36) / 2) {
    return OutOfRangeError(path.string() + ": too many samples for a WAV file");
  }
  return WriteTextFile(path, FormatWav(samples, sample_rate_hz));
}

Result<WavAudio> ParseWav(std::string_view b, std::string_view source) {
  if (b.size() < 12) return Truncated(source, b.size(), "no RIFF header (12 bytes)");
  if (b.substr(0, 4) != "RIFF" || b.substr(8, 4) != "WAVE") {
    return Bad(source, 0, "not a RIFF/WAVE file");
  }
  bool have_fmt = false;
  uint16_t channels = 0, bits = 0;
  uint32_t rate = 0;
  size_t at = 12;
  while (true) {
    if (at + 8 > b.size()) {
      return Truncated(source, at, have_fmt ? "no data chunk" : "no fmt chunk");
    }
    const std::string_view id = b.substr(at, 4);
    const uint32_t size = GetU32(b, at + 4);
    const size_t body = at + 8;
    if (id == "data") {
      if (!have_fmt) return Bad(source, at, "data chunk before the fmt chunk");
      const size_t frame_bytes = static_cast<size_t>(channels) * 2;
      // A streaming writer may leave the size at 0 or 0xffffffff; only a size that claims
      // more than the file holds is truncation.
      if (body + size > b.size()) {
        return Truncated(source, body,
                         "data chunk says " + std::to_string(size) + " bytes, the file has " +
                             std::to_string(b.size() - body));
      }
      if (size % frame_bytes != 0) {
        return Bad(source, at + 4,
                   "data size " + std::to_string(size) + " is not a whole number of " +
                       std::to_string(frame_bytes) + "-byte frames");
      }
      WavAudio out;
      out.sample_rate_hz = static_cast<int>(rate);
      const size_t frames = size / frame_bytes;
      out.samples.resize(frames);
      for (size_t f = 0; f < frames; ++f) {
        out.samples[f] = static_cast<int16_t>(GetU16(b, body + f * frame_bytes));
      }
      return out;
    }
    if (body + size > b.size()) {
      // Built by appending: GCC 12 reports a false -Wrestrict on "'" + std::string(...).
      std::string what = "chunk '";
      what.append(id).append("' runs past the end");
      return Truncated(source, body, what);
    }
    if (id == "fmt ") {
      if (size < 16) return Bad(source, at + 4, "fmt chunk of " + std::to_string(size) + " bytes");
      uint16_t format = GetU16(b, body);
      channels = GetU16(b, body + 2);
      rate = GetU32(b, body + 4);
      bits = GetU16(b, body + 14);
      if (format == kFormatExtensible && size >= 40) format = GetU16(b, body + 24);
      if (format != kFormatPcm) {
        return Bad(source, body,
                   "audio format " + std::to_string(format) + " is not integer PCM (1)");
      }
      if (bits != 16) {
        return Bad(source, body + 14, std::to_string(bits) + "-bit samples; only 16-bit is read");
      }
      if (channels == 0) return Bad(source, body + 2, "zero channels");
      if (rate == 0 || rate > 1'000'000) {
        return Bad(source, body + 4, "sample rate " + std::to_string(rate) + " Hz");
      }
      have_fmt = true;
    }
    at = body + size + (size & 1);  // chunks are padded to even sizes
  }
}

Result<WavAudio> ReadWavFile(const std::filesystem::path& path) {
  auto text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  return ParseWav(*text, path.string());
}

}  // namespace lipcart::tts
