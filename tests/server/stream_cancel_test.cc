// An AnimateStream call that ends under the server (deadline, client cancel) before its first
// message is not a half-close: gRPC fails the server's pending read in both cases, sometimes
// before OnCancel. Taking the failed read for a half-close counted such calls as
// INVALID_ARGUMENT ("phones: empty"); tests/soak/faults.sh's deadline storm found 23,003 of
// them in 5 s. Only streams that really half-close with no message may count so. The client's
// reset can also reach the server before gRPC marks the call cancelled and before the
// server's copy of the deadline (the client's plus the network's latency) has passed, so the
// failed read still looks like a half-close (0.3% of a 20 ms AnimateStream storm): the
// reactors therefore count a call in OnDone, where IsCancelled() says whether the client
// ever got the status the server sent.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "http_get.h"
#include "lipcart/server/call_context.h"
#include "test_server.h"

namespace lipcart::server {
namespace {

using namespace std::chrono_literals;
using testing::HttpGet;
using testing::PrometheusSample;
using testing::StartTestServer;

const char* const kCodes[] = {
    "OK",        "CANCELLED",      "UNKNOWN",           "INVALID_ARGUMENT",   "DEADLINE_EXCEEDED",
    "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
    "ABORTED",   "OUT_OF_RANGE",   "UNIMPLEMENTED",     "INTERNAL",           "UNAVAILABLE",
    "DATA_LOSS", "UNAUTHENTICATED"};

double Code(const std::string& page, const char* code) {
  return PrometheusSample(page, std::string("lipcart_calls_finished_total{code=\"") + code + "\"}");
}

// /metrics once every reactor has been deleted: calls are counted in OnDone, which gRPC runs
// after the client has its status, so a scrape right after the calls can miss the last ones.
// Bounded: 5 s, then whatever the page says.
std::string SettledMetrics(const testing::TestServer& t) {
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (StreamSlot::Alive() > 0 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(StreamSlot::Alive(), 0) << "reactors not deleted 5 s after their calls ended";
  return HttpGet(t.server->metrics_port(), "/metrics");
}

TEST(ServerMetrics, StreamsEndedByTheirDeadlineBeforeAnyMessageAreNotCountedAsInvalid) {
  Options options;
  options.metrics_address = "127.0.0.1:0";
  auto t = StartTestServer(options);
  ASSERT_NE(t.server, nullptr);
  const std::string before = HttpGet(t.server->metrics_port(), "/metrics");
  ASSERT_FALSE(std::isnan(Code(before, "INVALID_ARGUMENT"))) << before;

  // A storm: 8 threads, each opening streams that send nothing and run out of time in a few
  // milliseconds, so the server sees the deadline while its first read is pending.
  std::vector<std::thread> storm;
  std::atomic<int> storm_calls{0}, not_deadline{0};
  auto storm_call = [&](std::chrono::milliseconds deadline) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + deadline);
    auto stream = t.stub->AnimateStream(&context);
    ++storm_calls;
    if (stream->Finish().error_code() != grpc::StatusCode::DEADLINE_EXCEEDED) ++not_deadline;
  };
  for (int thread = 0; thread < 8; ++thread) {
    storm.emplace_back([&, thread] {
      for (int i = 0; i < 60; ++i) storm_call(std::chrono::milliseconds(2 + (i + thread) % 8));
    });
  }
  // And streams whose deadline is just over a second: gRPC's timeout header rounds such a
  // timeout up to the next 10 ms, so the server's copy of the deadline is up to 9 ms later
  // than the client's. The client's reset then reaches the server well before that deadline,
  // as it does over a real network, and only IsCancelled() can tell it from a half-close.
  constexpr int kOneSecondThreads = 40, kOneSecondEach = 2;
  for (int thread = 0; thread < kOneSecondThreads; ++thread) {
    storm.emplace_back([&, thread] {
      for (int i = 0; i < kOneSecondEach; ++i) {
        storm_call(std::chrono::milliseconds(1001 + (i * 40 + thread) % 8));
      }
    });
  }
  // The control: streams that half-close at once with no message are INVALID_ARGUMENT.
  const int kEmpty = 20;
  for (int i = 0; i < kEmpty; ++i) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + 10s);
    auto stream = t.stub->AnimateStream(&context);
    // Not ASSERT: returning with the storm's threads still joinable would terminate.
    if (!stream->WritesDone()) {
      ADD_FAILURE() << "control stream " << i << " broke: " << stream->Finish().error_message();
      continue;
    }
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  for (auto& th : storm) th.join();
  const std::string after = SettledMetrics(t);
  ASSERT_FALSE(after.empty());
  ASSERT_EQ(t.server->active_streams(), 0);

  auto delta = [&](const char* code) { return Code(after, code) - Code(before, code); };
  // The control calls' clients all saw INVALID_ARGUMENT, so the server counts those 20 and
  // nothing else: a storm call counted INVALID_ARGUMENT is a status no client ever got.
  EXPECT_EQ(delta("INVALID_ARGUMENT") - kEmpty, 0)
      << "storm calls counted INVALID_ARGUMENT (their clients got DEADLINE_EXCEEDED)";
  // Every storm client got DEADLINE_EXCEEDED, so the storm's calls that reached a reactor
  // count as that (the one-second calls were all CANCELLED before OnDone counted them with
  // kDeadlineSlack), and as nothing else. A few may still count CANCELLED on a loaded machine:
  // 80 calls started at once can wait in the server longer than their resets do, which moves
  // the server's copy of the deadline past the slack (docs/reliability.md, client faults).
  EXPECT_EQ(not_deadline.load(), 0) << "of " << storm_calls.load() << " storm calls";
  const double ended = delta("DEADLINE_EXCEEDED"), cancelled = delta("CANCELLED");
  EXPECT_GT(ended, 0) << after;
  EXPECT_LE(ended + cancelled, storm_calls.load());
  EXPECT_LE(cancelled, kOneSecondThreads * kOneSecondEach / 10)
      << "storm calls counted CANCELLED (their clients got DEADLINE_EXCEEDED)";
  double all = 0;
  for (const char* code : kCodes) all += delta(code);
  EXPECT_EQ(all, ended + cancelled + kEmpty) << after;
  std::printf("storm: %d calls, %.0f reached the server: DEADLINE_EXCEEDED %.0f, CANCELLED %.0f\n",
              storm_calls.load(), delta("DEADLINE_EXCEEDED") + delta("CANCELLED"),
              delta("DEADLINE_EXCEEDED"), delta("CANCELLED"));
}

// Every streaming reactor owns a StreamSlot, so StreamSlot::Alive() counts the reactors gRPC
// has not deleted yet. Calls cancelled by their client at every stage (before the first
// chunk, while a REALTIME chunk waits on its alarm, with a write outstanding, with the
// request stream still open) must all be deleted: a finished reactor that leaked would no
// longer show in active_streams(), which counts unfinished calls only.
TEST(Server, ClientCancelsAtAnyPointLeaveNoReactorBehind) {
  auto t = StartTestServer();
  const Model& model = testing::SmallSynthesizer()->model();
  v1::AnimateRequest paced;
  paced.mutable_options()->set_pacing(v1::PACING_REALTIME);
  paced.mutable_options()->set_frames_per_chunk(4);
  testing::AddPhones(model, testing::HelloWorld(model, 20), paced.mutable_phones());
  v1::AnimateRequest fast = paced;
  fast.mutable_options()->set_pacing(v1::PACING_AS_FAST_AS_POSSIBLE);
  v1::AnimateStreamRequest open;
  *open.mutable_options() = paced.options();
  testing::AddPhones(model, testing::HelloWorld(model, 2), open.mutable_phones());

  std::vector<std::thread> clients;
  for (int thread = 0; thread < 6; ++thread) {
    clients.emplace_back([&, thread] {
      for (int i = 0; i < 25; ++i) {
        grpc::ClientContext context;
        context.set_deadline(std::chrono::system_clock::now() + 10s);
        const auto cancel_after = std::chrono::milliseconds((i * 7 + thread * 3) % 40);
        v1::FrameChunk chunk;
        if (thread % 3 == 2) {
          auto stream = t.stub->AnimateStream(&context);
          stream->Write(open);  // never half-closed
          std::this_thread::sleep_for(cancel_after);
          context.TryCancel();
          while (stream->Read(&chunk)) {
          }
          (void)stream->Finish();
        } else {
          auto reader = t.stub->Animate(&context, thread % 3 == 0 ? paced : fast);
          if (i % 2 == 0) reader->Read(&chunk);  // and then stop reading
          std::this_thread::sleep_for(cancel_after);
          context.TryCancel();
          while (reader->Read(&chunk)) {
          }
          (void)reader->Finish();
        }
      }
    });
  }
  for (auto& c : clients) c.join();
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (StreamSlot::Alive() > 0 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(StreamSlot::Alive(), 0) << "reactors not deleted 5 s after their calls ended";
  EXPECT_EQ(t.server->active_streams(), 0);
}

}  // namespace
}  // namespace lipcart::server
