// AnimateSession: the AnimateStream call on gRPC's synchronous bidi stream. One thread may
// push while another receives, which is what gRPC's sync streams allow.
#include <grpcpp/grpcpp.h>

#include "client_impl.h"
#include "convert.h"
#include "lipcart/client/client.h"

namespace lipcart::client {

using StreamT =
    grpc::ClientReaderWriter<lipcart::v1::AnimateStreamRequest, lipcart::v1::FrameChunk>;

struct AnimateSession::Impl {
  grpc::ClientContext ctx;
  std::unique_ptr<StreamT> stream;
  bool writes_done = false;  // pusher side
  bool ended = false;        // receiver side: Finish() was called
  Status final_status;       // valid once ended

  Status EndCall() {
    if (!ended) {
      final_status = FromGrpc(stream->Finish());
      ended = true;
    }
    return final_status;
  }
};

AnimateSession::AnimateSession(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AnimateSession::AnimateSession(AnimateSession&&) noexcept = default;
AnimateSession& AnimateSession::operator=(AnimateSession&&) noexcept = default;

AnimateSession::~AnimateSession() {
  if (!impl_ || impl_->ended) return;
  impl_->ctx.TryCancel();
  lipcart::v1::FrameChunk message;
  while (impl_->stream->Read(&message)) {
  }
  (void)impl_->EndCall();
}

Status AnimateSession::Push(const std::vector<TimedPhone>& phones) {
  if (impl_->writes_done) {
    return Status(Code::kFailedPrecondition, "Push after Finish on an AnimateStream session");
  }
  lipcart::v1::AnimateStreamRequest request;
  ToProto(phones, request.mutable_phones());
  if (!impl_->stream->Write(request)) {
    // The call has ended; its status says why (read it with Next or ReceiveAll).
    return Status(Code::kUnavailable,
                  "AnimateStream call closed before the phones could be sent; Next() gives the "
                  "call's status");
  }
  return Status();
}

Status AnimateSession::Finish() {
  if (impl_->writes_done) return Status();
  impl_->writes_done = true;
  impl_->stream->WritesDone();  // false only if the call already ended; Next reports that
  return Status();
}

Result<bool> AnimateSession::Next(Chunk* chunk) {
  if (impl_->ended) {
    if (!impl_->final_status.ok()) return impl_->final_status;
    return false;
  }
  lipcart::v1::FrameChunk message;
  if (!impl_->stream->Read(&message)) {
    Status st = impl_->EndCall();
    if (!st.ok()) return st;
    return false;
  }
  Status st = DecodeChunk(message, chunk);
  if (!st.ok()) {
    Cancel();
    return st;
  }
  return true;
}

Status AnimateSession::ReceiveAll(const ChunkCallback& on_chunk) {
  Chunk chunk;
  for (;;) {
    auto more = Next(&chunk);
    if (!more.ok()) return more.status();
    if (!*more) return Status();
    Status st = on_chunk(chunk);
    if (!st.ok()) {
      Cancel();
      return st;
    }
  }
}

void AnimateSession::Cancel() { impl_->ctx.TryCancel(); }

Result<AnimateSession> Client::StartSession(const AnimateOptions& options) const {
  auto impl = std::make_unique<AnimateSession::Impl>();
  impl_->SetDeadline(&impl->ctx, options.deadline);
  impl->stream = impl_->stub->AnimateStream(&impl->ctx);
  lipcart::v1::AnimateStreamRequest first;
  ToProto(options, first.mutable_options());
  if (!impl->stream->Write(first)) {
    impl->writes_done = true;
    return impl->EndCall();
  }
  return AnimateSession(std::move(impl));
}

}  // namespace lipcart::client
