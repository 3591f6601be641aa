#include "lipcart/server/animate_stream_reactor.h"

namespace lipcart::server {

AnimateStreamReactor::AnimateStreamReactor(ServiceContext* ctx,
                                           const grpc::CallbackServerContext* call)
    : StreamingReactor(ctx, call) {
  std::lock_guard lock(mu_);
  if (!slot_.acquired()) {
    FinishLocked(slot_.RefusalStatus(), /*refusal=*/true);
    return;
  }
  StartRead(&request_);
}

void AnimateStreamReactor::OnReadDone(bool ok) {
  std::lock_guard lock(mu_);
  if (StoppedLocked()) return;
  if (!ok) {
    if (CallEnded(*call_)) {
      // Not a half-close: taking it for one reported a stream cancelled (or out of time)
      // before its first message as INVALID_ARGUMENT ("phones: empty"), and rendered the
      // rest of a cancelled utterance. OnCancel may come later; it then does nothing.
      return EndedLocked();
    }
    // The client half-closed, or its reset came before gRPC marked the call cancelled and
    // before the server's deadline. The second is then finished as a half-close, but its
    // status never reaches the client, and OnDone counts it as cancelled.
    if (Status s = HandleHalfClose(); !s.ok()) return FailLocked(ToGrpcStatus(s));
    return SendNextLocked();
  }
  if (Status s = HandleMessage(); !s.ok()) return FailLocked(ToGrpcStatus(s));
  SendNextLocked();
  if (!StoppedLocked()) StartRead(&request_);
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

}  // namespace lipcart::server
