// The load tester's misbehaving clients (slow and stopped readers, cancels, tiny deadlines,
// half-close choices, call limits, lateness windows) against the in-process baseline server,
// so that the soak and fault scripts measure what their flags say.
#include <gtest/gtest.h>

#include <chrono>

#include "load.h"
#include "test_server.h"

namespace lipcart::client {
namespace {

// Ten seconds of "hello" (10 x 1.0 s), so that no call ends by itself within a test.
std::vector<TimedPhone> LongPhones() {
  std::vector<TimedPhone> out;
  for (int r = 0; r < 10; ++r) {
    for (TimedPhone p : HelloPhones()) {
      p.start += r * 10'000'000;
      p.end += r * 10'000'000;
      out.push_back(p);
    }
  }
  return out;
}

class LoadBehaviour : public BaselineTest {
 protected:
  LoadOptions Options(int concurrency, double duration_s) {
    LoadOptions o;
    o.server = server_->address();
    o.concurrency = concurrency;
    o.duration_s = duration_s;
    return o;
  }
};

TEST_F(LoadBehaviour, SlowReadersReadAtTheRequestedFractionOfTheFrameRate) {
  LoadOptions o = Options(2, 2.0);
  o.phones = LongPhones();  // 600 frames each, which a full-speed reader takes in milliseconds
  o.frames_per_chunk = 6;   // at 1/10 of 59.94 Hz one chunk per 1.0 s
  o.read_fraction = 0.1;
  auto report = RunLoad(o);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  // Chunks at about 0, 1 and 2 s per call: 2 or 3 each.
  EXPECT_GE(report->chunks, 4) << FormatReportJson(*report);
  EXPECT_LE(report->chunks, 6) << FormatReportJson(*report);
  EXPECT_TRUE(report->errors.empty()) << FormatReportJson(*report);
  EXPECT_EQ(report->calls_ok, 0);
  // The pending delayed reads run at once when the run ends.
  EXPECT_LT(report->elapsed_s, 3.0);
}

TEST_F(LoadBehaviour, ReadersThatStopReadExactlyTheirChunksAndTheRunStillEnds) {
  LoadOptions o = Options(3, 1.0);
  o.phones = LongPhones();
  o.frames_per_chunk = 10;
  o.stop_reading_after = 2;
  auto report = RunLoad(o);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->calls_started, 3);
  EXPECT_EQ(report->chunks, 3 * 2);
  EXPECT_EQ(report->frames, 3 * 2 * 10);
  EXPECT_EQ(report->calls_ok, 0);
  EXPECT_TRUE(report->errors.empty()) << FormatReportJson(*report);
  EXPECT_LT(report->elapsed_s, 3.0);
}

TEST_F(LoadBehaviour, ClientCancelsAreCountedAsCancelledNotAsErrors) {
  LoadOptions o = Options(2, 1.1);
  o.paced = true;
  o.phones = HelloPhones();  // 1.0 s paced, so no call finishes in 0.2 s
  o.cancel_after_s = 0.2;
  auto report = RunLoad(o);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->calls_ok, 0);
  EXPECT_GE(report->calls_cancelled, 2 * 4) << FormatReportJson(*report);
  EXPECT_TRUE(report->errors.empty()) << FormatReportJson(*report);
  EXPECT_GT(report->frames, 0);
}

TEST_F(LoadBehaviour, TinyDeadlinesFailWithDeadlineExceededAndTheirLatencyIsReported) {
  LoadOptions o = Options(4, 0.5);
  o.paced = true;
  o.phones = HelloPhones();
  o.deadline_s = 0.001;
  auto report = RunLoad(o);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->calls_ok, 0);
  EXPECT_GT(report->errors["DEADLINE_EXCEEDED"], 4) << FormatReportJson(*report);
  EXPECT_GT(report->failed_p99_ms, 0.0);
  EXPECT_LE(report->failed_p50_ms, report->failed_p99_ms);
  EXPECT_LE(report->failed_p99_ms, report->failed_max_ms);
}

TEST_F(LoadBehaviour, MaxCallsEndsTheRunOnceThatManyCallsHaveFinished) {
  LoadOptions o = Options(3, 10.0);
  o.phones = HelloPhones();
  o.max_calls = 7;
  auto report = RunLoad(o);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->calls_started, 7);
  EXPECT_EQ(report->calls_ok, 7);
  EXPECT_EQ(report->frames, 7 * 60);
  EXPECT_LT(report->elapsed_s, 5.0);
}

TEST_F(LoadBehaviour, StreamCallsHalfClosedAfterThePhonesGetEveryFrame) {
  LoadOptions o = Options(2, 10.0);
  o.stream = true;
  o.phones = HelloPhones();
  o.max_calls = 4;
  auto report = RunLoad(o);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->calls_ok, 4) << FormatReportJson(*report);
  EXPECT_EQ(report->frames, 4 * 60);
}

TEST_F(LoadBehaviour, StreamCallsNeverHalfClosedStayOpenUntilTheRunEnds) {
  LoadOptions o = Options(2, 1.0);
  o.stream = true;
  o.half_close = HalfClose::kNever;
  o.phones = HelloPhones();
  auto report = RunLoad(o);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->calls_started, 2);
  EXPECT_EQ(report->calls_ok, 0);
  EXPECT_TRUE(report->errors.empty()) << FormatReportJson(*report);
  // The baseline sends what is final before the pushed phones' end, not the last frames.
  EXPECT_LT(report->frames, 2 * 60);
  EXPECT_GE(report->elapsed_s, 0.9);
}

TEST_F(LoadBehaviour, LatenessWindowsCoverEveryPacedFrameOnce) {
  LoadOptions o = Options(2, 1.5);
  o.paced = true;
  o.phones = HelloPhones();
  o.window_s = 0.5;
  auto report = RunLoad(o);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  ASSERT_GE(report->windows.size(), 3u);
  ASSERT_LE(report->windows.size(), 4u);
  int64_t frames = 0;
  for (size_t i = 0; i < report->windows.size(); ++i) {
    EXPECT_DOUBLE_EQ(report->windows[i].start_s, 0.5 * static_cast<double>(i));
    EXPECT_LE(report->windows[i].p99_ms, report->windows[i].max_ms);
    frames += report->windows[i].frames;
  }
  EXPECT_EQ(frames, report->frames);
  EXPECT_GT(report->windows[0].frames, 0);
  EXPECT_GE(report->lateness_max_ms, report->lateness_p99_ms);
}

TEST(FormatReport, JsonHasTheNewFieldsAndKeepsErrorsLastForTheScripts) {
  LoadReport r;
  r.lateness_max_ms = 12.5;
  r.failed_p99_ms = 3.25;
  r.calls_cancelled = 4;
  r.windows.push_back({0.0, 10, 1.0, 2.0, 3.0});
  r.windows.push_back({5.0, 20, 1.5, 2.5, 3.5});
  r.errors["RESOURCE_EXHAUSTED"] = 7;
  const std::string json = FormatReportJson(r);
  EXPECT_NE(json.find("\"lateness_max_ms\": 12.5000"), std::string::npos) << json;
  EXPECT_NE(json.find("\"failed_p99_ms\": 3.2500"), std::string::npos) << json;
  EXPECT_NE(json.find("\"calls_cancelled\": 4"), std::string::npos) << json;
  EXPECT_NE(json.find("{\"start_s\": 5.000, \"frames\": 20, \"p50_ms\": 1.5000"), std::string::npos)
      << json;
  // tests/soak/lib.sh and tools/bench-service.sh read the errors as the last object.
  const std::string tail = "\"errors\": {\"RESOURCE_EXHAUSTED\": 7}}\n";
  ASSERT_GE(json.size(), tail.size());
  EXPECT_EQ(json.substr(json.size() - tail.size()), tail) << json;
  const std::string table = FormatReportTable(r);
  EXPECT_NE(table.find("window      5.0 s"), std::string::npos) << table;
}

TEST(RunLoad, RejectsOutOfRangeBehaviourOptions) {
  LoadOptions o;
  o.read_fraction = 1.5;
  EXPECT_EQ(RunLoad(o).status().code(), Code::kInvalidArgument);
  o = LoadOptions();
  o.stop_reading_after = -1;
  EXPECT_EQ(RunLoad(o).status().code(), Code::kInvalidArgument);
  o = LoadOptions();
  o.deadline_s = -1;
  EXPECT_EQ(RunLoad(o).status().code(), Code::kInvalidArgument);
  o = LoadOptions();
  o.duration_s = 100;
  o.window_s = 0.01;  // 10,000 windows
  EXPECT_EQ(RunLoad(o).status().code(), Code::kInvalidArgument);
}

}  // namespace
}  // namespace lipcart::client
