// AnimateStream: phones arrive in messages as a TTS engine produces them; each message is
// pushed into the SynthesisStream as soon as it is read, and whatever frames are final go
// out, one chunk at a time. Half-close finishes the utterance and flushes the rest.
//
// Memory per call is bounded: one request message, one chunk, and the synthesis stream
// (bounded by Limits::max_phones). Reads continue while a write is outstanding, since a
// phone costs a few knots, not frames; frames are only rendered when a chunk is built.
#pragma once

#include <grpcpp/alarm.h>
#include <grpcpp/support/server_callback.h>

#include <memory>
#include <mutex>
#include <optional>

#include "lipcart/server/call_context.h"
#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::server {

class AnimateStreamReactor final
    : public grpc::ServerBidiReactor<v1::AnimateStreamRequest, v1::FrameChunk> {
 public:
  // `call` outlives the reactor (gRPC deletes the context after OnDone).
  AnimateStreamReactor(ServiceContext* ctx, const grpc::CallbackServerContext* call);

  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  // Counts the call (see CallCounter: only now is it known whether the client got the
  // status) and deletes the reactor.
  void OnDone() override;

 private:
  Status HandleMessage();
  Status HandleHalfClose();
  void FailLocked(const Status& status);
  void MaybeSendLocked();
  void WriteLocked();
  void OnAlarm(bool ok);
  void FinishLocked(const grpc::Status& status, bool refusal = false);
  // FinishLocked for non-reactions (the alarm): the caller must unlock before Finish.
  bool TakeFinishLocked(const grpc::Status& status, bool refusal = false);

  ServiceContext* ctx_;
  const grpc::CallbackServerContext* call_;
  CallCounter counter_;
  StreamSlot slot_;
  const FramePump::Clock::time_point start_;
  std::mutex mu_;
  v1::AnimateStreamRequest request_;
  int64_t messages_ = 0;
  std::unique_ptr<FramePump> pump_;
  grpc::Alarm alarm_;
  std::optional<grpc::Status> error_;  // to send once the outstanding write completes
  bool input_done_ = false;
  bool write_pending_ = false;
  bool alarm_pending_ = false;
  bool cancelled_ = false;
  bool finish_called_ = false;
};

}  // namespace lipcart::server
