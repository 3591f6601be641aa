#include "lipcart/server/animate_reactor.h"

namespace lipcart::server {

AnimateReactor::AnimateReactor(ServiceContext* ctx, const grpc::CallbackServerContext* call,
                               const v1::AnimateRequest& request)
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
  if (Status started = Start(request); !started.ok()) {
    FinishLocked(ToGrpcStatus(started));
    return;
  }
  SendNextLocked();
}

Status AnimateReactor::Start(const v1::AnimateRequest& request) {
  auto config = ResolveOptions(request.options(), *ctx_->registry, ctx_->limits);
  if (!config.ok()) return config.status();
  if (request.phones_size() == 0) return InvalidArgumentError("phones: empty (no phones given)");
  if (request.phones_size() > ctx_->limits.max_phones) {
    return InvalidArgumentError("phones: " + std::to_string(request.phones_size()) +
                                " phones is more than the server's limit of " +
                                std::to_string(ctx_->limits.max_phones) + " per request");
  }
  auto stream = SynthesisStream::Create(config->synthesizer, config->synthesis);
  if (!stream.ok()) return stream.status();
  LIPCART_RETURN_IF_ERROR(PushPhones(request.phones(), ctx_->limits, stream->get()));
  Status finished = (*stream)->Finish();
  if (!finished.ok()) return Status(finished.code(), ApiPhoneMessage(finished.message()));
  pump_ = std::make_unique<FramePump>(ctx_, std::move(config).value(), std::move(stream).value(),
                                      start_);
  return Status::Ok();
}

void AnimateReactor::SendNextLocked() {
  if (cancelled_) return FinishLocked(EndedStatus(*call_));
  if (pump_->last_sent()) return FinishLocked(grpc::Status::OK);
  const auto delay = pump_->BuildChunk();
  if (delay <= FramePump::Clock::duration::zero()) return WriteLocked();
  // REALTIME: wait on a timer, not a sleeping thread, so no reaction ever blocks.
  alarm_pending_ = true;
  alarm_.Set(FramePump::AlarmDeadline(delay), [this](bool ok) { OnAlarm(ok); });
}

void AnimateReactor::WriteLocked() {
  pump_->OnWrite();
  write_pending_ = true;
  StartWrite(&pump_->chunk());
}

void AnimateReactor::OnAlarm(bool ok) {
  std::unique_lock lock(mu_);
  alarm_pending_ = false;
  // A write's completion needs mu_, so the reactor outlives this lock on that path.
  if (ok && !cancelled_) return WriteLocked();
  const grpc::Status status = EndedStatus(*call_);
  if (!TakeFinishLocked(status)) return;
  // The alarm is not a reaction: OnDone may delete `this` as soon as Finish is called, so
  // the lock must be released first.
  lock.unlock();
  Finish(status);
}

void AnimateReactor::OnWriteDone(bool ok) {
  std::lock_guard lock(mu_);
  write_pending_ = false;
  if (!ok) return FinishLocked(grpc::Status(grpc::StatusCode::CANCELLED, "write failed"));
  SendNextLocked();
}

void AnimateReactor::OnCancel() {
  bool cancel_alarm = false;
  {
    std::lock_guard lock(mu_);
    cancelled_ = true;
    cancel_alarm = alarm_pending_;
    // With a write or alarm outstanding, its completion finishes the call instead.
    if (!write_pending_ && !alarm_pending_) FinishLocked(EndedStatus(*call_));
  }
  // Outside the lock: the alarm's callback (ok = false) takes it. OnDone cannot run before
  // OnCancel returns, so `this` is still alive here.
  if (cancel_alarm) alarm_.Cancel();
}

bool AnimateReactor::TakeFinishLocked(const grpc::Status& status, bool refusal) {
  if (finish_called_) return false;
  finish_called_ = true;
  counter_.Finished(status, refusal);
  slot_.Release();  // before the status can reach the client (see StreamSlot::Release)
  return true;
}

void AnimateReactor::FinishLocked(const grpc::Status& status, bool refusal) {
  if (TakeFinishLocked(status, refusal)) Finish(status);
}

void AnimateReactor::OnDone() {
  {
    // Every reaction has returned, but the counter was last written under mu_.
    std::lock_guard lock(mu_);
    counter_.Count();
  }
  delete this;
}

}  // namespace lipcart::server
