#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "commands.h"
#include "lipcart/labels.h"
#include "lipcart/model_io.h"

namespace lipcart::cli {

int Fail(const Status& status) {
  std::fprintf(stderr, "lipcart: %s\n", status.ToString().c_str());
  return status.code() == StatusCode::kInvalidArgument || status.code() == StatusCode::kNotFound
             ? 2
             : 1;
}

std::string DefaultModelPath() { return lipcart::DefaultModelPath(LIPCART_SOURCE_DIR); }

Result<Model> LoadModelOrDefault(const std::string& path, std::string* used_path) {
  const std::string file = path.empty() ? DefaultModelPath() : path;
  if (used_path) *used_path = file;
  std::error_code ec;
  if (path.empty() && !std::filesystem::is_regular_file(file, ec)) {
    return NotFoundError("no --model given and the default model " + file +
                         " does not exist (make it with tools/make-default-model.sh, set "
                         "LIPCART_MODEL, or pass --model)");
  }
  return ReadModelFile(file);
}

Result<std::vector<LabelSegment>> ReadPhoneFile(const std::string& path,
                                                const PhoneInputOptions& options) {
  return ReadPhoneInput(path, options);
}

}  // namespace lipcart::cli
