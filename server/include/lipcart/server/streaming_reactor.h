// The outgoing half both streaming RPCs share: one chunk written at a time, REALTIME pacing on
// an alarm, cancellation, and the one Finish a call may make (which gives its slot back and
// records what its metrics entry counts). Animate and AnimateStream differ only in how phones
// arrive; they derive from this with their gRPC reactor type as `GrpcReactor`.
//
// Every `...Locked` member needs mu_ held. Finish is only called from a reaction, or with mu_
// released (the alarm): OnDone may delete the reactor as soon as Finish is called.
#pragma once

#include <grpcpp/alarm.h>
#include <grpcpp/support/server_callback.h>

#include <memory>
#include <mutex>
#include <optional>
#include <type_traits>

#include "lipcart/server/call_context.h"
#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::server {

template <class GrpcReactor>
class StreamingReactor : public GrpcReactor {
  // OnDone deletes the derived reactor through this base.
  static_assert(std::has_virtual_destructor_v<GrpcReactor>);

 public:
  // Final: each keeps an invariant the derived reactors rely on (one write at a time, the
  // alarm cancelled, the count and `delete this` exactly once).
  void OnWriteDone(bool ok) final;
  void OnCancel() final;
  // Counts the call (see CallCounter: only now is it known whether the client got the
  // status) and deletes the reactor.
  void OnDone() final;

 protected:
  // `call` outlives the reactor (gRPC deletes the context after OnDone).
  StreamingReactor(ServiceContext* ctx, const grpc::CallbackServerContext* call);

  // Writes the next chunk now or when it is due, or finishes: OK after the last chunk, or how
  // the call ended. Does nothing while a write or alarm is outstanding, after an error, or
  // while no chunk is ready (AnimateStream waiting for phones).
  void SendNextLocked();
  // Ends the call with `status` once no write or alarm is outstanding (their completion sends
  // it otherwise).
  void FailLocked(const grpc::Status& status);
  void FinishLocked(const grpc::Status& status, bool refusal = false);
  // True when the call ended under the reactor or failed: nothing more is to be sent.
  bool StoppedLocked() const { return finish_called_ || cancelled_ || error_.has_value(); }
  // The call ended under the reactor (client cancel, deadline, lost connection): finishes it
  // once no write or alarm is outstanding.
  void EndedLocked();

  ServiceContext* const ctx_;
  const grpc::CallbackServerContext* const call_;
  StreamSlot slot_;
  const FramePump::Clock::time_point start_;
  std::mutex mu_;
  std::unique_ptr<FramePump> pump_;  // set once the call's options are known

 private:
  void WriteLocked();
  void OnAlarm(bool ok);
  // FinishLocked for non-reactions (the alarm): the caller must unlock before Finish.
  bool TakeFinishLocked(const grpc::Status& status, bool refusal = false);
  bool Idle() const { return !write_pending_ && !alarm_pending_; }

  CallCounter counter_;
  grpc::Alarm alarm_;
  std::optional<grpc::Status> error_;  // to send once the outstanding write completes
  bool write_pending_ = false;
  bool alarm_pending_ = false;
  bool cancelled_ = false;
  bool finish_called_ = false;
};

// Instantiated once, in streaming_reactor.cc, for the two RPCs.
extern template class StreamingReactor<grpc::ServerWriteReactor<v1::FrameChunk>>;
extern template class StreamingReactor<
    grpc::ServerBidiReactor<v1::AnimateStreamRequest, v1::FrameChunk>>;

}  // namespace lipcart::server
