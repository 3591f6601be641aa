#include "lipcart/server/server.h"

#include <grpc/grpc.h>
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>

#include "lipcart/server/auth.h"

namespace lipcart::server {

namespace {

// A gRPC channel argument in milliseconds, from seconds (at least 1 ms).
int Milliseconds(double seconds) {
  return static_cast<int>(
      std::clamp(seconds * 1000.0, 1.0, double{std::numeric_limits<int>::max()}));
}

Result<std::string> ReadPemFile(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return IoError(std::string("cannot read the TLS ") + what + " file " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  // gRPC's own error for a non-PEM file is a log line and a port that does not bind.
  if (ss.str().find("-----BEGIN ") == std::string::npos) {
    return InvalidArgumentError(std::string("the TLS ") + what + " file " + path +
                                " holds no PEM block (-----BEGIN ...)");
  }
  return ss.str();
}

// The token file, its warnings (e.g. readable by every user) logged; at start and on reload.
Result<TokenSet> LoadTokenFile(const std::string& path) {
  std::vector<std::string> warnings;
  auto tokens = ReadTokenFile(path, &warnings);
  if (tokens.ok()) {
    for (const auto& w : warnings) spdlog::warn("{}", w);
  }
  return tokens;
}

// With --auth-tokens, `*processor` is set to the token check, kept for ReloadTokens.
Result<std::shared_ptr<grpc::ServerCredentials>> Credentials(
    const Options& options, Metrics* metrics, std::shared_ptr<BearerTokenProcessor>* processor) {
  if (options.auth_tokens_path.empty() &&
      (options.auth_exempt_health || options.auth_exempt_reflection)) {
    return InvalidArgumentError(
        "--auth-exempt-health/--auth-exempt-reflection only apply with --auth-tokens");
  }
  const bool tls = !options.tls_cert_path.empty() || !options.tls_key_path.empty();
  if (!tls) {
    if (!options.tls_client_ca_path.empty()) {
      return InvalidArgumentError(
          "--tls-client-ca (mutual TLS) needs TLS: give --tls-cert and --tls-key too");
    }
    if (!options.auth_tokens_path.empty()) {
      return InvalidArgumentError(
          "--auth-tokens needs TLS (--tls-cert and --tls-key): a bearer token sent in "
          "plaintext can be read off the wire");
    }
    return grpc::InsecureServerCredentials();
  }
  if (options.tls_cert_path.empty() || options.tls_key_path.empty()) {
    return InvalidArgumentError("TLS needs both a certificate and a key file");
  }
  auto cert = ReadPemFile(options.tls_cert_path, "certificate");
  if (!cert.ok()) return cert.status();
  auto key = ReadPemFile(options.tls_key_path, "key");
  if (!key.ok()) return key.status();
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({*key, *cert});
  if (!options.tls_client_ca_path.empty()) {
    auto ca = ReadPemFile(options.tls_client_ca_path, "client CA");
    if (!ca.ok()) return ca.status();
    ssl.pem_root_certs = *ca;
    ssl.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  auto credentials = grpc::SslServerCredentials(ssl);
  if (!options.auth_tokens_path.empty()) {
    auto tokens = LoadTokenFile(options.auth_tokens_path);
    if (!tokens.ok()) return tokens.status();
    spdlog::info("bearer tokens required ({} accepted){}{}", tokens->size(),
                 options.auth_exempt_health ? "; health exempt" : "",
                 options.auth_exempt_reflection ? "; reflection exempt" : "");
    *processor = std::make_shared<BearerTokenProcessor>(
        std::move(tokens).value(),
        AuthExemptions{options.auth_exempt_health, options.auth_exempt_reflection}, metrics);
    credentials->SetAuthMetadataProcessor(*processor);
  }
  return credentials;
}

}  // namespace

Result<std::unique_ptr<Server>> Server::BuildAndStart(const Options& options) {
  auto registry = ModelRegistry::Load(options);
  if (!registry.ok()) return registry.status();
  return BuildAndStart(options, std::move(registry).value());
}

Result<std::unique_ptr<Server>> Server::BuildAndStart(const Options& options,
                                                      ModelRegistry registry) {
  if (registry.empty()) return FailedPreconditionError("no model is loaded");
  if (options.max_finishing_streams != 0 &&
      options.max_finishing_streams <= options.max_concurrent_streams) {
    return InvalidArgumentError(
        "--max-finishing-streams (" + std::to_string(options.max_finishing_streams) +
        ") must be above --max-streams (" + std::to_string(options.max_concurrent_streams) +
        "): each call counts as finishing until gRPC deletes it, just after its client has "
        "the status, so a client that starts its next call at once would be refused");
  }
  if (!(options.keepalive_seconds >= 0) || !(options.keepalive_timeout_seconds > 0)) {
    return InvalidArgumentError(
        "--keepalive must be >= 0 s (0 = gRPC's default of 2 h) and "
        "--keepalive-timeout > 0 s");
  }
  std::unique_ptr<Server> server(new Server(options, std::move(registry)));
  LIPCART_RETURN_IF_ERROR(server->Start());
  return server;
}

Server::Server(const Options& options, ModelRegistry registry)
    : options_(options), registry_(std::move(registry)) {
  context_.registry = &registry_;
  context_.limits = options_.limits;
  context_.max_concurrent_streams = options_.max_concurrent_streams;
  context_.max_finishing_streams =
      options_.max_finishing_streams != 0
          ? options_.max_finishing_streams
          : static_cast<int>(std::clamp<int64_t>(2 * int64_t{options_.max_concurrent_streams}, 1024,
                                                 std::numeric_limits<int>::max()));
  context_.metrics = &metrics_;
  service_ = std::make_unique<AnimatorService>(&context_);
}

Server::~Server() { Shutdown(std::chrono::milliseconds(0)); }

Status Server::Start() {
  spdlog::set_level(spdlog::level::from_str(options_.log_level));
  if (!options_.metrics_address.empty()) {
    LIPCART_RETURN_IF_ERROR(metrics_.Expose(options_.metrics_address));
  }
  auto credentials = Credentials(options_, &metrics_, &token_processor_);
  if (!credentials.ok()) return credentials.status();

  // Both are process-wide switches that must be set before any builder runs.
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  grpc::ServerBuilder builder;
  builder.AddListeningPort(options_.listen_address, *credentials, &port_);
  builder.RegisterService(service_.get());
  builder.SetMaxReceiveMessageSize(options_.max_message_bytes);
  if (options_.keepalive_seconds > 0) {
    builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS,
                               Milliseconds(options_.keepalive_seconds));
    builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS,
                               Milliseconds(options_.keepalive_timeout_seconds));
    // Otherwise the server stops pinging after 2 PINGs with no data sent between them: an
    // AnimateStream waiting for phones, or one whose writes are blocked, would go unwatched.
    builder.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  }
  server_ = builder.BuildAndStart();
  if (!server_ || port_ == 0) {
    server_.reset();
    return IoError("cannot listen on " + options_.listen_address);
  }
  // Models are loaded before the server exists, so SERVING is true from the first call.
  server_->GetHealthCheckService()->SetServingStatus(true);
  const char* security = options_.tls_cert_path.empty()        ? "plaintext"
                         : options_.tls_client_ca_path.empty() ? "TLS"
                                                               : "mutual TLS";
  spdlog::info("lipcart-server listening on {} (port {}, {}{})", options_.listen_address, port_,
               security, options_.auth_tokens_path.empty() ? "" : ", bearer tokens");
  for (const auto& name : registry_.names()) {
    auto synth = registry_.Find(name);
    spdlog::info("model '{}'{}: {} markers, {} KLT dims, {}/{} Hz", name,
                 name == registry_.default_name() ? " (default)" : "",
                 (*synth)->model().marker_names.size(), (*synth)->model().dims(),
                 (*synth)->model().frame_rate.num, (*synth)->model().frame_rate.den);
  }
  if (!options_.metrics_address.empty()) {
    spdlog::info("metrics on http://{}/metrics (port {})", options_.metrics_address,
                 metrics_.port());
  }
  return Status::Ok();
}

Status Server::ReloadTokens() {
  if (!token_processor_) {
    return FailedPreconditionError(
        "no --auth-tokens file was given, so there is nothing to reload");
  }
  auto tokens = LoadTokenFile(options_.auth_tokens_path);
  if (!tokens.ok()) {
    return Status(tokens.status().code(),
                  tokens.status().message() + " (the tokens loaded before stay in force)");
  }
  const size_t n = tokens->size();
  token_processor_->ReplaceTokens(std::move(tokens).value());
  spdlog::info("bearer tokens reloaded from {} ({} accepted)", options_.auth_tokens_path, n);
  return Status::Ok();
}

void Server::Shutdown() {
  Shutdown(
      std::chrono::milliseconds(static_cast<int64_t>(options_.shutdown_grace_seconds * 1000.0)));
}

void Server::Shutdown(std::chrono::milliseconds grace) {
  std::lock_guard lock(shutdown_mu_);
  if (shut_down_ || !server_) return;
  shut_down_ = true;
  spdlog::info("shutting down: NOT_SERVING, {} open streams get {} ms to finish", active_streams(),
               grace.count());
  server_->GetHealthCheckService()->SetServingStatus(false);
  // Stops new calls at once; waits for open ones until the deadline, then cancels them
  // (the reactors honour OnCancel), and returns when all have ended.
  server_->Shutdown(std::chrono::system_clock::now() + grace);
  server_->Wait();
  spdlog::info("shut down");
}

void Server::Wait() {
  if (server_) server_->Wait();
}

}  // namespace lipcart::server
