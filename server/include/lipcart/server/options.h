// Server configuration: every knob of lipcart-server, with its default and unit. main.cc
// binds flags and environment variables to these fields and nothing else.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lipcart::server {

// Per-request limits. They bound the work and memory one call can cause.
struct Limits {
  int64_t max_phones = 100'000;        // phones per request (Animate) or stream (AnimateStream)
  double max_duration_seconds = 3600;  // end time of the last phone, s
  uint32_t max_frames_per_chunk = 1000;
  uint32_t default_frames_per_chunk = 30;
};

struct Options {
  // host:port; port 0 picks a free port (see Server::port()).
  std::string listen_address = "127.0.0.1:50051";
  // Model files to load; the first is the default unless default_model names another.
  std::vector<std::string> model_paths;
  // A directory searched recursively for *.lcm files, loaded in path order.
  std::string models_dir;
  // Name (Model::name) of the default model; empty = the first one loaded.
  std::string default_model;
  Limits limits;
  // Streaming calls (Animate + AnimateStream) served at once; more get RESOURCE_EXHAUSTED.
  int max_concurrent_streams = 4096;
  // Streaming calls that have finished (their slot is given back) but that gRPC has not yet
  // deleted: their last chunk and status are still queued to a client that does not drain its
  // connection. Each costs up to a stream's memory until its deadline or its connection ends,
  // so past this many, new calls are refused too (RESOURCE_EXHAUSTED). Every call is briefly
  // finishing (from its status until gRPC deletes it, after the client has the status), so a
  // client starting its next call at once can find its last one still counted: the cap must
  // be above max_concurrent_streams, with room to spare under load: at a limit of 1 and a cap
  // of 2, a back-to-back client was refused 6 of 300 calls with the machine busy. 0 = twice
  // max_concurrent_streams, and at least 1024.
  int max_finishing_streams = 0;
  // An HTTP/2 PING after this many seconds with nothing received on a connection with calls
  // open (0 = gRPC's default, 2 h); a client that does not answer within
  // keepalive_timeout_seconds has its connection closed and its calls ended. That is how a
  // frozen or vanished client gives back its streams (blocked writes hold a --max-streams
  // slot, queued statuses a finishing one) before their deadline.
  double keepalive_seconds = 60;
  double keepalive_timeout_seconds = 20;
  // Largest request message accepted, bytes (gRPC's receive limit).
  int max_message_bytes = 64 << 20;
  // PEM files; both set = TLS, both empty = plaintext.
  std::string tls_cert_path;
  std::string tls_key_path;
  // PEM CA bundle; set = mutual TLS: every client must present a certificate signed by one of
  // these CAs (verified, in its validity period) or the handshake fails. Needs TLS.
  std::string tls_client_ca_path;
  // Token file (server/include/lipcart/server/auth.h: one per line, # comments); set = every
  // call needs `authorization: Bearer <token>` with one of them, else UNAUTHENTICATED.
  // Needs TLS (gRPC 1.51 checks call metadata only on TLS ports, and a token in plaintext is
  // readable on the wire).
  std::string auth_tokens_path;
  // With auth_tokens_path: grpc.health.v1.Health / server reflection need no token (probes).
  bool auth_exempt_health = false;
  bool auth_exempt_reflection = false;
  // host:port of the Prometheus /metrics endpoint; empty = no endpoint (metrics still count).
  std::string metrics_address;
  // spdlog level name: trace, debug, info, warn, error, critical, off.
  std::string log_level = "info";
  // On shutdown, open streams get this long to finish before they are cancelled, s.
  double shutdown_grace_seconds = 10;
};

// The default model file when neither paths nor a directory is given: $LIPCART_MODEL, else
// models/default/model.lcm next to an installed or built binary, else in the source tree.
std::string DefaultModelPath();

}  // namespace lipcart::server
