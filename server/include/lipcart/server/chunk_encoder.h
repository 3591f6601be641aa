// Fills one reusable FrameChunk from a SynthesisStream's final frames, in FLOAT32 or INT16.
// After the first chunk nothing is allocated: the chunk's repeated fields and bytes keep
// their capacity, and INT16 quantises from a float buffer sized once.
//
// INT16: per chunk and column c, scale[c] = (max - min) / 65535 and
// offset[c] = min + 32768 scale[c], q = round((v - offset) / scale) clamped to int16, so
// offset + scale q is within scale[c] / 2 = (max - min) / 131070 of v, plus float32 rounding
// of the decode (a few ulp of |v|). A constant column has scale 0 and decodes exactly.
#pragma once

#include <cstdint>
#include <vector>

#include "lipcart/synthesizer.h"
#include "lipcart/v1/lipcart.pb.h"

namespace lipcart::server {

class ChunkEncoder {
 public:
  ChunkEncoder(v1::Encoding encoding, uint32_t frames_per_chunk, int values_per_frame,
               FrameRate rate);

  // Moves up to frames_per_chunk final frames of `stream` into chunk(), marking it last
  // when they end the utterance. Returns the number of frames taken.
  uint32_t Fill(SynthesisStream* stream);

  const v1::FrameChunk& chunk() const { return chunk_; }
  uint32_t frames_per_chunk() const { return frames_per_chunk_; }

 private:
  void Quantize(uint32_t frames);

  v1::Encoding encoding_;
  uint32_t frames_per_chunk_;
  int values_per_frame_;
  FrameRate rate_;
  std::vector<float> buffer_;  // INT16 only: frames_per_chunk x values_per_frame
  v1::FrameChunk chunk_;
};

// Decodes an INT16 chunk's value (frame f, column c), as a client would.
float DecodeInt16(const v1::FrameChunk& chunk, uint32_t frame, uint32_t column);

}  // namespace lipcart::server
