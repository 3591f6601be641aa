// Request limits hold before any large allocation: gRPC refuses a message over
// --max-message-bytes before it is parsed (RESOURCE_EXHAUSTED), and phone count and duration
// are checked phone by phone as AnimateStream messages arrive, so a stream never grows past
// them. The server keeps serving after each refusal.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>

#include "test_server.h"

namespace lipcart::server {
namespace {

using testing::AddPhones;
using testing::AnimateAll;
using ::testing::HasSubstr;
using testing::HelloWorld;
using testing::SmallSynthesizer;
using testing::StartTestServer;

// `phones` as `per_message` phones per AnimateStream message; the final status. The deadline
// is generous for a loaded machine (the TSan job leaves the 272 s stream out: it needs > 60 s).
grpc::Status Stream(v1::Animator::Stub* stub, const std::vector<TimedPhone>& phones,
                    size_t per_message) {
  const Model& model = SmallSynthesizer()->model();
  std::vector<v1::AnimateStreamRequest> messages;
  for (size_t i = 0; i < phones.size(); i += per_message) {
    const auto begin = phones.begin() + static_cast<std::ptrdiff_t>(i);
    const auto end =
        phones.begin() + static_cast<std::ptrdiff_t>(std::min(phones.size(), i + per_message));
    AddPhones(model, std::vector<TimedPhone>(begin, end), messages.emplace_back().mutable_phones());
  }
  return testing::StreamMessages(stub, messages, std::chrono::seconds(60));
}

TEST(Limits, AMessageOverMaxMessageBytesIsRefusedBeforeItIsParsed) {
  Options options;
  options.max_message_bytes = 16 << 10;  // 16 KiB
  options.limits.max_duration_seconds = 100000;
  auto t = StartTestServer(options);
  const Model& model = SmallSynthesizer()->model();
  v1::AnimateRequest big;
  AddPhones(model, HelloWorld(model, 200), big.mutable_phones());  // 2000 phones
  ASSERT_GT(big.ByteSizeLong(), 16u << 10);
  std::vector<v1::FrameChunk> chunks;
  const grpc::Status refused = AnimateAll(t.stub.get(), big, &chunks);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.error_message();
  EXPECT_TRUE(chunks.empty());
  // The same limit holds for one AnimateStream message.
  const grpc::Status stream_refused = Stream(t.stub.get(), HelloWorld(model, 200), 2000);
  EXPECT_EQ(stream_refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
      << stream_refused.error_message();
  // Split into small messages, the same phones are fine: the limit is per message.
  EXPECT_TRUE(Stream(t.stub.get(), HelloWorld(model, 200), 100).ok());
  v1::AnimateRequest small;
  AddPhones(model, HelloWorld(model, 1), small.mutable_phones());
  chunks.clear();
  EXPECT_TRUE(AnimateAll(t.stub.get(), small, &chunks).ok());
}

TEST(Limits, AnimateStreamCountsPhonesAndDurationAcrossMessages) {
  Options options;
  options.limits.max_phones = 25;
  options.limits.max_duration_seconds = 5;  // HelloWorld is 1.36 s per repeat
  auto t = StartTestServer(options);
  const Model& model = SmallSynthesizer()->model();
  // 30 phones in three messages of 10: the 26th (index 25) is refused, in the third message.
  grpc::Status status = Stream(t.stub.get(), HelloWorld(model, 3), 10);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("more than 25 phones"));
  // 4 repeats end at 5.44 s: refused at the first phone ending past 5 s (index 37, 'l', at
  // 4.08 + 0.96 s), whatever the split.
  options.limits.max_phones = 1000;
  auto long_server = StartTestServer(options);
  status = Stream(long_server.stub.get(), HelloWorld(model, 4), 3);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("phones[37] ('l'): end 5.04 s is beyond"));
  // Both servers still serve a call inside the limits.
  EXPECT_TRUE(Stream(t.stub.get(), HelloWorld(model, 2), 10).ok());
  EXPECT_TRUE(Stream(long_server.stub.get(), HelloWorld(model, 3), 3).ok());
}

}  // namespace
}  // namespace lipcart::server
