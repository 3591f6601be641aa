// The model file: one self-describing little-endian binary file. Layout and versioning
// are specified in docs/model-format.md.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "lipcart/model.h"
#include "lipcart/status.h"

namespace lipcart {

inline constexpr char kModelMagic[8] = {'L', 'I', 'P', 'C', 'A', 'R', 'T', '\x1a'};
inline constexpr uint32_t kModelFormatVersion = 1;

// Serialises a model. The bytes are deterministic for the same model.
std::string SerializeModel(const Model& model);
Status WriteModelFile(const Model& model, const std::filesystem::path& path);

// Parses and validates (Model::Validate) a model. Truncated, corrupt (checksum mismatch),
// wrong-magic, unsupported-version and internally inconsistent files are rejected with a
// DataLoss or InvalidArgument error that says which section and field was wrong.
// `source` names the file in messages.
Result<Model> ParseModel(std::string_view bytes, std::string_view source);
Result<Model> ReadModelFile(const std::filesystem::path& path);

// Where the bundled default model is: $LIPCART_MODEL if set; else the first existing of
// <prefix>/share/lipcart/models/default/model.lcm next to the running executable,
// models/default/model.lcm in any parent directory of the executable, and the same under
// `source_dir` (the source tree a build came from). If none exists, the last candidate.
std::string DefaultModelPath(const std::string& source_dir);

}  // namespace lipcart
