// AnimateStream: phones arrive in messages as a TTS engine produces them; each message is
// pushed into the SynthesisStream as soon as it is read, and whatever frames are final go
// out, one chunk at a time. Half-close finishes the utterance and flushes the rest.
//
// Memory per call is bounded: one request message, one chunk, and the synthesis stream
// (bounded by Limits::max_phones). Reads continue while a write is outstanding, since a
// phone costs a few knots, not frames; frames are only rendered when a chunk is built.
#pragma once

#include <cstdint>

#include "lipcart/server/streaming_reactor.h"
#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::server {

class AnimateStreamReactor final
    : public StreamingReactor<grpc::ServerBidiReactor<v1::AnimateStreamRequest, v1::FrameChunk>> {
 public:
  // `call` outlives the reactor (gRPC deletes the context after OnDone).
  AnimateStreamReactor(ServiceContext* ctx, const grpc::CallbackServerContext* call);

  void OnReadDone(bool ok) override;

 private:
  Status HandleMessage();
  Status HandleHalfClose();

  v1::AnimateStreamRequest request_;
  int64_t messages_ = 0;
};

}  // namespace lipcart::server
