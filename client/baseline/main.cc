// lipcart-baseline-server: the bare-gRPC baseline (see baseline_service.h). main only binds
// flags to options; SIGINT/SIGTERM only set a flag that the main thread polls.
#include <absl/synchronization/mutex.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <thread>

#include "baseline_service.h"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  // Debian's abseil keeps mutex deadlock detection on, which records every lock gRPC takes in
  // a global graph (a few % of CPU under load); it is a debugging aid, so turn it off.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  lipcart::client::BaselineServerOptions options;
  options.listen = "127.0.0.1:50052";
  CLI::App app{"Bare-gRPC lipcart.v1 Animator baseline: same chunks, no synthesis"};
  app.add_option("--listen", options.listen, "Address to listen on")->capture_default_str();
  app.add_option("--values-per-frame", options.service.values_per_frame,
                 "Floats per frame when a request names no markers")
      ->capture_default_str()
      ->check(CLI::Range(3u, 30000u));
  app.add_option("--frames-per-chunk", options.service.default_frames_per_chunk,
                 "Frames per chunk when a request says 0")
      ->capture_default_str()
      ->check(CLI::Range(1u, 1000u));
  CLI11_PARSE(app, argc, argv);

  std::string error;
  auto server = lipcart::client::BaselineServer::Start(options, &error);
  if (!server) {
    std::fprintf(stderr, "lipcart-baseline-server: %s\n", error.c_str());
    return 1;
  }
  std::printf("lipcart-baseline-server listening on %s (port %d)\n", options.listen.c_str(),
              server->port());
  std::fflush(stdout);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server->Shutdown();
  return 0;
}
