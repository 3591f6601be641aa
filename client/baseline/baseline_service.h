// The bare-gRPC baseline: the lipcart.v1 Animator service with no synthesis. It streams
// FrameChunk messages of the real service's shape (same frames per chunk, values per frame
// and total frame count floor(end * rate) + 1) filled with a constant, so a load test run
// against both measures the service's own cost as a ratio.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::client {

struct BaselineOptions {
  uint32_t values_per_frame = 174;         // floats per frame when the request names no markers
  uint32_t default_frames_per_chunk = 30;  // when the request says 0
  float fill_value = 1.0f;                 // every value of every frame (mm)
};

// GetModelInfo describes a fake model "baseline" (markers m0.., 59.94 Hz) so that clients
// needing marker names work. Animate honours frames_per_chunk, markers (count only),
// output_rate, encoding and PACING_REALTIME (timers, no blocking). AnimateStream sends the
// frames before the pushed phones' end as phones arrive and the rest on half-close; it
// ignores pacing.
class BaselineService final : public lipcart::v1::Animator::CallbackService {
 public:
  explicit BaselineService(BaselineOptions options = {});

  grpc::ServerUnaryReactor* GetModelInfo(grpc::CallbackServerContext* ctx,
                                         const lipcart::v1::GetModelInfoRequest* request,
                                         lipcart::v1::ModelInfo* reply) override;
  grpc::ServerWriteReactor<lipcart::v1::FrameChunk>* Animate(
      grpc::CallbackServerContext* ctx, const lipcart::v1::AnimateRequest* request) override;
  grpc::ServerBidiReactor<lipcart::v1::AnimateStreamRequest, lipcart::v1::FrameChunk>*
  AnimateStream(grpc::CallbackServerContext* ctx) override;

 private:
  BaselineOptions options_;
};

struct BaselineServerOptions {
  std::string listen = "127.0.0.1:0";  // port 0 picks a free port
  BaselineOptions service;
};

// A running baseline server (for tests and the lipcart-baseline-server executable).
class BaselineServer {
 public:
  // Starts listening; returns null and sets *error when the address cannot be bound.
  static std::unique_ptr<BaselineServer> Start(const BaselineServerOptions& options,
                                               std::string* error);
  ~BaselineServer();  // shuts down, cancelling open calls
  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  void Wait();
  void Shutdown();

 private:
  BaselineServer() = default;
  std::unique_ptr<BaselineService> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
};

}  // namespace lipcart::client
