#include "lipcart/server/animate_stream_reactor.h"

namespace lipcart::server {

AnimateStreamReactor::AnimateStreamReactor(ServiceContext* ctx,
                                           const grpc::CallbackServerContext* call)
    : ctx_(ctx),
      call_(call),
      counter_(ctx->metrics, call),
      slot_(ctx),
      start_(FramePump::Clock::now()) {
  std::lock_guard lock(mu_);
  if (!slot_.acquired()) {
    FinishLocked(slot_.RefusalStatus(), /*refusal=*/true);
    return;
  }
  StartRead(&request_);
}

void AnimateStreamReactor::OnReadDone(bool ok) {
  std::lock_guard lock(mu_);
  if (finish_called_ || cancelled_ || error_) return;
  if (!ok) {
    if (CallEnded(*call_)) {
      // Not a half-close: taking it for one reported a stream cancelled (or out of time)
      // before its first message as INVALID_ARGUMENT ("phones: empty"), and rendered the
      // rest of a cancelled utterance. OnCancel may come later; it then does nothing.
      cancelled_ = true;
      if (!write_pending_ && !alarm_pending_) FinishLocked(EndedStatus(*call_));
      return;
    }
    // The client half-closed, or its reset came before gRPC marked the call cancelled and
    // before the server's deadline. The second is then finished as a half-close, but its
    // status never reaches the client, and OnDone counts it as cancelled.
    input_done_ = true;
    if (Status s = HandleHalfClose(); !s.ok()) return FailLocked(s);
    return MaybeSendLocked();
  }
  if (Status s = HandleMessage(); !s.ok()) return FailLocked(s);
  MaybeSendLocked();
  if (!finish_called_ && !error_) StartRead(&request_);
}

Status AnimateStreamReactor::HandleMessage() {
  const int64_t index = messages_++;
  if (index == 0) {
    auto config = ResolveOptions(request_.options(), *ctx_->registry, ctx_->limits);
    if (!config.ok()) return config.status();
    auto stream = SynthesisStream::Create(config->synthesizer, config->synthesis);
    if (!stream.ok()) return stream.status();
    pump_ = std::make_unique<FramePump>(ctx_, std::move(config).value(), std::move(stream).value(),
                                        start_);
  } else if (request_.has_options()) {
    return InvalidArgumentError(
        "options: only the first AnimateStream message may carry "
        "options (message " +
        std::to_string(index) + " has them)");
  }
  return PushPhones(request_.phones(), ctx_->limits, pump_->stream());
}

Status AnimateStreamReactor::HandleHalfClose() {
  if (!pump_) return InvalidArgumentError("phones: empty (the stream ended with no message)");
  Status finished = pump_->stream()->Finish();
  if (finished.code() == StatusCode::kInvalidArgument && pump_->stream()->phones_pushed() == 0) {
    return InvalidArgumentError("phones: empty (the stream ended with no phones)");
  }
  if (!finished.ok()) return Status(finished.code(), ApiPhoneMessage(finished.message()));
  return Status::Ok();
}

void AnimateStreamReactor::FailLocked(const Status& status) {
  error_ = ToGrpcStatus(status);
  // Finish may not overlap an outstanding write; its completion sends the error then.
  if (!write_pending_ && !alarm_pending_) FinishLocked(*error_);
}

void AnimateStreamReactor::MaybeSendLocked() {
  if (finish_called_ || write_pending_ || alarm_pending_ || error_ || !pump_) return;
  if (cancelled_) return FinishLocked(EndedStatus(*call_));
  if (pump_->last_sent()) return FinishLocked(grpc::Status::OK);
  if (!pump_->HasChunk()) return;  // wait for more phones
  const auto delay = pump_->BuildChunk();
  if (delay <= FramePump::Clock::duration::zero()) return WriteLocked();
  alarm_pending_ = true;
  alarm_.Set(FramePump::AlarmDeadline(delay), [this](bool ok) { OnAlarm(ok); });
}

void AnimateStreamReactor::WriteLocked() {
  pump_->OnWrite();
  write_pending_ = true;
  StartWrite(&pump_->chunk());
}

void AnimateStreamReactor::OnWriteDone(bool ok) {
  std::lock_guard lock(mu_);
  write_pending_ = false;
  if (!ok) return FinishLocked(grpc::Status(grpc::StatusCode::CANCELLED, "write failed"));
  if (error_) return FinishLocked(*error_);
  MaybeSendLocked();
}

void AnimateStreamReactor::OnAlarm(bool ok) {
  std::unique_lock lock(mu_);
  alarm_pending_ = false;
  // A write's completion needs mu_, so the reactor outlives this lock on that path.
  if (ok && !cancelled_ && !error_) return WriteLocked();
  const grpc::Status status = error_ ? *error_ : EndedStatus(*call_);
  if (!TakeFinishLocked(status)) return;
  // The alarm is not a reaction: OnDone may delete `this` once Finish is called.
  lock.unlock();
  Finish(status);
}

void AnimateStreamReactor::OnCancel() {
  bool cancel_alarm = false;
  {
    std::lock_guard lock(mu_);
    cancelled_ = true;
    cancel_alarm = alarm_pending_;
    if (!write_pending_ && !alarm_pending_) FinishLocked(EndedStatus(*call_));
  }
  // OnDone cannot run before OnCancel returns, so `this` is alive here.
  if (cancel_alarm) alarm_.Cancel();
}

bool AnimateStreamReactor::TakeFinishLocked(const grpc::Status& status, bool refusal) {
  if (finish_called_) return false;
  finish_called_ = true;
  counter_.Finished(status, refusal);
  slot_.Release();  // before the status can reach the client (see StreamSlot::Release)
  return true;
}

void AnimateStreamReactor::FinishLocked(const grpc::Status& status, bool refusal) {
  if (TakeFinishLocked(status, refusal)) Finish(status);
}

void AnimateStreamReactor::OnDone() {
  {
    // Every reaction has returned, but the counter was last written under mu_.
    std::lock_guard lock(mu_);
    counter_.Count();
  }
  delete this;
}

}  // namespace lipcart::server
