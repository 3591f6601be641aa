// Cancellation, deadlines, the concurrency limit and graceful shutdown.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "test_server.h"

namespace lipcart::server {
namespace {

using namespace std::chrono_literals;
using testing::AddPhones;
using testing::AnimateAll;
using testing::HelloWorld;
using testing::SmallSynthesizer;
using testing::StartTestServer;

// Polls until the server has no open stream (reactors are deleted asynchronously).
bool DrainsWithin(Server* server, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (server->active_streams() > 0) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

v1::AnimateRequest LongRealtimeRequest(int times) {
  const Model& model = SmallSynthesizer()->model();
  v1::AnimateRequest request;
  request.mutable_options()->set_pacing(v1::PACING_REALTIME);
  request.mutable_options()->set_frames_per_chunk(5);
  AddPhones(model, HelloWorld(model, times), request.mutable_phones());
  return request;
}

TEST(Animate, CancelMidStreamEndsTheCallAndFreesItsSlot) {
  auto t = StartTestServer();
  grpc::ClientContext context;
  auto reader = t.stub->Animate(&context, LongRealtimeRequest(5));  // 6.8 s of frames
  v1::FrameChunk chunk;
  ASSERT_TRUE(reader->Read(&chunk));
  ASSERT_TRUE(reader->Read(&chunk));
  EXPECT_EQ(t.server->active_streams(), 1);
  context.TryCancel();
  while (reader->Read(&chunk)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_TRUE(DrainsWithin(t.server.get(), 2s));
}

TEST(Animate, AnExpiredDeadlineEndsTheCallWithDeadlineExceeded) {
  auto t = StartTestServer();
  {
    // Long enough that a first chunk, due at once, arrives even through a TSan stall of a
    // second; the 6.8 s of REALTIME frames still outlast it.
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + 1500ms);
    auto reader = t.stub->Animate(&context, LongRealtimeRequest(5));
    v1::FrameChunk chunk;
    int chunks = 0;
    while (reader->Read(&chunk)) ++chunks;
    EXPECT_GT(chunks, 0);
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  }
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() - 1s);
    auto reader = t.stub->Animate(&context, LongRealtimeRequest(1));
    v1::FrameChunk chunk;
    while (reader->Read(&chunk)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  }
  EXPECT_TRUE(DrainsWithin(t.server.get(), 2s));
}

TEST(Server, TheConcurrencyLimitGivesResourceExhaustedAtOnce) {
  Options options;
  options.max_concurrent_streams = 2;
  auto t = StartTestServer(options);
  const Model& model = SmallSynthesizer()->model();
  grpc::ClientContext a_context, b_context;
  auto a = t.stub->AnimateStream(&a_context);
  auto b = t.stub->AnimateStream(&b_context);
  v1::AnimateStreamRequest first;
  AddPhones(model, HelloWorld(model), first.mutable_phones());
  ASSERT_TRUE(a->Write(first));
  ASSERT_TRUE(b->Write(first));
  v1::FrameChunk chunk;
  ASSERT_TRUE(a->Read(&chunk));
  ASSERT_TRUE(b->Read(&chunk));
  EXPECT_EQ(t.server->active_streams(), 2);

  std::vector<v1::FrameChunk> chunks;
  v1::AnimateRequest request;
  AddPhones(model, HelloWorld(model), request.mutable_phones());
  const auto before = std::chrono::steady_clock::now();
  const grpc::Status refused = AnimateAll(t.stub.get(), request, &chunks);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_LT(std::chrono::steady_clock::now() - before, 1s);
  EXPECT_TRUE(chunks.empty());

  a_context.TryCancel();
  while (a->Read(&chunk)) {
  }
  a->Finish();
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (t.server->active_streams() > 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_TRUE(AnimateAll(t.stub.get(), request, &chunks).ok());
  b->WritesDone();
  while (b->Read(&chunk)) {
  }
  EXPECT_TRUE(b->Finish().ok());
}

TEST(Server, GracefulShutdownDrainsAnOpenStream) {
  auto t = StartTestServer();
  const Model& model = SmallSynthesizer()->model();
  const auto phones = HelloWorld(model, 2);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 10s);
  auto stream = t.stub->AnimateStream(&context);
  v1::AnimateStreamRequest message;
  AddPhones(model, std::vector<TimedPhone>(phones.begin(), phones.begin() + 8),
            message.mutable_phones());
  ASSERT_TRUE(stream->Write(message));
  v1::FrameChunk chunk;
  ASSERT_TRUE(stream->Read(&chunk));
  std::vector<float> values(chunk.values().begin(), chunk.values().end());

  std::thread shutdown([&] { t.server->Shutdown(5000ms); });
  std::this_thread::sleep_for(100ms);  // shutdown has begun; the open stream goes on
  message.Clear();
  AddPhones(model, std::vector<TimedPhone>(phones.begin() + 8, phones.end()),
            message.mutable_phones());
  ASSERT_TRUE(stream->Write(message));
  ASSERT_TRUE(stream->WritesDone());
  while (stream->Read(&chunk)) {
    values.insert(values.end(), chunk.values().begin(), chunk.values().end());
  }
  const grpc::Status status = stream->Finish();
  shutdown.join();
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(chunk.last());
  const auto offline = SynthesizeFrames(SmallSynthesizer(), phones);
  ASSERT_EQ(values.size(), offline->size());
  EXPECT_EQ(std::memcmp(values.data(), offline->data(), values.size() * sizeof(float)), 0);
}

TEST(Server, ShutdownCancelsStreamsThatOutliveTheGracePeriod) {
  auto t = StartTestServer();
  grpc::ClientContext context;
  auto reader = t.stub->Animate(&context, LongRealtimeRequest(5));  // 6.8 s of frames
  v1::FrameChunk chunk;
  ASSERT_TRUE(reader->Read(&chunk));
  const auto before = std::chrono::steady_clock::now();
  t.server->Shutdown(200ms);
  EXPECT_LT(std::chrono::steady_clock::now() - before, 3s);
  while (reader->Read(&chunk)) {
  }
  EXPECT_FALSE(reader->Finish().ok());
  EXPECT_TRUE(DrainsWithin(t.server.get(), 2s));
}

}  // namespace
}  // namespace lipcart::server
