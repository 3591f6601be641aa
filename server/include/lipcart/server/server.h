// lipcart-server as a library: build, start, serve, drain. Used by main.cc and in-process
// by the tests.
//
//   auto server = Server::BuildAndStart(options);   // loads models, binds, SERVING
//   ...                                              // serve until told to stop
//   server->Shutdown();                              // NOT_SERVING, drain, then cancel
#pragma once

#include <grpcpp/server.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "lipcart/server/animator_service.h"
#include "lipcart/server/metrics.h"
#include "lipcart/server/model_registry.h"
#include "lipcart/server/options.h"

namespace lipcart::server {

class BearerTokenProcessor;

class Server {
 public:
  // Loads the models named by `options`, then starts serving.
  static Result<std::unique_ptr<Server>> BuildAndStart(const Options& options);
  // Serves an already loaded registry (tests, embedding).
  static Result<std::unique_ptr<Server>> BuildAndStart(const Options& options,
                                                       ModelRegistry registry);
  ~Server();  // Shutdown() with no grace if still running

  // The bound port (the chosen one when the address asked for port 0).
  int port() const { return port_; }
  // The bound port of the /metrics endpoint (the chosen one for port 0); 0 without one.
  int metrics_port() const { return metrics_.port(); }
  const ModelRegistry& registry() const { return registry_; }
  int active_streams() const { return context_.active_streams.load(); }

  // Reads the --auth-tokens file again and swaps its tokens in (rotation without a restart;
  // lipcart-server does this on SIGHUP). On any error the tokens in force stay, and the error
  // names the file and line; FailedPrecondition when the server has no token file.
  Status ReloadTokens();

  // Health NOT_SERVING, no new calls; open calls get `grace` to finish, then are cancelled.
  // Returns once every call has ended. Safe to call more than once.
  void Shutdown(std::chrono::milliseconds grace);
  void Shutdown();  // with Options::shutdown_grace_seconds
  // Blocks until Shutdown completes.
  void Wait();

 private:
  Server(const Options& options, ModelRegistry registry);
  Status Start();

  Options options_;
  ModelRegistry registry_;
  Metrics metrics_;
  ServiceContext context_;
  std::unique_ptr<AnimatorService> service_;
  std::unique_ptr<grpc::Server> server_;
  std::shared_ptr<BearerTokenProcessor> token_processor_;  // null without --auth-tokens
  int port_ = 0;
  std::mutex shutdown_mu_;
  bool shut_down_ = false;
};

}  // namespace lipcart::server
