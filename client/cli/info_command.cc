// `lipcart-client info` and `lipcart-client health`.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "connection_flags.h"
#include "lipcart/labels.h"

namespace lipcart::client::cli {

int Fail(const Status& status) {
  std::fprintf(stderr, "lipcart-client: %s\n", status.ToString().c_str());
  return status.code() == Code::kInvalidArgument || status.code() == Code::kNotFound ? 2 : 1;
}

Result<std::vector<TimedPhone>> ReadPhones(const std::string& path,
                                           const PhoneInputOptions& options) {
  auto labels = ReadPhoneInput(path, options);
  if (!labels.ok()) {
    const bool missing = labels.status().code() == StatusCode::kIoError ||
                         labels.status().code() == StatusCode::kNotFound;
    return Status(missing ? Code::kNotFound : Code::kInvalidArgument, labels.status().message());
  }
  std::vector<TimedPhone> phones;
  for (const auto& seg : *labels) {
    phones.push_back({seg.label.empty() ? "sil" : seg.label, seg.start, seg.end});
  }
  return phones;
}

namespace {

struct InfoArgs {
  ConnectionFlags connection;
  std::string model;
};

int RunInfo(const InfoArgs& a) {
  auto client = Connect(a.connection);
  if (!client.ok()) return Fail(client.status());
  auto info = client->Info(a.model);
  if (!info.ok()) return Fail(info.status());
  std::printf("model        %s%s\nversion      %s\n", info->name.c_str(),
              info->is_default ? " (default)" : "", info->version.c_str());
  std::printf("frame rate   %lld/%lld (%.5f Hz)\n", static_cast<long long>(info->frame_rate.num),
              static_cast<long long>(info->frame_rate.den), info->frame_rate.hz());
  std::printf("markers      %zu (%d values per frame), dims %d\n", info->marker_names.size(),
              info->values_per_frame, info->dims);
  std::printf("phones       %zu:", info->phones.size());
  for (const auto& [name, kind] : info->phones) std::printf(" %s", name.c_str());
  std::printf("\nmodels      ");
  for (const auto& m : info->available_models) std::printf(" %s", m.c_str());
  std::printf("\n");
  return 0;
}

int RunHealth(const InfoArgs& a) {
  auto client = Connect(a.connection);
  if (!client.ok()) return Fail(client.status());
  auto status = client->Health(a.model);
  if (!status.ok()) {
    std::printf("%s\n", status.status().ToString().c_str());
    return 1;
  }
  std::printf("%s\n", status->c_str());
  return *status == "SERVING" ? 0 : 1;
}

}  // namespace

void AddInfoCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Describe the server's model");
  AddConnectionFlags(cmd, &args->connection);
  cmd->add_option("--model", args->model, "Model name (default: the server's default)");
  cmd->callback([args, exit_code] { *exit_code = RunInfo(*args); });
}

void AddHealthCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd =
      app.add_subcommand("health", "grpc.health.v1 Check; exit 0 when SERVING, 1 otherwise");
  AddConnectionFlags(cmd, &args->connection);
  cmd->add_option("--service", args->model, "Service name (default: the whole server)");
  cmd->callback([args, exit_code] { *exit_code = RunHealth(*args); });
}

}  // namespace lipcart::client::cli
