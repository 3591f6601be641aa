#include "lipcart/server/animate_reactor.h"

namespace lipcart::server {

AnimateReactor::AnimateReactor(ServiceContext* ctx, const grpc::CallbackServerContext* call,
                               const v1::AnimateRequest& request)
    : StreamingReactor(ctx, call) {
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

}  // namespace lipcart::server
