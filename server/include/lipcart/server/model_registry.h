// The models a server has loaded, by name. Filled once at startup, then read-only: any
// number of RPC threads may call Find concurrently.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/status.h"
#include "lipcart/synthesizer.h"

namespace lipcart::server {

struct Options;

class ModelRegistry {
 public:
  // Loads Options::model_paths and every *.lcm under Options::models_dir (or the default
  // model file when both are empty). Fails on an unreadable or duplicate-named model, or an
  // unknown default_model.
  static Result<ModelRegistry> Load(const Options& options);

  // Registers an already built synthesizer (tests; embedding). The first one added becomes
  // the default. Fails if the name is taken or empty.
  Status Add(std::string name, std::shared_ptr<const Synthesizer> synthesizer);
  Status SetDefault(std::string_view name);

  // The named model, or the default one for an empty name. NOT_FOUND lists what is loaded.
  Result<std::shared_ptr<const Synthesizer>> Find(std::string_view name) const;

  const std::string& default_name() const { return default_name_; }
  std::vector<std::string> names() const;
  bool empty() const { return models_.empty(); }

 private:
  std::map<std::string, std::shared_ptr<const Synthesizer>, std::less<>> models_;
  std::string default_name_;
};

}  // namespace lipcart::server
