// lipcart::client: a thin C++ client for the lipcart.v1 Animator service.
//
// Errors are values: every call returns a Status or a Result<T> whose code is the gRPC code
// (a connection refused is kUnavailable, a passed deadline kDeadlineExceeded) and whose
// ToString() starts with the gRPC code name. Nothing here throws; no gRPC or protobuf type
// appears in this header.
//
// Thread safety: a Client is cheap to copy (copies share one channel) and its methods may be
// called from any number of threads at once. An AnimateSession is used by at most one
// pushing thread (Push/Finish) and one receiving thread (Next/ReceiveAll) at a time.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "lipcart/timing.h"

namespace lipcart::client {

// The gRPC status codes, with the same numeric values.
enum class Code {
  kOk = 0,
  kCancelled = 1,
  kUnknown = 2,
  kInvalidArgument = 3,
  kDeadlineExceeded = 4,
  kNotFound = 5,
  kAlreadyExists = 6,
  kPermissionDenied = 7,
  kResourceExhausted = 8,
  kFailedPrecondition = 9,
  kAborted = 10,
  kOutOfRange = 11,
  kUnimplemented = 12,
  kInternal = 13,
  kUnavailable = 14,
  kDataLoss = 15,
  kUnauthenticated = 16,
};

// "UNAVAILABLE", "INVALID_ARGUMENT", ...
const char* CodeName(Code code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}
  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }
  // "UNAVAILABLE: failed to connect to all addresses; ..." for logs and CLI output.
  std::string ToString() const;

 private:
  Code code_ = Code::kOk;
  std::string message_;
};

// A value or the (non-OK) Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}         // NOLINT(google-explicit-constructor)
  Result(Status status) : v_(std::move(status)) {}  // NOLINT(google-explicit-constructor)
  bool ok() const { return std::holds_alternative<T>(v_); }
  Status status() const { return ok() ? Status() : std::get<Status>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T& value() & { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::variant<T, Status> v_;
};

struct ClientOptions {
  // Deadline of each call unless the call's own options set one. Animate's deadline covers
  // the whole stream, so paced (realtime) calls need at least the utterance's duration.
  std::chrono::milliseconds default_deadline{30'000};
  // TLS: when use_tls is true, the server's certificate is checked against these PEM roots
  // (empty = the system roots). Insecure (plaintext) otherwise.
  bool use_tls = false;
  std::string tls_root_certs_pem;
  // Mutual TLS: this PEM certificate chain and private key are presented to the server (both
  // or neither; needs use_tls).
  std::string tls_client_cert_pem;
  std::string tls_client_key_pem;
  // The name the server's certificate must carry, instead of the address's host: for a
  // server reached by IP or through a tunnel whose certificate names a DNS name. Empty = the
  // host of the address. Needs use_tls.
  std::string tls_server_name;
  // Sent as `authorization: Bearer <token>` with every call (gRPC call credentials). Needs
  // use_tls: Connect refuses to send a token in plaintext, where anyone on the path reads it.
  std::string bearer_token;
  // Largest message accepted from the server (bytes); a 1000-frame float chunk is ~700 KB.
  int max_receive_message_bytes = 16 << 20;
  // How long Connect waits for the channel to be ready; 0 = do not wait (connect lazily,
  // and the first call reports UNAVAILABLE if the server is not there).
  std::chrono::milliseconds connect_timeout{0};
};

// One phone: a label of the model's phone set (the server normalises case and stress digits;
// sil, pau, sp and h# are silence) and its span [start, end) in 100 ns ticks.
struct TimedPhone {
  std::string name;
  Ticks start = 0;
  Ticks end = 0;
};

enum class Encoding { kFloat32, kInt16 };
enum class Pacing { kAsFastAsPossible, kRealtime };

struct AnimateOptions {
  std::string model;                     // empty = the server's default model
  uint32_t frames_per_chunk = 0;         // 0 = the server's default (30); at most 1000
  std::vector<std::string> markers;      // output only these, in this order; empty = all
  std::optional<FrameRate> output_rate;  // unset = the model's rate
  Encoding encoding = Encoding::kFloat32;
  Pacing pacing = Pacing::kAsFastAsPossible;
  std::chrono::milliseconds deadline{0};  // 0 = ClientOptions::default_deadline
};

// One received chunk, already decoded to floats (int16 chunks too).
struct Chunk {
  int64_t first_frame = 0;  // index of the first frame in the utterance
  double first_frame_seconds = 0.0;
  int frame_count = 0;
  int values_per_frame = 0;   // 3 x markers
  std::vector<float> values;  // frame_count x values_per_frame, frame-major, mm
  bool last = false;          // the utterance's last chunk
  int64_t total_frames = 0;   // set on the last chunk
};

// A whole utterance's frames.
struct Frames {
  FrameRate rate;                         // frame n is at n * rate.den / rate.num s
  int values_per_frame = 0;               // 3 x marker_names.size()
  std::vector<std::string> marker_names;  // the markers output, in order
  std::vector<float> values;              // num_frames() x values_per_frame, frame-major, mm
  int64_t num_frames() const {
    return values_per_frame == 0 ? 0 : static_cast<int64_t>(values.size()) / values_per_frame;
  }
};

struct ModelInfo {
  std::string name, version;
  std::vector<std::string> marker_names;
  int dims = 0;  // KLT dimensions
  int values_per_frame = 0;
  FrameRate frame_rate;
  std::vector<std::pair<std::string, std::string>> phones;  // name, kind
  bool is_default = false;
  std::vector<std::string> available_models;
};

// Called once per chunk, in order; returning a non-OK status cancels the call and becomes
// its result.
using ChunkCallback = std::function<Status(const Chunk&)>;

// An AnimateStream call: push phones as the TTS engine produces them, then Finish; chunks
// arrive as soon as the server has determined them.
class AnimateSession {
 public:
  ~AnimateSession();  // cancels the call if it is still open
  AnimateSession(AnimateSession&&) noexcept;
  AnimateSession& operator=(AnimateSession&&) noexcept;

  // Sends phones (contiguous with those already pushed). Fails once the call has ended.
  Status Push(const std::vector<TimedPhone>& phones);
  // Ends the utterance (half-closes the request stream).
  Status Finish();
  // Blocks for the next chunk: true with *chunk set, false when the stream ended OK, or the
  // call's error.
  Result<bool> Next(Chunk* chunk);
  // Calls `on_chunk` for every remaining chunk, then returns the call's final status.
  Status ReceiveAll(const ChunkCallback& on_chunk);
  // Ends the call early; Next then reports CANCELLED.
  void Cancel();

  struct Impl;
  explicit AnimateSession(std::unique_ptr<Impl> impl);

 private:
  std::unique_ptr<Impl> impl_;
};

class Client {
 public:
  // Creates a channel to `address` ("host:port", "unix:/path", any gRPC target). With a
  // connect_timeout, fails with UNAVAILABLE when the server is not reachable in time.
  static Result<Client> Connect(std::string address, ClientOptions options = {});

  // The description of `model` (empty = the default model).
  Result<ModelInfo> Info(const std::string& model = "") const;

  // All frames of the utterance. Marker names and the rate come from the options or, when
  // those leave them unset, from the model's info (one extra call, cached per model).
  Result<Frames> Animate(const std::vector<TimedPhone>& phones,
                         const AnimateOptions& options = {}) const;
  // Chunk by chunk, without keeping them.
  Status Animate(const std::vector<TimedPhone>& phones, const AnimateOptions& options,
                 const ChunkCallback& on_chunk) const;

  // Opens an AnimateStream call; the options go in its first message.
  Result<AnimateSession> StartSession(const AnimateOptions& options = {}) const;

  // grpc.health.v1.Health/Check for `service` (empty = the whole server): "SERVING",
  // "NOT_SERVING", "SERVICE_UNKNOWN" or "UNKNOWN".
  Result<std::string> Health(const std::string& service = "") const;

  const std::string& address() const;

  struct Impl;

 private:
  explicit Client(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

}  // namespace lipcart::client
