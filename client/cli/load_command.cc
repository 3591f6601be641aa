// `lipcart-client load`: binds flags to LoadOptions and prints the LoadReport.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "connection_flags.h"
#include "load.h"

namespace lipcart::client::cli {
namespace {

struct LoadArgs {
  LoadOptions options;
  ConnectionFlags connection;
  std::string phones, rate, half_close = "after-phones";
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
  if (a.half_close == "after-phones") {
    a.options.half_close = HalfClose::kAfterPhones;
  } else if (a.half_close == "never") {
    a.options.half_close = HalfClose::kNever;
  } else if (a.half_close == "before-any-message") {
    a.options.half_close = HalfClose::kBeforeAnyMessage;
  } else {
    return Fail(Status(
        Code::kInvalidArgument,
        "--half-close '" + a.half_close + "': expected after-phones, never or before-any-message"));
  }
  auto connection = MakeClientOptions(a.connection);
  if (!connection.ok()) return Fail(connection.status());
  a.options.server = a.connection.server;
  a.options.connection = std::move(connection).value();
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
  AddConnectionFlags(cmd, &args->connection, "Server address (loopback unless --allow-remote)");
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
  // Misbehaving clients for soak and fault tests (tests/soak).
  cmd->add_flag("--stream", o.stream, "AnimateStream calls (options and phones in one message)");
  cmd->add_option("--half-close", args->half_close,
                  "With --stream: after-phones, never, or before-any-message")
      ->capture_default_str();
  cmd->add_option("--read-fraction", o.read_fraction,
                  "Read at this fraction of the frame rate (0 = as fast as frames come)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--stop-reading-after", o.stop_reading_after,
                  "Stop reading after this many chunks (0 = never)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--cancel-after", o.cancel_after_s,
                  "Seconds after its start at which the client cancels each call (0 = never)")
      ->check(CLI::Range(0.0, kMaxLoadDurationS));
  cmd->add_option("--deadline", o.deadline_s,
                  "Per-call deadline, s (0 = utterance + 10 s when paced, else 30 s)")
      ->check(CLI::Range(0.0, kMaxLoadDurationS));
  cmd->add_option("--max-calls", o.max_calls, "Calls to start in total (0 = keep restarting)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--connect-first", o.connect_first,
                "Connect every channel (up to 5 s) before the first call");
  cmd->add_option("--window", o.window_s, "Report lateness per window of this many seconds")
      ->check(CLI::Range(0.0, kMaxLoadDurationS));
  cmd->callback([args, exit_code] { *exit_code = RunLoadCommand(*args); });
}

}  // namespace lipcart::client::cli
