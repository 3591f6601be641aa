// The Prometheus endpoint: scraped over a plain loopback socket before and after a few calls,
// the counters move by exactly what the calls did.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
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

TEST(ServerMetrics, CountersMoveByExactlyWhatTheCallsDid) {
  Options options;
  options.metrics_address = "127.0.0.1:0";
  auto t = StartTestServer(options);
  ASSERT_NE(t.server, nullptr);
  const int port = t.server->metrics_port();
  ASSERT_GT(port, 0) << "port 0 must report the port the exposer bound";

  const std::string before = HttpGet(port, "/metrics");
  ASSERT_FALSE(before.empty()) << "no /metrics on port " << port;
  const std::string kInvalid = "lipcart_calls_finished_total{code=\"INVALID_ARGUMENT\"}";
  const std::string kOk = "lipcart_calls_finished_total{code=\"OK\"}";
  const std::string kTtffCount = "lipcart_time_to_first_frame_seconds_count";
  for (const std::string& series :
       {std::string("lipcart_streams_total"), std::string("lipcart_frames_sent_total"),
        std::string("lipcart_streams_active"), std::string("lipcart_streams_finishing"), kInvalid,
        kOk, kTtffCount}) {
    EXPECT_FALSE(std::isnan(PrometheusSample(before, series))) << series << " missing in:\n"
                                                               << before;
  }

  // Three good calls of different lengths and chunk sizes, one with an unknown phone.
  const Model& model = SmallSynthesizer()->model();
  int64_t frames = 0;
  int ok_calls = 0;
  for (const auto& [times, per_chunk] : {std::pair{1, 30}, std::pair{2, 7}, std::pair{1, 1000}}) {
    v1::AnimateRequest request;
    request.mutable_options()->set_frames_per_chunk(per_chunk);
    AddPhones(model, HelloWorld(model, times), request.mutable_phones());
    std::vector<v1::FrameChunk> chunks;
    const grpc::Status status = AnimateAll(t.stub.get(), request, &chunks);
    ASSERT_TRUE(status.ok()) << status.error_message();
    ++ok_calls;
    for (const auto& c : chunks) frames += c.frame_count();
  }
  v1::AnimateRequest invalid;
  AddPhones(model, HelloWorld(model), invalid.mutable_phones());
  invalid.mutable_phones(3)->set_phone("xx");
  std::vector<v1::FrameChunk> none;
  EXPECT_EQ(AnimateAll(t.stub.get(), invalid, &none).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  const int calls = ok_calls + 1;

  // A call is counted in its reactor's OnDone, which gRPC runs just after the client sees the
  // status, so poll, bounded, until every reactor has been deleted.
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (StreamSlot::Alive() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(StreamSlot::Alive(), 0) << "reactors not deleted 2 s after their calls ended";
  const std::string after = HttpGet(port, "/metrics");
  ASSERT_FALSE(after.empty());

  auto delta = [&](const std::string& series) {
    return PrometheusSample(after, series) - PrometheusSample(before, series);
  };
  EXPECT_EQ(PrometheusSample(after, "lipcart_streams_active"), 0);
  // Every call finished and was deleted, so none is still finishing.
  EXPECT_EQ(PrometheusSample(after, "lipcart_streams_finishing"), 0);
  EXPECT_EQ(delta("lipcart_streams_total"), calls);
  EXPECT_EQ(delta("lipcart_frames_sent_total"), static_cast<double>(frames));
  EXPECT_EQ(delta(kInvalid), 1);
  EXPECT_EQ(delta(kOk), ok_calls);
  EXPECT_EQ(delta(kTtffCount), ok_calls);
  // No REALTIME call ran, so no lateness was observed.
  EXPECT_EQ(delta("lipcart_frame_lateness_seconds_count"), 0);
}

TEST(ServerMetrics, NoEndpointMeansNoMetricsPort) {
  auto t = StartTestServer();
  ASSERT_NE(t.server, nullptr);
  EXPECT_EQ(t.server->metrics_port(), 0);
}

}  // namespace
}  // namespace lipcart::server
