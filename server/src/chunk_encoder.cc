#include "lipcart/server/chunk_encoder.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lipcart::server {

ChunkEncoder::ChunkEncoder(v1::Encoding encoding, uint32_t frames_per_chunk, int values_per_frame,
                           FrameRate rate)
    : encoding_(encoding),
      frames_per_chunk_(frames_per_chunk),
      values_per_frame_(values_per_frame),
      rate_(rate) {
  const size_t n = static_cast<size_t>(frames_per_chunk) * static_cast<size_t>(values_per_frame);
  if (encoding_ == v1::ENCODING_INT16) {
    buffer_.resize(n);
    chunk_.mutable_int16_values()->reserve(n * 2);
    chunk_.mutable_scale()->Reserve(values_per_frame);
    chunk_.mutable_offset()->Reserve(values_per_frame);
  } else {
    chunk_.mutable_values()->Reserve(static_cast<int>(n));
  }
  chunk_.set_values_per_frame(static_cast<uint32_t>(values_per_frame));
}

uint32_t ChunkEncoder::Fill(SynthesisStream* stream) {
  const int64_t first = stream->next_frame_index();
  const auto frames = static_cast<uint32_t>(
      std::min<int64_t>(stream->FramesReady(), static_cast<int64_t>(frames_per_chunk_)));
  const int vpf = values_per_frame_;
  chunk_.set_first_frame(first);
  chunk_.set_first_frame_seconds(rate_.FrameSeconds(first));
  chunk_.set_frame_count(frames);
  if (encoding_ == v1::ENCODING_INT16) {
    for (uint32_t f = 0; f < frames; ++f) stream->Next(buffer_.data() + f * vpf);
    Quantize(frames);
  } else {
    // Frames go straight into the message's storage: Resize within the reserved capacity.
    auto* values = chunk_.mutable_values();
    values->Resize(static_cast<int>(frames) * vpf, 0.0f);
    for (uint32_t f = 0; f < frames; ++f) stream->Next(values->mutable_data() + f * vpf);
  }
  const bool last = stream->done();
  chunk_.set_last(last);
  chunk_.set_total_frames(last ? stream->total_frames() : 0);
  return frames;
}

void ChunkEncoder::Quantize(uint32_t frames) {
  const int vpf = values_per_frame_;
  auto* scale = chunk_.mutable_scale();
  auto* offset = chunk_.mutable_offset();
  scale->Resize(vpf, 0.0f);
  offset->Resize(vpf, 0.0f);
  std::string* bytes = chunk_.mutable_int16_values();
  bytes->resize(static_cast<size_t>(frames) * static_cast<size_t>(vpf) * 2);
  for (int c = 0; c < vpf; ++c) {
    float lo = std::numeric_limits<float>::infinity();
    float hi = -lo;
    for (uint32_t f = 0; f < frames; ++f) {
      const float v = buffer_[f * vpf + c];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (frames == 0) lo = hi = 0;
    const auto s = static_cast<float>((static_cast<double>(hi) - lo) / 65535.0);
    const auto o = s > 0 ? static_cast<float>(lo + 32768.0 * s) : lo;
    scale->Set(c, s);
    offset->Set(c, o);
    // Quantise against the stored float scale and offset, so the decode error bound holds
    // for the numbers the client actually sees.
    for (uint32_t f = 0; f < frames; ++f) {
      int32_t q = 0;
      if (s > 0) {
        const double r = std::round((static_cast<double>(buffer_[f * vpf + c]) - o) / s);
        q = static_cast<int32_t>(std::clamp(r, -32768.0, 32767.0));
      }
      const auto u = static_cast<uint16_t>(static_cast<int16_t>(q));
      const size_t at = (static_cast<size_t>(f) * vpf + c) * 2;
      (*bytes)[at] = static_cast<char>(u & 0xff);
      (*bytes)[at + 1] = static_cast<char>(u >> 8);
    }
  }
}

float DecodeInt16(const v1::FrameChunk& chunk, uint32_t frame, uint32_t column) {
  const size_t at = (static_cast<size_t>(frame) * chunk.values_per_frame() + column) * 2;
  const auto lo = static_cast<uint8_t>(chunk.int16_values()[at]);
  const auto hi = static_cast<uint8_t>(chunk.int16_values()[at + 1]);
  const auto q = static_cast<int16_t>(static_cast<uint16_t>(lo | (hi << 8)));
  return chunk.offset(static_cast<int>(column)) + chunk.scale(static_cast<int>(column)) * q;
}

}  // namespace lipcart::server
