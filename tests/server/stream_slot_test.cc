// The concurrency limit counts calls that have not finished. A call gives its slot back when
// the server finishes it, before the client can see its status, so a client that starts its
// next call as soon as the last one ended is never refused. (Found by the soak tests: the
// slot used to be freed only when gRPC deleted the reactor, after the status was sent, and a
// one-call-at-a-time client was refused RESOURCE_EXHAUSTED on about 14% of its calls at a
// limit of 1.)
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "test_server.h"

namespace lipcart::server {
namespace {

using namespace std::chrono_literals;
using testing::AddPhones;
using testing::AnimateAll;
using testing::HelloWorld;
using testing::SmallSynthesizer;
using testing::StartTestServer;

grpc::StatusCode StreamCall(v1::Animator::Stub* stub, const v1::AnimateStreamRequest& message) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 10s);
  auto stream = stub->AnimateStream(&context);
  stream->Write(message);
  stream->WritesDone();
  v1::FrameChunk chunk;
  while (stream->Read(&chunk)) {
  }
  return stream->Finish().error_code();
}

TEST(Server, AClientWhosePreviousCallHasEndedIsNeverRefusedAtALimitOfOne) {
  Options options;
  options.max_concurrent_streams = 1;
  auto t = StartTestServer(options);
  const Model& model = SmallSynthesizer()->model();
  v1::AnimateRequest request;
  AddPhones(model, HelloWorld(model), request.mutable_phones());
  v1::AnimateStreamRequest message;
  AddPhones(model, HelloWorld(model), message.mutable_phones());
  v1::AnimateRequest bad = request;
  bad.mutable_phones(3)->set_phone("not-a-phone");

  // Back to back, one call at a time: OK calls of both RPCs and calls the server rejects
  // (INVALID_ARGUMENT), each started the moment the previous one's status arrived.
  std::map<std::string, int> refused;
  std::vector<v1::FrameChunk> chunks;
  for (int i = 0; i < 300; ++i) {
    grpc::StatusCode code = grpc::StatusCode::OK;
    grpc::StatusCode expected = grpc::StatusCode::OK;
    switch (i % 3) {
      case 0:
        code = AnimateAll(t.stub.get(), request, &chunks).error_code();
        break;
      case 1:
        code = StreamCall(t.stub.get(), message);
        break;
      default:
        code = AnimateAll(t.stub.get(), bad, &chunks).error_code();
        expected = grpc::StatusCode::INVALID_ARGUMENT;
        break;
    }
    if (code == grpc::StatusCode::RESOURCE_EXHAUSTED) ++refused[std::to_string(i % 3)];
    ASSERT_TRUE(code == expected || code == grpc::StatusCode::RESOURCE_EXHAUSTED)
        << "call " << i << ": code " << code;
  }
  EXPECT_TRUE(refused.empty()) << "refused: Animate " << refused["0"] << ", AnimateStream "
                               << refused["1"] << ", rejected Animate " << refused["2"]
                               << " of 100 each";
  EXPECT_EQ(t.server->active_streams(), 0);
}

TEST(StreamSlot, AReleasedSlotCountsAsFinishingUntilItsReactorIsDeleted) {
  Metrics metrics;
  ServiceContext ctx;
  ctx.metrics = &metrics;
  ctx.max_concurrent_streams = 2;
  ctx.max_finishing_streams = 1;
  auto first = std::make_unique<StreamSlot>(&ctx);
  ASSERT_TRUE(first->acquired());
  first->Release();
  EXPECT_EQ(ctx.active_streams.load(), 0);
  EXPECT_EQ(ctx.finishing_streams.load(), 1);
  {
    // A free concurrency slot, but one finished call is still queued to its client.
    StreamSlot refused(&ctx);
    EXPECT_FALSE(refused.acquired());
    EXPECT_EQ(refused.RefusalStatus().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
    EXPECT_NE(refused.RefusalStatus().error_message().find("limit of 1 finished streams"),
              std::string::npos)
        << refused.RefusalStatus().error_message();
  }
  EXPECT_EQ(ctx.finishing_streams.load(), 1) << "a refused slot is never finishing";
  first.reset();
  EXPECT_EQ(ctx.finishing_streams.load(), 0);
  StreamSlot next(&ctx);
  EXPECT_TRUE(next.acquired());
}

TEST(Server, AFinishingCapNotAboveTheConcurrencyLimitIsRejectedAtStart) {
  for (const int cap : {1, 8}) {
    ModelRegistry registry;
    ASSERT_TRUE(registry.Add("small", SmallSynthesizer()).ok());
    Options options;
    options.listen_address = "127.0.0.1:0";
    options.log_level = "warn";
    options.max_concurrent_streams = 8;
    options.max_finishing_streams = cap;
    auto server = Server::BuildAndStart(options, std::move(registry));
    ASSERT_FALSE(server.ok()) << "cap " << cap;
    EXPECT_EQ(server.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(server.status().message().find("--max-finishing-streams (" + std::to_string(cap) +
                                             ") must be above --max-streams (8)"),
              std::string::npos)
        << server.status().ToString();
  }
}

TEST(StreamSlot, TheConcurrencyLimitIsNamedInItsRefusal) {
  Metrics metrics;
  ServiceContext ctx;
  ctx.metrics = &metrics;
  ctx.max_concurrent_streams = 1;
  StreamSlot held(&ctx);
  ASSERT_TRUE(held.acquired());
  StreamSlot refused(&ctx);
  EXPECT_FALSE(refused.acquired());
  EXPECT_NE(refused.RefusalStatus().error_message().find("limit of 1 concurrent streams"),
            std::string::npos)
      << refused.RefusalStatus().error_message();
  EXPECT_EQ(ctx.finishing_streams.load(), 0);
  EXPECT_EQ(ctx.active_streams.load(), 1);
}

}  // namespace
}  // namespace lipcart::server
