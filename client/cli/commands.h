// Subcommands of `lipcart-client`. Each Add*Command binds flags to an options struct and
// sets *exit_code when it runs: 0 success, 1 failure (server or network), 2 bad input.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "lipcart/client/client.h"
#include "lipcart/phone_input.h"

namespace lipcart::client::cli {

inline constexpr const char* kDefaultServer = "127.0.0.1:50051";

void AddInfoCommand(CLI::App& app, int* exit_code);
void AddHealthCommand(CLI::App& app, int* exit_code);
void AddAnimateCommand(CLI::App& app, int* exit_code);
void AddLoadCommand(CLI::App& app, int* exit_code);

// Prints "lipcart-client: <status>" and returns the exit code for it.
int Fail(const Status& status);

// Reads a phone file with core's ReadPhoneInput (the same readers and phone maps as
// `lipcart synth`: .lab, .TextGrid, .pho, .json, .marks/.jsonl) into client phones; labels
// are sent as mapped, empty (silence) labels become "sil".
Result<std::vector<TimedPhone>> ReadPhones(const std::string& path,
                                           const PhoneInputOptions& options = {});

}  // namespace lipcart::client::cli
