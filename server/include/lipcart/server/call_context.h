// State shared by every call of one service instance, and the pacing/flow-control helper
// both streaming reactors use.
#pragma once

#include <grpcpp/alarm.h>
#include <grpcpp/server_context.h>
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
  int max_finishing_streams = 4096;
  Metrics* metrics = nullptr;  // never null once the service runs
  std::atomic<int> active_streams{0};
  std::atomic<int> finishing_streams{0};  // released slots whose reactor is not yet deleted
};

// A slot under ServiceContext::max_concurrent_streams, held for a streaming call's life. A
// call is refused a slot also when max_finishing_streams released slots still have their
// reactor alive.
class StreamSlot {
 public:
  explicit StreamSlot(ServiceContext* ctx);
  ~StreamSlot();
  StreamSlot(const StreamSlot&) = delete;
  StreamSlot& operator=(const StreamSlot&) = delete;
  bool acquired() const { return acquired_; }
  // RESOURCE_EXHAUSTED naming the limit that refused the slot; only when !acquired().
  grpc::Status RefusalStatus() const;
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
  bool finishing_ = false;  // released, counted in finishing_streams until destroyed
  bool refused_for_finishing_ = false;
};

// How a streaming call ended, as the server knows it in OnDone: what lipcart_calls_finished_total
// counts it under is decided from this by CountedCode.
struct CallEnd {
  grpc::StatusCode finished = grpc::StatusCode::UNKNOWN;  // the status the reactor passed to Finish
  // ServerContextBase::IsCancelled() in OnDone, where it is settled (gRPC runs OnDone only
  // after the call's close-on-server op): the call failed before the status reached the
  // client (client cancel or deadline, lost connection), so the client never got `finished`.
  bool cancelled = false;
  std::chrono::system_clock::time_point accepted;  // when the reactor was created
  std::chrono::system_clock::time_point deadline;  // the server's copy of the call's deadline
  std::chrono::system_clock::time_point now;       // when OnDone ran
};

// A cancelled call still counts as DEADLINE_EXCEEDED this long before the server's copy of its
// deadline. A client whose deadline passes resets the stream and reports DEADLINE_EXCEEDED
// itself; the server cannot tell that reset from a TryCancel, and its copy of the deadline is
// later than the client's, by (a) the request's one-way latency minus the reset's (the two
// mostly cancel out; this covers their jitter and scheduling on a loaded machine), plus
// (b) kDeadlineRoundingFraction below. A client that cancels on purpose within this window of
// its deadline is counted DEADLINE_EXCEEDED: the price of never counting a deadline CANCELLED.
inline constexpr std::chrono::milliseconds kDeadlineSlack{20};
// (b): gRPC sends the timeout in the grpc-timeout header rounded up to 3 significant digits
// (exact to the millisecond under 1 s, to 10 ms under 10 s, to 100 ms under 100 s, ...), at
// most 1% of the timeout, and the server's deadline is its own clock at the header plus that.
inline constexpr double kDeadlineRoundingFraction = 0.01;

// The code lipcart_calls_finished_total counts a streaming call under: the status its client
// got, as far as the server can know it. A cancelled call is DEADLINE_EXCEEDED from
// kDeadlineSlack + kDeadlineRoundingFraction * (deadline - accepted) before its deadline on,
// else CANCELLED, whatever it was finished with; any other call is what it was finished with.
grpc::StatusCode CountedCode(const CallEnd& end);

// The status a reactor gives Finish for a call that ended under it (the client has its own
// status; CountedCode decides what is counted): DEADLINE_EXCEEDED once the deadline has
// passed, else CANCELLED.
grpc::Status EndedStatus(const grpc::ServerContextBase& call);
// Whether the call has ended under the reactor (client cancel, deadline, lost connection)
// rather than the client half-closing: gRPC fails a pending read in both cases, and may do so
// before OnCancel runs (and before IsCancelled() is true: CountedCode in OnDone covers that).
bool CallEnded(const grpc::ServerContextBase& call);

// One streaming call's entry in lipcart_calls_finished_total. Reactors own one, tell it what
// they pass to Finish (under their mutex), and call Count in OnDone.
class CallCounter {
 public:
  // `call` outlives the reactor (gRPC deletes the context after OnDone).
  CallCounter(Metrics* metrics, const grpc::ServerContextBase* call)
      : metrics_(metrics), call_(call), accepted_(std::chrono::system_clock::now()) {}
  // `refusal`: RESOURCE_EXHAUSTED at the concurrency limit, before any work. That is the
  // server's own decision, counted at once and as itself even if the client has gone
  // (tests/soak/overload.sh matches the server's refusals against its testers' as soon as
  // the testers have exited).
  void Finished(const grpc::Status& status, bool refusal = false);
  // Counts a call that was not refused, by CountedCode. Only meaningful in OnDone.
  void Count() const;

 private:
  Metrics* metrics_;
  const grpc::ServerContextBase* call_;
  std::chrono::system_clock::time_point accepted_;
  grpc::StatusCode finished_ = grpc::StatusCode::UNKNOWN;
  bool refused_ = false;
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
