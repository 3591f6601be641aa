// lipcart-client: talks to a lipcart.v1 server (info, health, animate, load).
#include <absl/synchronization/mutex.h>

#include <CLI/CLI.hpp>

#include "commands.h"

int main(int argc, char** argv) {
  // Debian's abseil keeps mutex deadlock detection on, which records every lock gRPC takes in
  // a global graph (a few % of CPU under load); it is a debugging aid, so turn it off.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  CLI::App app{"lipcart-client: the lipcart.v1 speech-animation service from the command line"};
  app.require_subcommand(1);
  int exit_code = 0;
  lipcart::client::cli::AddInfoCommand(app, &exit_code);
  lipcart::client::cli::AddHealthCommand(app, &exit_code);
  lipcart::client::cli::AddAnimateCommand(app, &exit_code);
  lipcart::client::cli::AddLoadCommand(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit_code;
}
