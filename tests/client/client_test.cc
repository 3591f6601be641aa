// Client against the baseline: Animate, chunk callbacks, info, health and connect errors.
#include <gtest/gtest.h>

#include "test_server.h"

namespace lipcart::client {
namespace {

TEST_F(BaselineTest, AnimateReturnsEveryFrameWithTheBaselineValues) {
  auto frames = client_->Animate(HelloPhones());
  ASSERT_TRUE(frames.ok()) << frames.status().ToString();
  EXPECT_EQ(frames->num_frames(), 60);
  EXPECT_EQ(frames->values_per_frame, 174);
  EXPECT_EQ(frames->marker_names.size(), 58u);
  EXPECT_EQ(frames->rate, (FrameRate{60000, 1001}));
  for (float v : frames->values) ASSERT_EQ(v, 1.0f);
}

TEST_F(BaselineTest, AnimateHonoursMarkersAndRate) {
  AnimateOptions options;
  options.markers = {"m1", "m2"};
  options.output_rate = FrameRate{100, 1};
  auto frames = client_->Animate(HelloPhones(), options);
  ASSERT_TRUE(frames.ok()) << frames.status().ToString();
  EXPECT_EQ(frames->num_frames(), 101);
  EXPECT_EQ(frames->values_per_frame, 6);
  EXPECT_EQ(frames->marker_names, options.markers);
}

TEST_F(BaselineTest, ChunkCallbackSeesChunksInOrderWithTheirFirstFrame) {
  AnimateOptions options;
  options.frames_per_chunk = 7;
  std::vector<int64_t> firsts;
  bool saw_last = false;
  int64_t total = 0;
  const Status st = client_->Animate(HelloPhones(), options, [&](const Chunk& c) {
    EXPECT_FALSE(saw_last) << "a chunk after the last one";
    firsts.push_back(c.first_frame);
    EXPECT_EQ(c.values.size(), static_cast<size_t>(c.frame_count) * 174);
    saw_last = c.last;
    total = c.total_frames;
    return Status();
  });
  ASSERT_TRUE(st.ok()) << st.ToString();
  ASSERT_EQ(firsts.size(), 9u);  // ceil(60 / 7)
  for (size_t i = 0; i < firsts.size(); ++i) EXPECT_EQ(firsts[i], static_cast<int64_t>(7 * i));
  EXPECT_TRUE(saw_last);
  EXPECT_EQ(total, 60);
}

TEST_F(BaselineTest, ACallbackErrorCancelsTheCallAndIsReturned) {
  AnimateOptions options;
  options.frames_per_chunk = 1;
  int calls = 0;
  const Status st = client_->Animate(HelloPhones(), options, [&](const Chunk&) {
    return ++calls == 3 ? Status(Code::kAborted, "enough") : Status();
  });
  EXPECT_EQ(st.code(), Code::kAborted);
  EXPECT_EQ(calls, 3);
}

TEST_F(BaselineTest, Int16ChunksDecodeToTheFloatValues) {
  AnimateOptions options;
  options.encoding = Encoding::kInt16;
  auto frames = client_->Animate(HelloPhones(), options);
  ASSERT_TRUE(frames.ok()) << frames.status().ToString();
  EXPECT_EQ(frames->num_frames(), 60);
  for (float v : frames->values) ASSERT_EQ(v, 1.0f);
}

TEST_F(BaselineTest, ServerErrorsComeBackAsStatusValuesWithTheCodeName) {
  auto frames = client_->Animate({});
  ASSERT_FALSE(frames.ok());
  EXPECT_EQ(frames.status().code(), Code::kInvalidArgument);
  EXPECT_EQ(frames.status().ToString().rfind("INVALID_ARGUMENT: ", 0), 0u);
  AnimateOptions options;
  options.model = "nope";
  EXPECT_EQ(client_->Animate(HelloPhones(), options).status().code(), Code::kNotFound);
}

TEST_F(BaselineTest, InfoDescribesTheModel) {
  auto info = client_->Info();
  ASSERT_TRUE(info.ok()) << info.status().ToString();
  EXPECT_EQ(info->name, "baseline");
  EXPECT_EQ(info->values_per_frame, 174);
  EXPECT_TRUE(info->is_default);
}

TEST_F(BaselineTest, HealthReportsServing) {
  auto health = client_->Health();
  ASSERT_TRUE(health.ok()) << health.status().ToString();
  EXPECT_EQ(*health, "SERVING");
}

TEST_F(BaselineTest, ARealtimeCallIsPacedToTheWallClock) {
  AnimateOptions options;
  options.pacing = Pacing::kRealtime;
  options.frames_per_chunk = 10;
  const std::vector<TimedPhone> phones = {{"sil", 0, 2'000'000}};  // 0.2 s, 12 frames
  const auto start = std::chrono::steady_clock::now();
  auto frames = client_->Animate(phones, options);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  ASSERT_TRUE(frames.ok()) << frames.status().ToString();
  EXPECT_EQ(frames->num_frames(), 12);
  EXPECT_GE(elapsed, std::chrono::milliseconds(150));  // chunk 2 starts at frame 10, 0.1668 s
}

TEST(ClientConnect, AClosedPortGivesUnavailableNotACrash) {
  // Bind and release a port so that nothing listens on it.
  std::string error;
  auto server = BaselineServer::Start({}, &error);
  ASSERT_NE(server, nullptr) << error;
  const std::string address = server->address();
  server.reset();
  ClientOptions options;
  options.default_deadline = std::chrono::milliseconds(10000);  // never reached: refused at once
  auto client = Client::Connect(address, options);
  ASSERT_TRUE(client.ok());
  // Markers and rate given, so Animate makes no GetModelInfo call first.
  AnimateOptions animate;
  animate.markers = {"a"};
  animate.output_rate = FrameRate{};
  auto frames = client->Animate(HelloPhones(), animate);
  ASSERT_FALSE(frames.ok());
  EXPECT_EQ(frames.status().code(), Code::kUnavailable) << frames.status().ToString();
  EXPECT_EQ(client->Info().status().code(), Code::kUnavailable);
  EXPECT_EQ(client->Health().status().code(), Code::kUnavailable);
}

TEST(ClientConnect, AConnectTimeoutReportsUnavailable) {
  ClientOptions options;
  options.connect_timeout = std::chrono::milliseconds(200);
  auto client = Client::Connect("127.0.0.1:1", options);
  ASSERT_FALSE(client.ok());
  EXPECT_EQ(client.status().code(), Code::kUnavailable);
}

TEST(ClientConnect, AnEmptyAddressIsInvalid) {
  EXPECT_EQ(Client::Connect("").status().code(), Code::kInvalidArgument);
}

}  // namespace
}  // namespace lipcart::client
