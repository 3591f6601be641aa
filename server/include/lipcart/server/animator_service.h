// The lipcart.v1.Animator service on the gRPC callback API. It keeps no state of its own
// beyond the shared ServiceContext; each streaming call gets its own reactor.
#pragma once

#include "lipcart/server/call_context.h"
#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::server {

class AnimatorService final : public v1::Animator::CallbackService {
 public:
  // `ctx` must outlive the service.
  explicit AnimatorService(ServiceContext* ctx) : ctx_(ctx) {}

  grpc::ServerUnaryReactor* GetModelInfo(grpc::CallbackServerContext* context,
                                         const v1::GetModelInfoRequest* request,
                                         v1::ModelInfo* response) override;
  grpc::ServerWriteReactor<v1::FrameChunk>* Animate(grpc::CallbackServerContext* context,
                                                    const v1::AnimateRequest* request) override;
  grpc::ServerBidiReactor<v1::AnimateStreamRequest, v1::FrameChunk>* AnimateStream(
      grpc::CallbackServerContext* context) override;

 private:
  ServiceContext* ctx_;
};

// Fills `info` for the model `name` (empty = default).
Status FillModelInfo(const ModelRegistry& registry, const std::string& name, v1::ModelInfo* info);

}  // namespace lipcart::server
