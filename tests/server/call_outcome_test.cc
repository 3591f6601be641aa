// lipcart_calls_finished_total counts the status the client got. The streaming reactors count
// a call in OnDone, where gRPC has settled whether the status they passed to Finish reached
// the client (IsCancelled()); a call that ended under them (deadline, client cancel) counts
// as DEADLINE_EXCEEDED or CANCELLED whatever they finished it with. First the rule itself
// (CountedCode on hand-made CallEnds), then real calls against an in-process server.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <string>
#include <thread>

#include "http_get.h"
#include "lipcart/server/call_context.h"
#include "test_server.h"

namespace lipcart::server {
namespace {

using namespace std::chrono_literals;
using testing::AddPhones;
using testing::AnimateAll;
using testing::HelloWorld;
using testing::HttpGet;
using testing::PrometheusSample;
using testing::SmallSynthesizer;
using testing::StartTestServer;
using Code = grpc::StatusCode;

// ---- The rule -----------------------------------------------------------------------------

CallEnd Ended(Code finished, bool cancelled, std::chrono::milliseconds timeout,
              std::chrono::milliseconds before_deadline) {
  CallEnd end;
  end.finished = finished;
  end.cancelled = cancelled;
  end.accepted = std::chrono::system_clock::time_point{} + 1000s;
  end.deadline = end.accepted + timeout;
  end.now = end.deadline - before_deadline;
  return end;
}

TEST(ServerCallOutcome, AStatusThatReachedTheClientIsCountedAsItWas) {
  for (Code code : {Code::OK, Code::INVALID_ARGUMENT, Code::CANCELLED, Code::RESOURCE_EXHAUSTED,
                    Code::DEADLINE_EXCEEDED}) {
    EXPECT_EQ(CountedCode(Ended(code, false, 10s, 5s)), code);
    EXPECT_EQ(CountedCode(Ended(code, false, 10s, -1s)), code);  // finished after the deadline
  }
}

TEST(ServerCallOutcome, ACancelledCallIsDeadlineExceededOnlyFromJustBeforeItsDeadline) {
  // What the reactor passed to Finish never reached the client, so it does not matter.
  for (Code finished : {Code::OK, Code::INVALID_ARGUMENT, Code::CANCELLED}) {
    EXPECT_EQ(CountedCode(Ended(finished, true, 10s, -1ms)), Code::DEADLINE_EXCEEDED);
    EXPECT_EQ(CountedCode(Ended(finished, true, 10s, 0ms)), Code::DEADLINE_EXCEEDED);
    EXPECT_EQ(CountedCode(Ended(finished, true, 10s, 5s)), Code::CANCELLED);
  }
  // The window: kDeadlineSlack plus 1% of the timeout (the grpc-timeout header's rounding).
  const auto slack_1s = kDeadlineSlack + 10ms;
  EXPECT_EQ(CountedCode(Ended(Code::OK, true, 1s, slack_1s - 1ms)), Code::DEADLINE_EXCEEDED);
  EXPECT_EQ(CountedCode(Ended(Code::OK, true, 1s, slack_1s + 1ms)), Code::CANCELLED);
  const auto slack_50s = kDeadlineSlack + 500ms;
  EXPECT_EQ(CountedCode(Ended(Code::OK, true, 50s, slack_50s - 1ms)), Code::DEADLINE_EXCEEDED);
  EXPECT_EQ(CountedCode(Ended(Code::OK, true, 50s, slack_50s + 1ms)), Code::CANCELLED);
}

TEST(ServerCallOutcome, ACancelledCallWithNoDeadlineIsCancelled) {
  CallEnd forever;
  forever.finished = Code::OK;
  forever.cancelled = true;
  forever.accepted = std::chrono::system_clock::now();
  forever.deadline = std::chrono::system_clock::time_point::max();  // what gRPC gives then
  forever.now = forever.accepted + 1h;
  EXPECT_EQ(CountedCode(forever), Code::CANCELLED);
}

// ---- Real calls -----------------------------------------------------------------------------

const char* const kCodeNames[] = {
    "OK",        "CANCELLED",      "UNKNOWN",           "INVALID_ARGUMENT",   "DEADLINE_EXCEEDED",
    "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
    "ABORTED",   "OUT_OF_RANGE",   "UNIMPLEMENTED",     "INTERNAL",           "UNAVAILABLE",
    "DATA_LOSS", "UNAUTHENTICATED"};

// lipcart_calls_finished_total by code, once every reactor has been deleted (OnDone, which
// counts the call, runs after the client has its status). Bounded: 5 s.
std::map<std::string, double> SettledCounts(const testing::TestServer& t) {
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (StreamSlot::Alive() > 0 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(StreamSlot::Alive(), 0) << "reactors not deleted 5 s after their calls ended";
  const std::string page = HttpGet(t.server->metrics_port(), "/metrics");
  EXPECT_FALSE(page.empty());
  std::map<std::string, double> counts;
  for (const char* code : kCodeNames) {
    counts[code] =
        PrometheusSample(page, std::string("lipcart_calls_finished_total{code=\"") + code + "\"}");
  }
  return counts;
}

// The codes whose counts moved, and by how much.
std::map<std::string, double> Moved(const std::map<std::string, double>& before,
                                    const std::map<std::string, double>& after) {
  std::map<std::string, double> moved;
  for (const auto& [code, n] : after) {
    if (n != before.at(code)) moved[code] = n - before.at(code);
  }
  return moved;
}

testing::TestServer StartWithMetrics(int max_streams = 4096) {
  Options options;
  options.metrics_address = "127.0.0.1:0";
  options.max_concurrent_streams = max_streams;
  return StartTestServer(options);
}

// REALTIME, 4 frames a chunk, 27 s of frames: no call here runs to its end.
v1::AnimateRequest LongRealtime() {
  const Model& model = SmallSynthesizer()->model();
  v1::AnimateRequest request;
  request.mutable_options()->set_pacing(v1::PACING_REALTIME);
  request.mutable_options()->set_frames_per_chunk(4);
  AddPhones(model, HelloWorld(model, 20), request.mutable_phones());
  return request;
}

v1::AnimateStreamRequest LongRealtimeMessage() {
  const v1::AnimateRequest request = LongRealtime();
  v1::AnimateStreamRequest message;
  *message.mutable_options() = request.options();
  *message.mutable_phones() = request.phones();
  return message;
}

using Counts = std::map<std::string, double>;

TEST(ServerMetrics, AnAnimateCallEndedByItsDeadlineIsCountedDeadlineExceeded) {
  auto t = StartWithMetrics();
  ASSERT_NE(t.server, nullptr);
  const Counts before = SettledCounts(t);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 300ms);
  auto reader = t.stub->Animate(&context, LongRealtime());
  v1::FrameChunk chunk;
  int chunks = 0;
  while (reader->Read(&chunk)) ++chunks;
  EXPECT_GT(chunks, 0) << "the call ended before the server's reactor ran";
  EXPECT_EQ(reader->Finish().error_code(), Code::DEADLINE_EXCEEDED);
  EXPECT_EQ(Moved(before, SettledCounts(t)), (Counts{{"DEADLINE_EXCEEDED", 1}}));
}

TEST(ServerMetrics, AnAnimateStreamCallEndedByItsDeadlineIsCountedDeadlineExceeded) {
  auto t = StartWithMetrics();
  ASSERT_NE(t.server, nullptr);
  const Counts before = SettledCounts(t);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 300ms);
  auto stream = t.stub->AnimateStream(&context);
  ASSERT_TRUE(stream->Write(LongRealtimeMessage()));  // and never half-closed
  v1::FrameChunk chunk;
  int chunks = 0;
  while (stream->Read(&chunk)) ++chunks;
  EXPECT_GT(chunks, 0);
  EXPECT_EQ(stream->Finish().error_code(), Code::DEADLINE_EXCEEDED);
  EXPECT_EQ(Moved(before, SettledCounts(t)), (Counts{{"DEADLINE_EXCEEDED", 1}}));
}

TEST(ServerMetrics, CallsTheirClientsCancelAreCountedCancelled) {
  auto t = StartWithMetrics();
  ASSERT_NE(t.server, nullptr);
  const Counts before = SettledCounts(t);
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + 10s);
    auto reader = t.stub->Animate(&context, LongRealtime());
    v1::FrameChunk chunk;
    ASSERT_TRUE(reader->Read(&chunk));  // the reactor is running, waiting on its alarm
    context.TryCancel();
    while (reader->Read(&chunk)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), Code::CANCELLED);
  }
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + 10s);
    auto stream = t.stub->AnimateStream(&context);
    ASSERT_TRUE(stream->Write(LongRealtimeMessage()));
    v1::FrameChunk chunk;
    ASSERT_TRUE(stream->Read(&chunk));
    context.TryCancel();
    while (stream->Read(&chunk)) {
    }
    EXPECT_EQ(stream->Finish().error_code(), Code::CANCELLED);
  }
  EXPECT_EQ(Moved(before, SettledCounts(t)), (Counts{{"CANCELLED", 2}}));
}

TEST(ServerMetrics, AStreamThatHalfClosesWithNoMessageIsStillCountedInvalidArgument) {
  auto t = StartWithMetrics();
  ASSERT_NE(t.server, nullptr);
  const Counts before = SettledCounts(t);
  const grpc::Status status = testing::StreamMessages(t.stub.get(), {});
  EXPECT_EQ(status.error_code(), Code::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("phones: empty"), std::string::npos)
      << status.error_message();
  EXPECT_EQ(Moved(before, SettledCounts(t)), (Counts{{"INVALID_ARGUMENT", 1}}));
}

TEST(ServerMetrics, RefusalsAtTheStreamLimitAreCountedOnceEach) {
  auto t = StartWithMetrics(/*max_streams=*/1);
  ASSERT_NE(t.server, nullptr);
  const Counts before = SettledCounts(t);
  // One open stream takes the only slot.
  grpc::ClientContext holder_context;
  holder_context.set_deadline(std::chrono::system_clock::now() + 10s);
  auto holder = t.stub->AnimateStream(&holder_context);
  ASSERT_TRUE(holder->Write(LongRealtimeMessage()));
  v1::FrameChunk chunk;
  ASSERT_TRUE(holder->Read(&chunk));

  const Model& model = SmallSynthesizer()->model();
  v1::AnimateRequest request;
  AddPhones(model, HelloWorld(model), request.mutable_phones());
  std::vector<v1::FrameChunk> chunks;
  EXPECT_EQ(AnimateAll(t.stub.get(), request, &chunks).error_code(), Code::RESOURCE_EXHAUSTED);
  v1::AnimateStreamRequest message;
  AddPhones(model, HelloWorld(model), message.mutable_phones());
  EXPECT_EQ(testing::StreamMessages(t.stub.get(), {message}).error_code(),
            Code::RESOURCE_EXHAUSTED);
  EXPECT_EQ(testing::StreamMessages(t.stub.get(), {}).error_code(), Code::RESOURCE_EXHAUSTED);

  holder_context.TryCancel();
  while (holder->Read(&chunk)) {
  }
  EXPECT_EQ(holder->Finish().error_code(), Code::CANCELLED);
  EXPECT_EQ(Moved(before, SettledCounts(t)), (Counts{{"RESOURCE_EXHAUSTED", 3}, {"CANCELLED", 1}}));
}

}  // namespace
}  // namespace lipcart::server
