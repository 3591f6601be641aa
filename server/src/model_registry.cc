#include "lipcart/server/model_registry.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "lipcart/model_io.h"
#include "lipcart/server/options.h"

namespace lipcart::server {

namespace fs = std::filesystem;

std::string DefaultModelPath() { return lipcart::DefaultModelPath(LIPCART_SOURCE_DIR); }

Result<ModelRegistry> ModelRegistry::Load(const Options& options) {
  std::vector<std::string> paths = options.model_paths;
  if (!options.models_dir.empty()) {
    std::error_code ec;
    if (!fs::is_directory(options.models_dir, ec)) {
      return NotFoundError("models directory " + options.models_dir + " does not exist");
    }
    std::vector<std::string> found;
    for (auto it = fs::recursive_directory_iterator(options.models_dir, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_regular_file(ec) && it->path().extension() == ".lcm") {
        found.push_back(it->path().string());
      }
    }
    if (ec) return IoError("cannot list " + options.models_dir + ": " + ec.message());
    std::sort(found.begin(), found.end());
    if (found.empty()) return NotFoundError("no *.lcm model files under " + options.models_dir);
    paths.insert(paths.end(), found.begin(), found.end());
  }
  if (paths.empty()) paths.push_back(DefaultModelPath());

  ModelRegistry registry;
  for (const auto& path : paths) {
    auto model = ReadModelFile(path);
    if (!model.ok()) return model.status();
    std::string name = model->name;
    auto synth = std::make_shared<const Synthesizer>(
        std::make_shared<const Model>(std::move(model).value()));
    Status added = registry.Add(name, std::move(synth));
    if (!added.ok()) return added.WithContext(path);
  }
  if (!options.default_model.empty()) {
    LIPCART_RETURN_IF_ERROR(registry.SetDefault(options.default_model));
  }
  return registry;
}

Status ModelRegistry::Add(std::string name, std::shared_ptr<const Synthesizer> synthesizer) {
  if (name.empty()) return InvalidArgumentError("a model needs a non-empty name");
  if (!synthesizer) return InvalidArgumentError("model '" + name + "': no synthesizer");
  if (models_.count(name)) {
    return InvalidArgumentError("a model named '" + name + "' is already loaded");
  }
  if (models_.empty()) default_name_ = name;
  models_.emplace(std::move(name), std::move(synthesizer));
  return Status::Ok();
}

Status ModelRegistry::SetDefault(std::string_view name) {
  if (!models_.count(std::string(name))) {
    return Find(name).status();
  }
  default_name_ = std::string(name);
  return Status::Ok();
}

Result<std::shared_ptr<const Synthesizer>> ModelRegistry::Find(std::string_view name) const {
  const std::string_view key = name.empty() ? std::string_view(default_name_) : name;
  auto it = models_.find(key);
  if (it != models_.end()) return it->second;
  std::string loaded;
  for (const auto& [n, s] : models_) loaded += (loaded.empty() ? "" : ", ") + n;
  return NotFoundError("options.model: no model named '" + std::string(key) +
                       "' is loaded (loaded: " + loaded + ")");
}

std::vector<std::string> ModelRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [n, s] : models_) out.push_back(n);
  return out;
}

}  // namespace lipcart::server
