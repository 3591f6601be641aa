// The state behind a Client handle: one channel and stub shared by every copy.
#pragma once

#include <grpcpp/grpcpp.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "lipcart/client/client.h"
#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::client {

struct Client::Impl {
  std::string address;
  ClientOptions options;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<lipcart::v1::Animator::Stub> stub;
  // Model info fetched by Animate to name markers and rates, per model name.
  mutable std::mutex mu;
  mutable std::map<std::string, ModelInfo> info_cache;

  // Applies the call's deadline, or the client's default.
  void SetDeadline(grpc::ClientContext* ctx, std::chrono::milliseconds deadline) const {
    const auto d = deadline.count() > 0 ? deadline : options.default_deadline;
    ctx->set_deadline(std::chrono::system_clock::now() + d);
  }
};

}  // namespace lipcart::client
