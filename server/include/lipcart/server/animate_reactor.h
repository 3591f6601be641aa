// Animate: one request with every phone, frames streamed back in chunks. All phones are
// validated and pushed up front (errors before any frame); chunks are then built one at a
// time in OnWriteDone, so at most one chunk per call is ever buffered.
#pragma once

#include "lipcart/server/streaming_reactor.h"
#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::server {

class AnimateReactor final : public StreamingReactor<grpc::ServerWriteReactor<v1::FrameChunk>> {
 public:
  // `call` outlives the reactor (gRPC deletes the context after OnDone).
  AnimateReactor(ServiceContext* ctx, const grpc::CallbackServerContext* call,
                 const v1::AnimateRequest& request);

 private:
  Status Start(const v1::AnimateRequest& request);
};

}  // namespace lipcart::server
