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

std::string DefaultModelPath() {
  if (const char* env = std::getenv("LIPCART_MODEL"); env && *env) return env;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates;
  if (!ec) {
    // Installed: <prefix>/bin/lipcart -> <prefix>/share/lipcart/models/default.
    candidates.push_back(exe.parent_path().parent_path() /
                         "share/lipcart/models/default/model.lcm");
    // Built in <src>/build/tools/lipcart/lipcart -> <src>/models/default.
    for (fs::path p = exe.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path()) {
      candidates.push_back(p / "models/default/model.lcm");
    }
  }
  candidates.push_back(fs::path(LIPCART_SOURCE_DIR) / "models/default/model.lcm");
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c, ec)) return c.string();
  }
  return (fs::path(LIPCART_SOURCE_DIR) / "models/default/model.lcm").string();
}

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

Result<std::vector<LabelSegment>> ReadPhoneFile(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".TextGrid" || ext == ".textgrid") return ReadTextGridFile(path);
  return ReadHtkLabelFile(path);
}

}  // namespace lipcart::cli
