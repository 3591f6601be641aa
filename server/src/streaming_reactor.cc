#include "lipcart/server/streaming_reactor.h"

namespace lipcart::server {

template <class GrpcReactor>
StreamingReactor<GrpcReactor>::StreamingReactor(ServiceContext* ctx,
                                                const grpc::CallbackServerContext* call)
    : ctx_(ctx),
      call_(call),
      slot_(ctx),
      start_(FramePump::Clock::now()),
      counter_(ctx->metrics, call) {}

template <class GrpcReactor>
void StreamingReactor<GrpcReactor>::SendNextLocked() {
  if (finish_called_ || !Idle() || error_ || !pump_) return;
  if (cancelled_) return FinishLocked(EndedStatus(*call_));
  if (pump_->last_sent()) return FinishLocked(grpc::Status::OK);
  if (!pump_->HasChunk()) return;  // wait for more phones
  const auto delay = pump_->BuildChunk();
  if (delay <= FramePump::Clock::duration::zero()) return WriteLocked();
  // REALTIME: wait on a timer, not a sleeping thread, so no reaction ever blocks.
  alarm_pending_ = true;
  alarm_.Set(FramePump::AlarmDeadline(delay), [this](bool ok) { OnAlarm(ok); });
}

template <class GrpcReactor>
void StreamingReactor<GrpcReactor>::WriteLocked() {
  pump_->OnWrite();
  write_pending_ = true;
  this->StartWrite(&pump_->chunk());
}

template <class GrpcReactor>
void StreamingReactor<GrpcReactor>::FailLocked(const grpc::Status& status) {
  error_ = status;
  // Finish may not overlap an outstanding write; its completion sends the error then.
  if (Idle()) FinishLocked(*error_);
}

template <class GrpcReactor>
void StreamingReactor<GrpcReactor>::EndedLocked() {
  cancelled_ = true;
  // With a write or alarm outstanding, its completion finishes the call instead.
  if (Idle()) FinishLocked(EndedStatus(*call_));
}

template <class GrpcReactor>
void StreamingReactor<GrpcReactor>::OnAlarm(bool ok) {
  std::unique_lock lock(mu_);
  alarm_pending_ = false;
  // A write's completion needs mu_, so the reactor outlives this lock on that path.
  if (ok && !cancelled_ && !error_) return WriteLocked();
  const grpc::Status status = error_ ? *error_ : EndedStatus(*call_);
  if (!TakeFinishLocked(status)) return;
  // The alarm is not a reaction: OnDone may delete `this` as soon as Finish is called, so
  // the lock must be released first.
  lock.unlock();
  this->Finish(status);
}

template <class GrpcReactor>
void StreamingReactor<GrpcReactor>::OnWriteDone(bool ok) {
  std::lock_guard lock(mu_);
  write_pending_ = false;
  if (!ok) return FinishLocked(grpc::Status(grpc::StatusCode::CANCELLED, "write failed"));
  if (error_) return FinishLocked(*error_);
  SendNextLocked();
}

template <class GrpcReactor>
void StreamingReactor<GrpcReactor>::OnCancel() {
  bool cancel_alarm = false;
  {
    std::lock_guard lock(mu_);
    cancel_alarm = alarm_pending_;
    EndedLocked();
  }
  // Outside the lock: the alarm's callback (ok = false) takes it. OnDone cannot run before
  // OnCancel returns, so `this` is still alive here.
  if (cancel_alarm) alarm_.Cancel();
}

template <class GrpcReactor>
bool StreamingReactor<GrpcReactor>::TakeFinishLocked(const grpc::Status& status, bool refusal) {
  if (finish_called_) return false;
  finish_called_ = true;
  counter_.Finished(status, refusal);
  slot_.Release();  // before the status can reach the client (see StreamSlot::Release)
  return true;
}

template <class GrpcReactor>
void StreamingReactor<GrpcReactor>::FinishLocked(const grpc::Status& status, bool refusal) {
  if (TakeFinishLocked(status, refusal)) this->Finish(status);
}

template <class GrpcReactor>
void StreamingReactor<GrpcReactor>::OnDone() {
  {
    // Every reaction has returned, but the counter was last written under mu_.
    std::lock_guard lock(mu_);
    counter_.Count();
  }
  delete this;
}

template class StreamingReactor<grpc::ServerWriteReactor<v1::FrameChunk>>;
template class StreamingReactor<grpc::ServerBidiReactor<v1::AnimateStreamRequest, v1::FrameChunk>>;

}  // namespace lipcart::server
