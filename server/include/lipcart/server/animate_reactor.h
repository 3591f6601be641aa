// Animate: one request with every phone, frames streamed back in chunks. All phones are
// validated and pushed up front (errors before any frame); chunks are then built one at a
// time in OnWriteDone, so at most one chunk per call is ever buffered.
#pragma once

#include <grpcpp/alarm.h>
#include <grpcpp/support/server_callback.h>

#include <memory>
#include <mutex>

#include "lipcart/server/call_context.h"
#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::server {

class AnimateReactor final : public grpc::ServerWriteReactor<v1::FrameChunk> {
 public:
  // `call` outlives the reactor (gRPC deletes the context after OnDone).
  AnimateReactor(ServiceContext* ctx, const grpc::CallbackServerContext* call,
                 const v1::AnimateRequest& request);

  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  // Counts the call (see CallCounter: only now is it known whether the client got the
  // status) and deletes the reactor.
  void OnDone() override;

 private:
  Status Start(const v1::AnimateRequest& request);
  void SendNextLocked();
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
  std::unique_ptr<FramePump> pump_;
  grpc::Alarm alarm_;
  bool write_pending_ = false;
  bool alarm_pending_ = false;
  bool cancelled_ = false;
  bool finish_called_ = false;
};

}  // namespace lipcart::server
