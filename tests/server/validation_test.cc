// Every bad input gets INVALID_ARGUMENT (NOT_FOUND for an unknown model) with a message that
// names the field and phone index, and the server keeps serving afterwards.
#include "lipcart/server/validation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <thread>

#include "test_server.h"

namespace lipcart::server {
namespace {

using testing::AddPhones;
using testing::AnimateAll;
using ::testing::HasSubstr;
using testing::HelloWorld;
using testing::SmallSynthesizer;
using testing::StartTestServer;
using testing::StreamMessages;

struct BadCase {
  const char* name;
  std::function<void(v1::AnimateRequest*)> spoil;
  grpc::StatusCode code;
  const char* message;
};

TEST(Animate, RejectsEveryBadInputWithTheFieldAndPhoneIndexAndKeepsServing) {
  Options options;
  options.limits.max_phones = 50;
  options.limits.max_duration_seconds = 20;
  auto t = StartTestServer(options);
  const Model& model = SmallSynthesizer()->model();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<BadCase> cases = {
      {"unknown phone", [](auto* r) { r->mutable_phones(3)->set_phone("xx"); },
       grpc::StatusCode::INVALID_ARGUMENT, "phones[3]: unknown phone 'xx'"},
      {"overlap",
       [](auto* r) {
         r->mutable_phones(2)->mutable_ticks()->set_start(r->phones(1).ticks().start());
       },
       grpc::StatusCode::INVALID_ARGUMENT, "phones[2] ('ah'): start"},
      {"gap",
       [](auto* r) {
         r->mutable_phones(4)->mutable_ticks()->set_start(r->phones(4).ticks().start() + 1);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "phones[4] ('ow'): start"},
      {"end before start", [](auto* r) { r->mutable_phones(0)->mutable_ticks()->set_end(0); },
       grpc::StatusCode::INVALID_ARGUMENT, "phones[0] ('sil'): end"},
      {"NaN seconds",
       [nan](auto* r) {
         r->mutable_phones(5)->mutable_seconds()->set_start(nan);
         r->mutable_phones(5)->mutable_seconds()->set_end(1);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "phones[5].seconds.start is NaN"},
      {"infinite seconds",
       [](auto* r) {
         r->mutable_phones(5)->mutable_seconds()->set_start(0.1);
         r->mutable_phones(5)->mutable_seconds()->set_end(HUGE_VAL);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "phones[5].seconds.end is infinite"},
      {"missing span", [](auto* r) { r->mutable_phones(6)->clear_span(); },
       grpc::StatusCode::INVALID_ARGUMENT, "phones[6] ('er'): missing span"},
      {"empty", [](auto* r) { r->clear_phones(); }, grpc::StatusCode::INVALID_ARGUMENT,
       "phones: empty"},
      {"too many phones",
       [&model](auto* r) {
         r->clear_phones();
         AddPhones(model, HelloWorld(model, 6), r->mutable_phones());
       },
       grpc::StatusCode::INVALID_ARGUMENT, "more than the server's limit of 50"},
      {"too long",
       [](auto* r) { r->mutable_phones(9)->mutable_ticks()->set_end(30 * kTicksPerSecond); },
       grpc::StatusCode::INVALID_ARGUMENT, "phones[9] ('sil'): end 30 s is beyond"},
      {"unknown model", [](auto* r) { r->mutable_options()->set_model("nope"); },
       grpc::StatusCode::NOT_FOUND, "no model named 'nope'"},
      {"chunk too big", [](auto* r) { r->mutable_options()->set_frames_per_chunk(1001); },
       grpc::StatusCode::INVALID_ARGUMENT, "options.frames_per_chunk: 1001"},
      {"unknown marker",
       [](auto* r) {
         r->mutable_options()->add_markers("UpperLipCenter");
         r->mutable_options()->add_markers("Nose2");
       },
       grpc::StatusCode::INVALID_ARGUMENT, "options.markers[1] ('Nose2'): unknown marker"},
      {"zero rate", [](auto* r) { r->mutable_options()->mutable_output_rate()->set_num(0); },
       grpc::StatusCode::INVALID_ARGUMENT, "options.output_rate"},
      {"unknown encoding",
       [](auto* r) { r->mutable_options()->set_encoding(static_cast<v1::Encoding>(9)); },
       grpc::StatusCode::INVALID_ARGUMENT, "options.encoding"},
      {"unknown pacing",
       [](auto* r) { r->mutable_options()->set_pacing(static_cast<v1::Pacing>(9)); },
       grpc::StatusCode::INVALID_ARGUMENT, "options.pacing"},
  };
  v1::AnimateRequest good;
  AddPhones(model, HelloWorld(model), good.mutable_phones());
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    v1::AnimateRequest bad = good;
    c.spoil(&bad);
    std::vector<v1::FrameChunk> chunks;
    const grpc::Status status = AnimateAll(t.stub.get(), bad, &chunks);
    EXPECT_EQ(status.error_code(), c.code) << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(c.message));
    EXPECT_TRUE(chunks.empty());
    // The server keeps serving.
    chunks.clear();
    EXPECT_TRUE(AnimateAll(t.stub.get(), good, &chunks).ok());
    EXPECT_FALSE(chunks.empty());
  }
  // Reactors are deleted just after the client sees the status; give them a moment.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (t.server->active_streams() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(t.server->active_streams(), 0);
}

TEST(AnimateStream, NamesTheCallWidePhoneIndexAndRejectsLateOptions) {
  auto t = StartTestServer();
  const Model& model = SmallSynthesizer()->model();
  const auto phones = HelloWorld(model);
  std::vector<v1::AnimateStreamRequest> messages(phones.size());
  for (size_t i = 0; i < phones.size(); ++i) {
    AddPhones(model, {phones[i]}, messages[i].mutable_phones());
  }

  auto unknown = messages;
  unknown[7].mutable_phones(0)->set_phone("qq");
  grpc::Status status = StreamMessages(t.stub.get(), unknown);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("phones[7]: unknown phone 'qq'"));

  auto late_options = messages;
  late_options[2].mutable_options()->set_frames_per_chunk(3);
  status = StreamMessages(t.stub.get(), late_options);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("only the first AnimateStream message"));

  status = StreamMessages(t.stub.get(), {});
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("phones: empty"));

  status = StreamMessages(t.stub.get(), {v1::AnimateStreamRequest{}});
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("phones: empty"));

  auto unknown_model = messages;
  unknown_model[0].mutable_options()->set_model("nope");
  EXPECT_EQ(StreamMessages(t.stub.get(), unknown_model).error_code(), grpc::StatusCode::NOT_FOUND);

  EXPECT_TRUE(StreamMessages(t.stub.get(), messages).ok());
}

TEST(ApiPhoneMessage, RewritesCoreWordingToTheFieldPath) {
  EXPECT_EQ(ApiPhoneMessage("phone 12 ('aa'): end 1 s is not after start 2 s"),
            "phones[12] ('aa'): end 1 s is not after start 2 s");
  EXPECT_EQ(ApiPhoneMessage("phones: empty"), "phones: empty");
  EXPECT_EQ(ApiPhoneMessage("phone x"), "phone x");
}

}  // namespace
}  // namespace lipcart::server
