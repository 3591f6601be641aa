// Flow control: a client that stops reading costs the server one chunk in flight, never the
// utterance's frames.
#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>

#include "test_server.h"

namespace lipcart::server {
namespace {

using namespace std::chrono_literals;
using testing::AddPhones;
using testing::AnimateAll;
using testing::Concatenate;
using testing::HelloWorld;
using testing::SmallSynthesizer;
using testing::StartTestServer;

// Resident set size of this process (client and server both live here), bytes; -1 if unknown.
int64_t RssBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    long long kb = 0;
    if (std::sscanf(line.c_str(), "VmRSS: %lld kB", &kb) == 1) return kb * 1024;
  }
  return -1;
}

TEST(Animate, AClientThatStopsReadingCostsBoundedMemoryNotTheWholeUtterance) {
#if defined(__SANITIZE_THREAD__)
  // TSan's shadow memory grows with every byte the process touches, so RSS would measure the
  // sanitizer (62 MB for this call), not the server. The plain and ASan builds run it.
  GTEST_SKIP() << "RSS is not the server's under ThreadSanitizer";
#endif
  Options options;
  options.limits.max_duration_seconds = 4000;  // room for an hour of speech
  auto t = StartTestServer(options);
  const Model& model = SmallSynthesizer()->model();
  // "hello world" is 1.36 s; 2650 of them are 3604 s, 26500 phones, 216,032 frames.
  const int kTimes = 2650;
  v1::AnimateRequest request;
  AddPhones(model, HelloWorld(model, kTimes), request.mutable_phones());
  const int64_t total_frames = static_cast<int64_t>(kTimes * 1.36 * 60000.0 / 1001.0) + 1;
  const int64_t payload_bytes = total_frames * 174 * 4;  // ~150 MB of FLOAT32 values
  ASSERT_GT(payload_bytes, 140'000'000);

  // Return freed heap to the OS first, so growth cannot hide in memory earlier tests freed.
  malloc_trim(0);
  const int64_t before = RssBytes();
  ASSERT_GT(before, 0);

  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 30s);
  auto reader = t.stub->Animate(&context, request);
  v1::FrameChunk chunk;
  ASSERT_TRUE(reader->Read(&chunk));  // the call is running; now stop reading
  EXPECT_EQ(chunk.first_frame(), 0);

  // An observation window, not synchronisation: a server that rendered ahead of the reader
  // would fill memory at its synthesis speed (well over 150 MB in 3 s on this machine).
  int64_t peak = before;
  const auto window_end = std::chrono::steady_clock::now() + 3s;
  while (std::chrono::steady_clock::now() < window_end) {
    peak = std::max(peak, RssBytes());
    std::this_thread::sleep_for(20ms);
  }
  const int64_t growth = peak - before;
  std::printf("slow reader: RSS %.1f MB -> peak %.1f MB (growth %.1f MB) for a %.1f MB utterance\n",
              before / 1e6, peak / 1e6, growth / 1e6, payload_bytes / 1e6);
  // What may legitimately grow: one 30-frame chunk (21 KB) on the server, the synthesis
  // stream's knots for 26,500 phones (a few MB), and the HTTP/2 flow-control windows of both
  // ends (gRPC's BDP probing lets them grow to a few MB on loopback), plus allocator slack.
  // 40 MB is far above that and far below the 150 MB a growing frame buffer would take.
  EXPECT_LT(growth, 40'000'000);
  EXPECT_LT(growth, payload_bytes / 4);

  context.TryCancel();
  while (reader->Read(&chunk)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  const auto drain_end = std::chrono::steady_clock::now() + 2s;
  while (t.server->active_streams() > 0 && std::chrono::steady_clock::now() < drain_end) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(t.server->active_streams(), 0);

  // The server still serves a normal call, with the offline frames.
  v1::AnimateRequest normal;
  AddPhones(model, HelloWorld(model), normal.mutable_phones());
  std::vector<v1::FrameChunk> chunks;
  const grpc::Status status = AnimateAll(t.stub.get(), normal, &chunks);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const std::vector<float> values = Concatenate(chunks);
  const auto offline = SynthesizeFrames(SmallSynthesizer(), HelloWorld(model));
  ASSERT_TRUE(offline.ok());
  ASSERT_EQ(values.size(), offline->size());
  EXPECT_EQ(std::memcmp(values.data(), offline->data(), values.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace lipcart::server
