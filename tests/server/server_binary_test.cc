// The real lipcart-server executable: startup on port 0, graceful drain and forced end on
// SIGTERM, and exit codes for bad configuration. It serves the bundled default model.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <future>
#include <regex>
#include <string>
#include <thread>

#include "lipcart/client/client.h"
#include "subprocess.h"

namespace lipcart::server {
namespace {

using namespace std::chrono_literals;
using testing::Subprocess;

const char* const kModel = LIPCART_SOURCE_DIR "/models/default/model.lcm";

// models/samples/hello_world.lab, `times` over, contiguous: 1.36 s each.
std::vector<client::TimedPhone> HelloWorld(int times) {
  static const std::pair<const char*, Ticks> kPhones[] = {
      {"sil", 2500000}, {"hh", 800000},  {"ah", 600000}, {"l", 800000},  {"ow", 1700000},
      {"w", 800000},    {"er", 1600000}, {"l", 800000},  {"d", 1000000}, {"sil", 3000000}};
  std::vector<client::TimedPhone> out;
  Ticks t = 0;
  for (int r = 0; r < times; ++r) {
    for (const auto& [name, duration] : kPhones) {
      out.push_back({name, t, t + duration});
      t += duration;
    }
  }
  return out;
}

// floor(end * 60000/1001) + 1, exactly, for an end time in 100 ns ticks.
int64_t FrameCount(Ticks end) { return end * 60000 / (1001 * int64_t{10'000'000}) + 1; }

// A started server: the child, its port, and a client connected to it.
struct RunningServer {
  std::unique_ptr<Subprocess> process;
  int port = 0;
  std::optional<client::Client> client;
};

// Starts lipcart-server on 127.0.0.1:0 and reads the bound port from its startup log line
// ("lipcart-server listening on 127.0.0.1:0 (port N, plaintext)").
void StartServer(const std::vector<std::string>& extra_flags, RunningServer* out) {
  std::vector<std::string> argv = {LIPCART_SERVER_BIN, "--listen", "127.0.0.1:0", "--model", kModel,
                                   "--log-level",      "info"};
  argv.insert(argv.end(), extra_flags.begin(), extra_flags.end());
  std::string error;
  out->process = Subprocess::Spawn(argv, &error);
  ASSERT_NE(out->process, nullptr) << error;
  static const std::regex kListening(R"(listening on \S+ \(port (\d+),)");
  std::smatch m;
  ASSERT_TRUE(out->process->WaitForOutput(
      [&](const std::string& s) { return std::regex_search(s, m, kListening); }, 10s))
      << "no 'listening on' line within 10 s:\n"
      << out->process->output();
  const std::string output = out->process->output();
  ASSERT_TRUE(std::regex_search(output, m, kListening));
  out->port = std::stoi(m[1].str());
  ASSERT_GT(out->port, 0);
  client::ClientOptions options;
  options.connect_timeout = 5s;
  options.default_deadline = 20s;
  auto c = client::Client::Connect("127.0.0.1:" + std::to_string(out->port), options);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  out->client = std::move(c).value();
  auto health = out->client->Health();
  ASSERT_TRUE(health.ok()) << health.status().ToString();
  ASSERT_EQ(*health, "SERVING");
}

// A REALTIME Animate call on its own thread; `first_chunk` is set when the first arrives.
struct RealtimeCall {
  std::promise<void> first_chunk;
  std::atomic<int64_t> frames{0};
  std::atomic<int64_t> total_frames{0};
  std::atomic<bool> contiguous{true};
  client::Status status;
  std::thread thread;

  void Start(const client::Client& c, const std::vector<client::TimedPhone>& phones) {
    thread = std::thread([this, c, phones] {
      client::AnimateOptions options;
      options.pacing = client::Pacing::kRealtime;
      options.frames_per_chunk = 10;
      options.deadline = 20s;
      status = c.Animate(phones, options, [this](const client::Chunk& chunk) {
        if (chunk.first_frame != frames.load()) contiguous = false;
        if (frames.fetch_add(chunk.frame_count) == 0) first_chunk.set_value();
        if (chunk.last) total_frames = chunk.total_frames;
        return client::Status();
      });
    });
  }
  ~RealtimeCall() {
    if (thread.joinable()) thread.join();
  }
};

// Health stops reporting SERVING: NOT_SERVING, or the call itself refused once the server
// has stopped taking new calls. Polled, bounded.
bool StopsServingWithin(const client::Client& c, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    auto health = c.Health();
    if (!health.ok() || *health != "SERVING") return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

TEST(ServerBinary, SigtermDrainsAnOpenStreamAndExitsZero) {
  RealtimeCall call;  // declared first: on failure the server is killed before the join
  RunningServer s;
  ASSERT_NO_FATAL_FAILURE(StartServer({"--shutdown-grace", "5"}, &s));
  const auto phones = HelloWorld(2);  // 2.72 s of REALTIME frames
  auto first = call.first_chunk.get_future();
  call.Start(*s.client, phones);
  ASSERT_EQ(first.wait_for(5s), std::future_status::ready);

  const auto signalled = std::chrono::steady_clock::now();
  ASSERT_TRUE(s.process->Signal(SIGTERM));
  EXPECT_TRUE(StopsServingWithin(*s.client, 2s));
  // A fresh connection is refused too: the port takes no new calls.
  client::ClientOptions fresh_options;
  fresh_options.default_deadline = 2s;
  auto fresh = client::Client::Connect("127.0.0.1:" + std::to_string(s.port), fresh_options);
  ASSERT_TRUE(fresh.ok());
  auto refused = fresh->Health();
  EXPECT_TRUE(!refused.ok() || *refused != "SERVING");

  call.thread.join();
  EXPECT_TRUE(call.status.ok()) << call.status.ToString();
  EXPECT_EQ(call.frames.load(), FrameCount(phones.back().end));
  EXPECT_EQ(call.total_frames.load(), FrameCount(phones.back().end));
  EXPECT_TRUE(call.contiguous.load());

  // The drain ends when the stream does (~2.7 s), well inside grace (5 s) + 3 s margin.
  const auto status = s.process->WaitExit(8s);
  ASSERT_TRUE(status.has_value()) << "still running 8 s after SIGTERM:\n" << s.process->output();
  EXPECT_EQ(*status, 0) << s.process->output();
  EXPECT_LT(std::chrono::steady_clock::now() - signalled, 8s);
  EXPECT_NE(s.process->output().find("shut down"), std::string::npos) << s.process->output();
}

TEST(ServerBinary, AShortGraceCutsALongStreamAndStillExitsZeroInTime) {
  RealtimeCall call;  // declared first: on failure the server is killed before the join
  RunningServer s;
  ASSERT_NO_FATAL_FAILURE(StartServer({"--shutdown-grace", "0.5"}, &s));
  const auto phones = HelloWorld(6);  // 8.2 s of REALTIME frames, far past the grace
  auto first = call.first_chunk.get_future();
  call.Start(*s.client, phones);
  ASSERT_EQ(first.wait_for(5s), std::future_status::ready);

  const auto signalled = std::chrono::steady_clock::now();
  ASSERT_TRUE(s.process->Signal(SIGTERM));
  const auto status = s.process->WaitExit(3500ms);  // 0.5 s grace + 100 ms tick + margin
  ASSERT_TRUE(status.has_value()) << "still running 3.5 s after SIGTERM:\n" << s.process->output();
  EXPECT_EQ(*status, 0) << s.process->output();
  call.thread.join();
  EXPECT_LT(std::chrono::steady_clock::now() - signalled, 4s);
  ASSERT_FALSE(call.status.ok());
  EXPECT_TRUE(call.status.code() == client::Code::kCancelled ||
              call.status.code() == client::Code::kUnavailable)
      << call.status.ToString();
  EXPECT_LT(call.frames.load(), FrameCount(phones.back().end));
}

// Runs the binary with `flags` (no server should start) and returns its exit status.
int ExitStatusOf(const std::vector<std::string>& flags, std::string* output) {
  std::vector<std::string> argv = {LIPCART_SERVER_BIN};
  argv.insert(argv.end(), flags.begin(), flags.end());
  std::string error;
  auto child = Subprocess::Spawn(argv, &error);
  if (!child) {
    *output = error;
    return -1;
  }
  const auto status = child->WaitExit(10s);
  child->WaitForOutput([](const std::string&) { return false; }, 2s);  // until EOF
  *output = child->output();
  return status.value_or(-1);
}

TEST(ServerBinary, BadConfigurationExitsTwoAndAnUnreadableModelOneWithAMessage) {
  std::string output;
  EXPECT_EQ(ExitStatusOf({"--no-such-flag"}, &output), 2);
  EXPECT_NE(output.find("no-such-flag"), std::string::npos) << output;

  EXPECT_EQ(ExitStatusOf({"--listen", "127.0.0.1:0", "--max-phones=0"}, &output), 2);
  EXPECT_NE(output.find("max-phones"), std::string::npos) << output;

  EXPECT_EQ(
      ExitStatusOf({"--listen", "127.0.0.1:0", "--model", kModel, "--tls-cert", kModel}, &output),
      2);
  EXPECT_NE(output.find("both a certificate and a key"), std::string::npos) << output;

  const std::string missing = "/nonexistent/lipcart-test/model.lcm";
  EXPECT_EQ(ExitStatusOf({"--listen", "127.0.0.1:0", "--model", missing}, &output), 1);
  EXPECT_NE(output.find(missing), std::string::npos) << output;
}

}  // namespace
}  // namespace lipcart::server
