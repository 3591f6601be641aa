// Subcommands of `lipcart-client`. Each Add*Command binds flags to an options struct and
// sets *exit_code when it runs: 0 success, 1 failure (server or network), 2 bad input.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "lipcart/client/client.h"

namespace lipcart::client::cli {

inline constexpr const char* kDefaultServer = "127.0.0.1:50051";

void AddInfoCommand(CLI::App& app, int* exit_code);
void AddHealthCommand(CLI::App& app, int* exit_code);
void AddAnimateCommand(CLI::App& app, int* exit_code);
void AddLoadCommand(CLI::App& app, int* exit_code);

// Prints "lipcart-client: <status>" and returns the exit code for it.
int Fail(const Status& status);

// Reads an HTK .lab or Praat .TextGrid file into client phones (labels sent as written;
// empty TextGrid intervals become "sil").
Result<std::vector<TimedPhone>> ReadPhones(const std::string& path);

}  // namespace lipcart::client::cli
