// State shared by every call of one service instance, and the pacing/flow-control helper
// both streaming reactors use.
#pragma once

#include <grpcpp/alarm.h>
#include <grpcpp/support/status.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>

#include "lipcart/server/chunk_encoder.h"
#include "lipcart/server/metrics.h"
#include "lipcart/server/model_registry.h"
#include "lipcart/server/options.h"
#include "lipcart/server/validation.h"

namespace lipcart::server {

struct ServiceContext {
  const ModelRegistry* registry = nullptr;
  Limits limits;
  int max_concurrent_streams = 4096;
  Metrics* metrics = nullptr;  // never null once the service runs
  std::atomic<int> active_streams{0};
};

// A slot under ServiceContext::max_concurrent_streams, held for a streaming call's life.
class StreamSlot {
 public:
  explicit StreamSlot(ServiceContext* ctx);
  ~StreamSlot();
  StreamSlot(const StreamSlot&) = delete;
  StreamSlot& operator=(const StreamSlot&) = delete;
  bool acquired() const { return acquired_; }
  // Gives the slot back (idempotent). Reactors call it when they call Finish: the client can
  // see the status, and start its next call, before gRPC runs OnDone and deletes the reactor,
  // so holding the slot until then refused a client that never had more calls open than the
  // limit.
  void Release();
  // Slots alive in this process, acquired or not: one per streaming reactor not yet deleted
  // (every reactor has one), so tests can check that no finished call is left behind.
  static int Alive();

 private:
  ServiceContext* ctx_;
  bool acquired_ = false;
};

// The outgoing half of a streaming call: the synthesis stream, the one chunk being built or
// written, and REALTIME pacing. Not thread-safe; the owning reactor holds its mutex.
class FramePump {
 public:
  using Clock = std::chrono::steady_clock;

  FramePump(ServiceContext* ctx, CallConfig config, std::unique_ptr<SynthesisStream> stream,
            Clock::time_point call_start);

  SynthesisStream* stream() { return stream_.get(); }
  // True when a chunk can be built now: a frame is final, or the utterance ended and its
  // last chunk is still to go.
  bool HasChunk() const;
  // Builds the next chunk; returns how long to wait before writing it (zero = now).
  Clock::duration BuildChunk();
  // Call right before StartWrite(&chunk()): updates metrics.
  void OnWrite();
  const v1::FrameChunk& chunk() const { return encoder_.chunk(); }
  bool last_sent() const { return last_built_; }

  static std::chrono::system_clock::time_point AlarmDeadline(Clock::duration delay);

 private:
  ServiceContext* ctx_;
  CallConfig config_;
  std::unique_ptr<SynthesisStream> stream_;
  ChunkEncoder encoder_;
  Clock::time_point start_;
  Clock::time_point due_;
  bool last_built_ = false;
  bool first_written_ = false;
};

}  // namespace lipcart::server
