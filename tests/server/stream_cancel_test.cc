// An AnimateStream call that ends under the server (deadline, client cancel) before its first
// message is not a half-close: gRPC fails the server's pending read in both cases, sometimes
// before OnCancel. Taking the failed read for a half-close counted such calls as
// INVALID_ARGUMENT ("phones: empty"); tests/soak/faults.sh's deadline storm found 23,003 of
// them in 5 s. Only streams that really half-close with no message may count so.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "http_get.h"
#include "test_server.h"

namespace lipcart::server {
namespace {

using namespace std::chrono_literals;
using testing::HttpGet;
using testing::PrometheusSample;
using testing::StartTestServer;

double Code(const std::string& page, const char* code) {
  return PrometheusSample(page, std::string("lipcart_calls_finished_total{code=\"") + code + "\"}");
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
  for (int thread = 0; thread < 8; ++thread) {
    storm.emplace_back([&, thread] {
      for (int i = 0; i < 60; ++i) {
        grpc::ClientContext context;
        context.set_deadline(std::chrono::system_clock::now() +
                             std::chrono::milliseconds(2 + (i + thread) % 8));
        auto stream = t.stub->AnimateStream(&context);
        (void)stream->Finish();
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
  const auto drain_end = std::chrono::steady_clock::now() + 5s;
  while (t.server->active_streams() > 0 && std::chrono::steady_clock::now() < drain_end) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(t.server->active_streams(), 0);

  const std::string after = HttpGet(t.server->metrics_port(), "/metrics");
  EXPECT_EQ(Code(after, "INVALID_ARGUMENT") - Code(before, "INVALID_ARGUMENT"), kEmpty);
  // The storm's calls that reached a reactor count as what ended them.
  const double ended = (Code(after, "DEADLINE_EXCEEDED") - Code(before, "DEADLINE_EXCEEDED")) +
                       (Code(after, "CANCELLED") - Code(before, "CANCELLED"));
  EXPECT_GT(ended, 0) << after;
  std::printf("storm: %.0f calls reached the server and ended DEADLINE_EXCEEDED or CANCELLED\n",
              ended);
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
