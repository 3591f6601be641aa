// Loading models at startup: files, a directory, one default, unknown names.
#include "lipcart/server/model_registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "lipcart/model_io.h"
#include "lipcart/server/options.h"
#include "test_server.h"

namespace lipcart::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path WriteModels(const std::vector<std::string>& names) {
  const fs::path dir = fs::temp_directory_path() /
                       ("lipcart_registry_test_" +
                        std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  for (size_t i = 0; i < names.size(); ++i) {
    Model model = testing::SmallSynthesizer()->model();
    model.name = names[i];
    const fs::path path = (i % 2 ? dir / "sub" : dir) / (names[i] + ".lcm");
    EXPECT_TRUE(WriteModelFile(model, path).ok());
  }
  return dir;
}

TEST(ModelRegistry, LoadsEveryModelUnderADirectoryByName) {
  const fs::path dir = WriteModels({"alpha", "beta"});
  Options options;
  options.models_dir = dir.string();
  options.default_model = "beta";
  auto registry = ModelRegistry::Load(options);
  ASSERT_TRUE(registry.ok()) << registry.status().ToString();
  EXPECT_EQ(registry->names(), (std::vector<std::string>{"alpha", "beta"}));
  EXPECT_EQ(registry->default_name(), "beta");
  EXPECT_TRUE(registry->Find("alpha").ok());
  EXPECT_EQ((*registry->Find(""))->model().name, "beta");
  auto missing = registry->Find("gamma");
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(missing.status().message(), HasSubstr("loaded: alpha, beta"));
  fs::remove_all(dir);
}

TEST(ModelRegistry, RejectsDuplicateNamesAndAnUnknownDefault) {
  const fs::path dir = WriteModels({"alpha"});
  Options options;
  options.model_paths = {(dir / "alpha.lcm").string(), (dir / "alpha.lcm").string()};
  auto duplicate = ModelRegistry::Load(options);
  EXPECT_FALSE(duplicate.ok());
  EXPECT_THAT(duplicate.status().message(), HasSubstr("already loaded"));

  options.model_paths = {(dir / "alpha.lcm").string()};
  options.default_model = "zeta";
  EXPECT_EQ(ModelRegistry::Load(options).status().code(), StatusCode::kNotFound);

  options.model_paths = {(dir / "missing.lcm").string()};
  options.default_model.clear();
  EXPECT_FALSE(ModelRegistry::Load(options).ok());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lipcart::server
