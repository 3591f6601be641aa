// lipcart-server: binds flags and environment variables to server::Options, starts the
// server, drains it on SIGTERM/SIGINT, and reloads the token file on SIGHUP. All behaviour lives in
// lipcart_server.
#include <absl/synchronization/mutex.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <thread>

#include "lipcart/server/server.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_reload = 0;

// Only set flags: everything else is unsafe in a signal handler.
extern "C" void OnSignal(int) { g_stop = 1; }
extern "C" void OnHangup(int) { g_reload = 1; }

}  // namespace

int main(int argc, char** argv) {
  // Debian's abseil keeps mutex deadlock detection on, which records every lock gRPC takes in
  // a global graph (a few % of CPU under load); it is a debugging aid, so turn it off.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  lipcart::server::Options o;
  CLI::App app{"lipcart-server: the lipcart.v1.Animator gRPC service"};
  app.add_option("--listen", o.listen_address, "host:port to listen on (port 0 = any free)")
      ->envname("LIPCART_LISTEN")
      ->capture_default_str();
  app.add_option("--model", o.model_paths,
                 "model file to load (repeatable; the first is the default)")
      ->envname("LIPCART_MODELS")
      ->delimiter(',');
  app.add_option("--models-dir", o.models_dir, "directory searched recursively for *.lcm models")
      ->envname("LIPCART_MODELS_DIR");
  app.add_option("--default-model", o.default_model, "name of the default model")
      ->envname("LIPCART_DEFAULT_MODEL");
  app.add_option("--max-phones", o.limits.max_phones, "phones per request or stream")
      ->envname("LIPCART_MAX_PHONES")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-duration", o.limits.max_duration_seconds,
                 "latest phone end time accepted, seconds")
      ->envname("LIPCART_MAX_DURATION")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-streams", o.max_concurrent_streams,
                 "concurrent Animate/AnimateStream calls; more get RESOURCE_EXHAUSTED")
      ->envname("LIPCART_MAX_STREAMS")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option(
         "--max-finishing-streams", o.max_finishing_streams,
         "finished calls whose last chunk and status their client has not yet taken "
         "(it does not drain its connection); past this, new calls get "
         "RESOURCE_EXHAUSTED too. Above --max-streams; 0 = twice --max-streams, at least 1024")
      ->envname("LIPCART_MAX_FINISHING_STREAMS")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--keepalive", o.keepalive_seconds,
                 "seconds with nothing received on a connection with calls open before the "
                 "server PINGs the client (0 = gRPC's default, 2 h)")
      ->envname("LIPCART_KEEPALIVE")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  app.add_option("--keepalive-timeout", o.keepalive_timeout_seconds,
                 "seconds a client has to answer a PING before its connection and calls end")
      ->envname("LIPCART_KEEPALIVE_TIMEOUT")
      ->check(CLI::Range(0.01, 86400.0))
      ->capture_default_str();
  app.add_option("--max-message-bytes", o.max_message_bytes, "largest request message, bytes")
      ->envname("LIPCART_MAX_MESSAGE_BYTES")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--tls-cert", o.tls_cert_path, "PEM certificate chain (with --tls-key: TLS)")
      ->envname("LIPCART_TLS_CERT");
  app.add_option("--tls-key", o.tls_key_path, "PEM private key")->envname("LIPCART_TLS_KEY");
  app.add_option("--tls-client-ca", o.tls_client_ca_path,
                 "PEM CA bundle: mutual TLS, clients must present a certificate it signed")
      ->envname("LIPCART_TLS_CLIENT_CA");
  app.add_option("--auth-tokens", o.auth_tokens_path,
                 "file of bearer tokens, one per line (# comments): every call needs one (TLS)")
      ->envname("LIPCART_AUTH_TOKENS");
  app.add_flag("--auth-exempt-health", o.auth_exempt_health,
               "with --auth-tokens: grpc.health.v1.Health needs no token (probes)")
      ->envname("LIPCART_AUTH_EXEMPT_HEALTH");
  app.add_flag("--auth-exempt-reflection", o.auth_exempt_reflection,
               "with --auth-tokens: server reflection needs no token")
      ->envname("LIPCART_AUTH_EXEMPT_REFLECTION");
  app.add_option("--metrics", o.metrics_address, "host:port for Prometheus /metrics (off if empty)")
      ->envname("LIPCART_METRICS");
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error|critical|off")
      ->envname("LIPCART_LOG_LEVEL")
      ->capture_default_str();
  app.add_option("--shutdown-grace", o.shutdown_grace_seconds,
                 "seconds open streams get to finish on SIGTERM/SIGINT")
      ->envname("LIPCART_SHUTDOWN_GRACE")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // app.exit prints the message; --help is a ParseError with code 0. Anything else is bad
    // configuration, which exits 2 (CLI11's own codes are 100 and up).
    return app.exit(e) == 0 ? 0 : 2;
  }

  spdlog::set_level(spdlog::level::from_str(o.log_level));
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGHUP, OnHangup);  // reload the token file (and never end the server)

  auto server = lipcart::server::Server::BuildAndStart(o);
  if (!server.ok()) {
    spdlog::error("{}", server.status().ToString());
    return server.status().code() == lipcart::StatusCode::kInvalidArgument ? 2 : 1;
  }
  // The main thread polls the flag; a 100 ms tick is invisible next to a 10 s grace.
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (g_reload) {
      g_reload = 0;
      if (lipcart::Status s = (*server)->ReloadTokens(); !s.ok()) {
        spdlog::error("SIGHUP: {}", s.ToString());
      }
    }
  }
  spdlog::info("signal received");
  (*server)->Shutdown();
  return 0;
}
