// Subprocess: the pipes to a child, with bounded waits. A child that stops reading its stdin
// (a hung encoder) must cost the caller the stall timeout, not a blocked write for ever.
#include "lipcart/tts/subprocess.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <string>

namespace lipcart::tts {
namespace {

// Far more than a pipe buffers (64 KiB by default), so the writes must wait for the reader.
constexpr size_t kBig = 8u << 20;

TEST(Subprocess, AChildThatReadsEverythingGetsEveryByteWritten) {
  auto child = Subprocess::Start({"wc", "-c"});
  ASSERT_TRUE(child.ok()) << child.status().message();
  const std::string data(kBig, 'x');
  ASSERT_TRUE((*child)->Write(data, 60.0).ok());
  const ProcessOutput out = (*child)->Wait(60.0);
  EXPECT_EQ(out.exit_code, 0);
  EXPECT_FALSE(out.timed_out);
  EXPECT_EQ(std::stoull(out.stdout_text), kBig);
}

TEST(Subprocess, AWriteToAChildThatNeverReadsGivesUpAfterTheStallTimeout) {
  auto child = Subprocess::Start({"sleep", "60"});
  ASSERT_TRUE(child.ok()) << child.status().message();
  const Status written = (*child)->Write(std::string(kBig, 'x'), 0.5);
  ASSERT_FALSE(written.ok()) << "the write should give up on a child that reads nothing";
  EXPECT_EQ(written.code(), StatusCode::kIoError);
  EXPECT_NE(written.message().find("read nothing for"), std::string::npos) << written.message();
  const ProcessOutput out = (*child)->Wait(0.2);
  EXPECT_TRUE(out.timed_out);
  EXPECT_EQ(out.term_signal, SIGKILL);
}

TEST(Subprocess, AChildThatReadsSlowlyButSteadilyIsNotAStall) {
  // 64 KiB every 0.1 s: 1 MiB takes about 1.6 s, three times the stall timeout, yet the child
  // never stops reading for as long as that.
  auto child = Subprocess::Start(
      {"/bin/sh", "-c", "while [ \"$(head -c 65536 | wc -c)\" -gt 0 ]; do sleep 0.1; done"});
  ASSERT_TRUE(child.ok()) << child.status().message();
  const Status written = (*child)->Write(std::string(1u << 20, 'x'), 0.5);
  EXPECT_TRUE(written.ok()) << written.message();
  const ProcessOutput out = (*child)->Wait(10.0);
  EXPECT_FALSE(out.timed_out);
  EXPECT_EQ(out.exit_code, 0);
}

TEST(Subprocess, CapturesOutputAndSurvivesAChildThatClosesItsStdin) {
  auto p = Subprocess::Start({"/bin/sh", "-c", "echo out; echo err >&2; exec 0<&-; exit 7"});
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  ::usleep(100'000);  // let the child exit, so the write below meets a closed pipe
  const std::string big(1 << 20, 'x');
  EXPECT_FALSE((*p)->Write(big, 10.0).ok());  // EPIPE reported, no SIGPIPE
  const ProcessOutput out = (*p)->Wait(10.0);
  EXPECT_EQ(out.exit_code, 7);
  EXPECT_EQ(out.stdout_text, "out\n");
  EXPECT_EQ(out.StderrTail(), "err");
}

TEST(Subprocess, KillsAChildThatOutlivesTheTimeout) {
  auto out = RunProcess({"/bin/sleep", "30"}, "", 0.2);
  ASSERT_TRUE(out.ok());
  EXPECT_TRUE(out->timed_out);
}

}  // namespace
}  // namespace lipcart::tts
