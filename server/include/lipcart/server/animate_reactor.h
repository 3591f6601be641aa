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
  AnimateReactor(ServiceContext* ctx, const v1::AnimateRequest& request);

  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override { delete this; }

 private:
  Status Start(const v1::AnimateRequest& request);
  void SendNextLocked();
  void WriteLocked();
  void OnAlarm(bool ok);
  void FinishLocked(const grpc::Status& status);

  ServiceContext* ctx_;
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
