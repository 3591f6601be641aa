// AnimateSession against the baseline's AnimateStream.
#include <gtest/gtest.h>

#include <thread>

#include "test_server.h"

namespace lipcart::client {
namespace {

TEST_F(BaselineTest, ASessionWithPhonesPushedOneByOneGivesAnimatesFrames) {
  auto expected = client_->Animate(HelloPhones());
  ASSERT_TRUE(expected.ok()) << expected.status().ToString();

  AnimateOptions options;
  options.frames_per_chunk = 4;
  auto session = client_->StartSession(options);
  ASSERT_TRUE(session.ok()) << session.status().ToString();
  std::vector<float> values;
  int64_t next = 0;
  bool last = false;
  Status received;
  std::thread receiver([&] {
    received = session->ReceiveAll([&](const Chunk& c) {
      EXPECT_EQ(c.first_frame, next);
      next += c.frame_count;
      last = c.last;
      values.insert(values.end(), c.values.begin(), c.values.end());
      return Status();
    });
  });
  for (const auto& p : HelloPhones()) ASSERT_TRUE(session->Push({p}).ok());
  ASSERT_TRUE(session->Finish().ok());
  receiver.join();
  ASSERT_TRUE(received.ok()) << received.ToString();
  EXPECT_TRUE(last);
  EXPECT_EQ(next, 60);
  EXPECT_EQ(values, expected->values);
}

TEST_F(BaselineTest, ASessionDeliversFramesBeforeTheInputEnds) {
  auto session = client_->StartSession();
  ASSERT_TRUE(session.ok());
  ASSERT_TRUE(session->Push({{"sil", 0, 5'000'000}}).ok());  // frames 0..29 are before 0.5 s
  Chunk chunk;
  auto more = session->Next(&chunk);
  ASSERT_TRUE(more.ok()) << more.status().ToString();
  ASSERT_TRUE(*more);
  EXPECT_EQ(chunk.first_frame, 0);
  EXPECT_FALSE(chunk.last);
  ASSERT_TRUE(session->Finish().ok());
  int64_t frames = chunk.frame_count;
  while (true) {
    more = session->Next(&chunk);
    ASSERT_TRUE(more.ok()) << more.status().ToString();
    if (!*more) break;
    frames += chunk.frame_count;
  }
  EXPECT_EQ(frames, 30);  // floor(0.5 * 59.94) + 1
}

TEST_F(BaselineTest, ASessionWithNoPhonesFailsWithInvalidArgument) {
  auto session = client_->StartSession();
  ASSERT_TRUE(session.ok());
  ASSERT_TRUE(session->Finish().ok());
  Chunk chunk;
  auto more = session->Next(&chunk);
  ASSERT_FALSE(more.ok());
  EXPECT_EQ(more.status().code(), Code::kInvalidArgument);
}

TEST_F(BaselineTest, DestroyingAnOpenSessionCancelsIt) {
  auto session = client_->StartSession();
  ASSERT_TRUE(session.ok());
  ASSERT_TRUE(session->Push({{"sil", 0, 5'000'000}}).ok());
  // Going out of scope without Finish must neither hang nor crash.
}

}  // namespace
}  // namespace lipcart::client
