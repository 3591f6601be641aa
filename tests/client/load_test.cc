// The load tester core against the baseline, and its helpers.
#include "load.h"

#include <gtest/gtest.h>

#include <string>

#include "test_server.h"

namespace lipcart::client {
namespace {

LoadOptions FourCallsForOneSecond(const std::string& server) {
  LoadOptions options;
  options.server = server;
  options.concurrency = 4;
  options.duration_s = 1.0;
  return options;
}

TEST_F(BaselineTest, RunLoadOfEightCallsAtConcurrencyFourReceivesEveryFrameOfEach) {
  // Bounded by a call count, not the clock: under TSan a stall of over a second once left a
  // 1 s run with no finished call (CI, 16 Dec).
  const std::vector<TimedPhone> phones = {{"sil", 0, 2'000'000}, {"a", 2'000'000, 6'000'000}};
  auto one = client_->Animate(phones);
  ASSERT_TRUE(one.ok()) << one.status().ToString();
  ASSERT_GT(one->num_frames(), 0);
  LoadOptions options;
  options.server = server_->address();
  options.concurrency = 4;
  options.duration_s = 120;  // an upper bound; the run ends when the 8 calls have
  options.max_calls = 8;
  options.phones = phones;
  auto report = RunLoad(options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->calls_started, 8);
  EXPECT_EQ(report->calls_ok, 8);
  EXPECT_EQ(report->frames, 8 * one->num_frames());
  EXPECT_GT(report->frames_per_s, 0);
  EXPECT_GT(report->mb_per_s, 0);
  EXPECT_GT(report->ttff_p50_ms, 0);
  EXPECT_LE(report->ttff_p50_ms, report->ttff_p99_ms);
  EXPECT_TRUE(report->errors.empty()) << FormatReportJson(*report);
  EXPECT_LT(report->elapsed_s, 120.0);
}

TEST_F(BaselineTest, RunLoadForOneSecondStopsAtTheDurationAndCutsOffNothingAsAnError) {
  LoadOptions options = FourCallsForOneSecond(server_->address());
  auto report = RunLoad(options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_GT(report->calls_started, 0);
  EXPECT_TRUE(report->errors.empty()) << FormatReportJson(*report);
  EXPECT_GE(report->elapsed_s, 0.9);
  EXPECT_LT(report->elapsed_s, 30.0);
}

TEST_F(BaselineTest, PacedLoadReportsSmallLateness) {
  LoadOptions options = FourCallsForOneSecond(server_->address());
  options.paced = true;
  options.phones = {{"sil", 0, 5'000'000}};
  auto report = RunLoad(options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_GT(report->frames, 0);
  EXPECT_TRUE(report->errors.empty()) << FormatReportJson(*report);
  EXPECT_GE(report->lateness_p50_ms, 0.0);
  EXPECT_LT(report->lateness_p50_ms, 50.0);
}

TEST_F(BaselineTest, ARampStaggersTheFirstCallsSoTheLastCannotFinishInTime) {
  // Paced 0.6 s calls (last frame due at 0.584 s) started at 0, 0.225, 0.45 and 0.675 s in a
  // 1 s run: the last two cannot finish, nor can a restart; all 4 would finish together
  // without the ramp.
  LoadOptions options = FourCallsForOneSecond(server_->address());
  options.ramp_s = 0.9;
  options.paced = true;
  options.phones = {{"sil", 0, 6'000'000}};
  auto report = RunLoad(options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_GE(report->calls_ok, 1);
  EXPECT_LE(report->calls_ok, 3);
  EXPECT_GE(report->calls_started, 4);
  EXPECT_TRUE(report->errors.empty()) << FormatReportJson(*report);
  EXPECT_EQ(report->ramp_s, 0.9);
}

TEST(RunLoad, ARampLongerThanTheRunIsRejected) {
  LoadOptions options;
  options.server = "127.0.0.1:1";
  options.duration_s = 1.0;
  options.ramp_s = 2.0;
  EXPECT_EQ(RunLoad(options).status().code(), Code::kInvalidArgument);
  options.ramp_s = -1.0;
  EXPECT_EQ(RunLoad(options).status().code(), Code::kInvalidArgument);
}

TEST(RunLoad, ErrorsAreCountedByCode) {
  LoadOptions options;
  options.server = "127.0.0.1:1";  // nothing listens on port 1
  options.concurrency = 2;
  options.duration_s = 0.3;
  auto report = RunLoad(options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->frames, 0);
  EXPECT_GT(report->errors["UNAVAILABLE"], 0);
}

TEST(RunLoad, RefusesRemoteAddressesAndOutOfRangeOptions) {
  LoadOptions options;
  options.server = "example.com:50051";
  EXPECT_EQ(RunLoad(options).status().code(), Code::kPermissionDenied);
  options.server = "127.0.0.1:50051";
  options.concurrency = kMaxLoadConcurrency + 1;
  EXPECT_EQ(RunLoad(options).status().code(), Code::kInvalidArgument);
  options.concurrency = 1;
  options.duration_s = 3601;
  EXPECT_EQ(RunLoad(options).status().code(), Code::kInvalidArgument);
}

TEST(Percentile, HasKnownAnswers) {
  std::vector<double> hundred;
  for (int i = 100; i >= 1; --i) hundred.push_back(i);
  EXPECT_EQ(Percentile(hundred, 50), 50);
  EXPECT_EQ(Percentile(hundred, 95), 95);
  EXPECT_EQ(Percentile(hundred, 99), 99);
  EXPECT_EQ(Percentile(hundred, 100), 100);
  EXPECT_EQ(Percentile(hundred, 0), 1);
  EXPECT_EQ(Percentile({7}, 99), 7);
  EXPECT_EQ(Percentile({1, 2, 3, 4}, 50), 2);
  EXPECT_EQ(Percentile({}, 50), 0);
}

TEST(IsLoopbackAddress, AcceptsOnlyThisMachine) {
  EXPECT_TRUE(IsLoopbackAddress("127.0.0.1:50051"));
  EXPECT_TRUE(IsLoopbackAddress("localhost:1"));
  EXPECT_TRUE(IsLoopbackAddress("[::1]:50051"));
  EXPECT_TRUE(IsLoopbackAddress("ipv4:127.0.0.2:5"));
  EXPECT_TRUE(IsLoopbackAddress("unix:/tmp/x.sock"));
  EXPECT_FALSE(IsLoopbackAddress("10.0.0.1:50051"));
  EXPECT_FALSE(IsLoopbackAddress("example.com:50051"));
  EXPECT_FALSE(IsLoopbackAddress("[2001:db8::1]:50051"));
}

TEST(FormatReport, TableAndJsonNameEveryField) {
  LoadReport r;
  r.paced = true;
  r.errors["UNAVAILABLE"] = 3;
  const std::string table = FormatReportTable(r), json = FormatReportJson(r);
  for (const char* field : {"frames_per_s", "mb_per_s", "ttff_p99_ms", "lateness_p99_ms"}) {
    EXPECT_NE(table.find(field), std::string::npos) << field;
    EXPECT_NE(json.find(field), std::string::npos) << field;
  }
  EXPECT_NE(json.find("\"UNAVAILABLE\": 3"), std::string::npos) << json;
}

}  // namespace
}  // namespace lipcart::client
