// The load tester behind `lipcart-client load`: N concurrent Animate (or AnimateStream) calls,
// restarted as they finish, for a fixed time, on gRPC's callback API (no thread per stream).
// The client behaviours at the end of LoadOptions (slow and stalled readers, cancels, tiny
// deadlines, half-close) are the misbehaving clients of the soak and fault tests (tests/soak).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "lipcart/client/client.h"

namespace lipcart::client {

inline constexpr int kMaxLoadConcurrency = 5000;
inline constexpr double kMaxLoadDurationS = 3600.0;

// When an AnimateStream load call half-closes its request stream.
enum class HalfClose {
  kAfterPhones,       // after the first (only) message: the normal end of an utterance
  kNever,             // never: the server waits for more phones until the call ends
  kBeforeAnyMessage,  // at once, with no message (the server answers INVALID_ARGUMENT)
};

struct LoadOptions {
  std::string server = "127.0.0.1:50051";
  // TLS, client certificate and bearer token of the calls (lipcart/client/channel.h); its
  // deadline and connect timeout are not used here.
  ClientOptions connection;
  int concurrency = 1;     // calls open at once, 1..kMaxLoadConcurrency
  double duration_s = 10;  // seconds of load, (0, kMaxLoadDurationS]; open calls are then cancelled
  bool paced = false;      // PACING_REALTIME: also measure per-frame lateness
  bool allow_remote = false;       // by default only loopback (and unix:) targets are accepted
  std::vector<TimedPhone> phones;  // one utterance; empty = a built-in 1.2 s "hello world"
  std::string model;               // empty = the server's default
  bool int16 = false;              // ENCODING_INT16
  // Frames per chunk; 0 = the server's default for fast calls and 1 for paced ones, so that
  // lateness measures pacing rather than chunking.
  uint32_t frames_per_chunk = 0;
  FrameRate rate;  // requested output rate; frame n is due n / rate after the call starts
  // Latency samples kept per metric (reservoir sampling beyond this), which bounds memory.
  size_t max_samples = 1'000'000;
  // Channels the calls are spread over (0 = one per 100 calls, at most 16).
  int channels = 0;
  // Seconds over which the first `concurrency` calls are started, evenly spaced (0 = all at
  // once). Independent clients do not start in lockstep; a ramp keeps the load tester from
  // measuring its own synchronised bursts. Counted in the duration.
  double ramp_s = 0;

  // Client behaviours for soak and fault tests. The defaults are a well-behaved client.
  // AnimateStream instead of Animate: the options and every phone go in the first message.
  bool stream = false;
  // AnimateStream only: when the client half-closes its request stream.
  HalfClose half_close = HalfClose::kAfterPhones;
  // Read at this fraction of the frame rate (0 = as fast as frames come): after a chunk of k
  // frames the next read starts k / (rate * read_fraction) s later, so 0.1 is a tenth of real
  // time. In (0, 1] or 0.
  double read_fraction = 0;
  // Stop reading after this many chunks (0 = never); the call stays open until its deadline,
  // the server ends it, or the run ends.
  int64_t stop_reading_after = 0;
  // The client cancels each call this long after its start (0 = never). Such calls are
  // counted in calls_cancelled, not errors.
  double cancel_after_s = 0;
  // Per-call deadline, s (0 = the utterance + 10 s when paced, 30 s otherwise).
  double deadline_s = 0;
  // Calls started in total (0 = no limit: calls restart until the run ends). The run ends
  // early once they have all finished.
  int64_t max_calls = 0;
  // Lateness percentiles per window of this many seconds of the run (0 = none), by the
  // frame's arrival time; shows a burst's effect in the same run. At most 3600 windows.
  double window_s = 0;
  // Wait (up to 5 s) for every channel to connect before the first call, so that call
  // latencies exclude TCP and HTTP/2 setup: how fast a refusal comes back, not a connect.
  bool connect_first = false;
};

// Per-window lateness (paced only).
struct LatenessWindow {
  double start_s = 0;  // window start, seconds from the run's start
  int64_t frames = 0;  // frames that arrived in the window
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
};

struct LoadReport {
  double elapsed_s = 0;
  int concurrency = 0;
  double ramp_s = 0;
  bool paced = false;
  int64_t calls_started = 0;
  int64_t calls_ok = 0;  // finished with OK (calls cut off at the end are not counted)
  int64_t chunks = 0;
  int64_t frames = 0;
  int64_t bytes = 0;  // serialized FrameChunk bytes received
  double frames_per_s = 0;
  double mb_per_s = 0;  // 1e6 bytes per second
  // From the call's start to its first chunk, ms.
  double ttff_p50_ms = 0, ttff_p95_ms = 0, ttff_p99_ms = 0;
  // Paced only: max(0, arrival - (call start + n / rate)) per frame, ms; early frames are 0.
  double lateness_p50_ms = 0, lateness_p99_ms = 0, lateness_max_ms = 0;
  // Calls that failed (not cut off at the end, not cancelled by cancel_after_s): from the
  // call's start to its status, ms (e.g. how fast RESOURCE_EXHAUSTED comes back).
  double failed_p50_ms = 0, failed_p99_ms = 0, failed_max_ms = 0;
  int64_t calls_cancelled = 0;            // cancelled by the client (cancel_after_s)
  std::vector<LatenessWindow> windows;    // with window_s
  std::map<std::string, int64_t> errors;  // gRPC code name -> calls
};

// Runs the load; fails only on bad options (INVALID_ARGUMENT) or a refused remote address.
Result<LoadReport> RunLoad(const LoadOptions& options);

// Nearest-rank percentile (p in [0, 100]) of `samples`; 0 when empty.
double Percentile(std::vector<double> samples, double p);

// Whether a gRPC target names this machine: 127.0.0.0/8, ::1, localhost or unix:.
bool IsLoopbackAddress(const std::string& target);

std::string FormatReportTable(const LoadReport& report);
std::string FormatReportJson(const LoadReport& report);

}  // namespace lipcart::client
