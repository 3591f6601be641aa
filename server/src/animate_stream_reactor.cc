#include "lipcart/server/animate_stream_reactor.h"

namespace lipcart::server {

AnimateStreamReactor::AnimateStreamReactor(ServiceContext* ctx)
    : ctx_(ctx), slot_(ctx), start_(FramePump::Clock::now()) {
  std::lock_guard lock(mu_);
  if (!slot_.acquired()) {
    FinishLocked(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                              "the server is at its limit of " +
                                  std::to_string(ctx_->max_concurrent_streams) +
                                  " concurrent streams; retry later"));
    return;
  }
  StartRead(&request_);
}

void AnimateStreamReactor::OnReadDone(bool ok) {
  std::lock_guard lock(mu_);
  if (finish_called_ || cancelled_ || error_) return;
  if (!ok) {
    // The client half-closed (a cancelled call also lands here, then OnCancel finishes).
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
  if (cancelled_) return FinishLocked(grpc::Status::CANCELLED);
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
  const grpc::Status status = error_ ? *error_ : grpc::Status::CANCELLED;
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
    if (!write_pending_ && !alarm_pending_) FinishLocked(grpc::Status::CANCELLED);
  }
  // OnDone cannot run before OnCancel returns, so `this` is alive here.
  if (cancel_alarm) alarm_.Cancel();
}

bool AnimateStreamReactor::TakeFinishLocked(const grpc::Status& status) {
  if (finish_called_) return false;
  finish_called_ = true;
  ctx_->metrics->CallFinished(status.error_code());
  slot_.Release();  // before the status can reach the client (see StreamSlot::Release)
  return true;
}

void AnimateStreamReactor::FinishLocked(const grpc::Status& status) {
  if (TakeFinishLocked(status)) Finish(status);
}

}  // namespace lipcart::server
