// Subcommands of the offline `lipcart` tool. Each Add*Command registers its flags on `app`
// and, when run, stores its process exit code in *exit_code.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "lipcart/labels.h"
#include "lipcart/model.h"
#include "lipcart/phone_input.h"
#include "lipcart/status.h"

namespace lipcart::cli {

void AddTrainCommand(CLI::App& app, int* exit_code);
void AddSynthCommand(CLI::App& app, int* exit_code);
void AddInspectCommand(CLI::App& app, int* exit_code);
void AddCorpusCommand(CLI::App& app, int* exit_code);
void AddEvalCommand(CLI::App& app, int* exit_code);
void AddSayCommand(CLI::App& app, int* exit_code);

// Prints "lipcart: <status>" to stderr and returns 1 (2 for bad input).
int Fail(const Status& status);

// The model to use when none is named: $LIPCART_MODEL, else the bundled default model
// (models/default/model.lcm next to the installed or built tool, or in the source tree).
std::string DefaultModelPath();

// Reads `path`, or the default model when `path` is empty; a missing default model gets an
// error that says how to make one. *used_path is set to the file that was read.
Result<Model> LoadModelOrDefault(const std::string& path, std::string* used_path = nullptr);

// Reads a phone file by extension (.TextGrid, .pho, .json, .marks/.jsonl, else HTK .lab) and
// applies options.phone_map (core's ReadPhoneInput, shared with lipcart-client).
Result<std::vector<LabelSegment>> ReadPhoneFile(const std::string& path,
                                                const PhoneInputOptions& options = {});

}  // namespace lipcart::cli
