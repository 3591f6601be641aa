// `lipcart-client load`: binds flags to LoadOptions and prints the LoadReport.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "load.h"

namespace lipcart::client::cli {
namespace {

struct LoadArgs {
  LoadOptions options;
  std::string phones, rate;
  bool json = false;
};

int RunLoadCommand(LoadArgs& a) {
  if (!a.phones.empty()) {
    auto phones = ReadPhones(a.phones);
    if (!phones.ok()) return Fail(phones.status());
    a.options.phones = std::move(phones).value();
  }
  if (!a.rate.empty() && !ParseFrameRate(a.rate.c_str(), &a.options.rate)) {
    return Fail(Status(Code::kInvalidArgument, "--rate '" + a.rate + "' is not a frame rate"));
  }
  auto report = RunLoad(a.options);
  if (!report.ok()) {
    Fail(report.status());
    return 2;
  }
  std::fputs((a.json ? FormatReportJson(*report) : FormatReportTable(*report)).c_str(), stdout);
  return report->errors.empty() ? 0 : 1;
}

}  // namespace

void AddLoadCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<LoadArgs>();
  LoadOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand("load", "Concurrent Animate calls for a fixed time");
  cmd->add_option("--server", o.server, "Server address (loopback unless --allow-remote)")
      ->capture_default_str();
  cmd->add_option("--concurrency", o.concurrency, "Calls open at once")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxLoadConcurrency));
  cmd->add_option("--duration", o.duration_s, "Seconds of load")
      ->capture_default_str()
      ->check(CLI::Range(0.001, kMaxLoadDurationS));
  cmd->add_option("--ramp", o.ramp_s, "Seconds over which the first calls start (0 = at once)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, kMaxLoadDurationS));
  cmd->add_flag("--paced", o.paced, "PACING_REALTIME calls; report per-frame lateness");
  cmd->add_option("--phones", args->phones,
                  "Utterance (.lab/.TextGrid/.pho/.json/.marks; default: built-in)");
  cmd->add_option("--model", o.model, "Model name (default: the server's default)");
  cmd->add_flag("--int16", o.int16, "Request ENCODING_INT16");
  cmd->add_option("--frames-per-chunk", o.frames_per_chunk,
                  "Frames per chunk (0 = server default; 1 when --paced)")
      ->check(CLI::Range(0u, 1000u));
  cmd->add_option("--rate", args->rate, "Requested output rate (default 60000/1001)");
  cmd->add_option("--channels", o.channels, "TCP connections (0 = one per 100 calls, max 16)")
      ->check(CLI::Range(0, 64));
  cmd->add_flag("--allow-remote", o.allow_remote, "Allow a non-loopback server");
  cmd->add_flag("--json", args->json, "Print the report as JSON");
  cmd->callback([args, exit_code] { *exit_code = RunLoadCommand(*args); });
}

}  // namespace lipcart::client::cli
