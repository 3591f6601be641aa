// `lipcart say --server`: the real server, in-process on 127.0.0.1:0 with the bundled default
// model, serves the same frames the offline path computes.
#include <gtest/gtest.h>

#include "lipcart/labels.h"
#include "lipcart/server/server.h"
#include "lipcart/trc.h"
#include "say_test_util.h"

namespace lipcart::tts::testing {
namespace {

TEST(SayServer, ServedFramesEqualTheOfflineFrames) {
  server::Options options;
  options.listen_address = "127.0.0.1:0";
  options.model_paths = {std::string(LIPCART_SOURCE_DIR) + "/models/default/model.lcm"};
  options.log_level = "warn";
  auto server = server::Server::BuildAndStart(options);
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  const std::string address = "127.0.0.1:" + std::to_string((*server)->port());

  const auto offline_dir = FreshDir("server-offline"), served_dir = FreshDir("server-served");
  const auto offline =
      RunLipcart({"say", "Smooth planks.", "--out", offline_dir.string(), "--no-video"});
  ASSERT_EQ(offline.exit_code, 0) << offline.stderr_text;
  const auto served = RunLipcart(
      {"say", "Smooth planks.", "--out", served_dir.string(), "--no-video", "--server", address});
  ASSERT_EQ(served.exit_code, 0) << served.stderr_text;
  EXPECT_NE(served.stdout_text.find("from " + address), std::string::npos) << served.stdout_text;

  auto a = ReadTrcFile(offline_dir / "say.trc");
  auto b = ReadTrcFile(served_dir / "say.trc");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->num_frames(), b->num_frames());
  EXPECT_GT(a->num_frames(), 30);
  EXPECT_EQ(a->marker_names, b->marker_names);
  // Same floats through both paths: the text files are identical byte for byte.
  EXPECT_EQ(*ReadTextFile(offline_dir / "say.trc"), *ReadTextFile(served_dir / "say.trc"));
  EXPECT_EQ(*ReadTextFile(offline_dir / "say.csv"), *ReadTextFile(served_dir / "say.csv"));
  EXPECT_EQ(*ReadTextFile(offline_dir / "say.lab"), *ReadTextFile(served_dir / "say.lab"));
  (*server)->Shutdown(std::chrono::milliseconds(100));
}

TEST(SayServer, ReportsAServerThatIsNotThere) {
  const auto out =
      RunLipcart({"say", "hello", "--out", FreshDir("server-none").string(), "--no-video",
                  "--server", "127.0.0.1:1", "--connect-timeout", "0.5"});
  EXPECT_NE(out.exit_code, 0);
  EXPECT_NE(out.stderr_text.find("server 127.0.0.1:1"), std::string::npos) << out.stderr_text;
  EXPECT_NE(out.stderr_text.find("UNAVAILABLE"), std::string::npos) << out.stderr_text;
}

}  // namespace
}  // namespace lipcart::tts::testing
