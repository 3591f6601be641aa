// Subprocess: the pipes to a child under a deadline. A child that stops reading its stdin
// (a hung encoder) must cost the caller the deadline, not a blocked write for ever.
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
  auto child = Subprocess::Start({"wc", "-c"}, 60.0);
  ASSERT_TRUE(child.ok()) << child.status().message();
  const std::string data(kBig, 'x');
  ASSERT_TRUE((*child)->Write(data).ok());
  const ProcessOutput out = (*child)->Wait();
  EXPECT_EQ(out.exit_code, 0);
  EXPECT_FALSE(out.timed_out);
  EXPECT_EQ(std::stoull(out.stdout_text), kBig);
}

TEST(Subprocess, AWriteToAChildThatNeverReadsFailsAtTheDeadline) {
  auto child = Subprocess::Start({"sleep", "60"}, 0.5);
  ASSERT_TRUE(child.ok()) << child.status().message();
  const Status written = (*child)->Write(std::string(kBig, 'x'));
  ASSERT_FALSE(written.ok()) << "the write should give up at the deadline";
  EXPECT_EQ(written.code(), StatusCode::kIoError);
  EXPECT_NE(written.message().find("before the deadline"), std::string::npos) << written.message();
  // The deadline has passed, so Wait kills the child at once instead of waiting 60 s.
  const ProcessOutput out = (*child)->Wait();
  EXPECT_TRUE(out.timed_out);
  EXPECT_EQ(out.term_signal, SIGKILL);
}

TEST(Subprocess, CapturesOutputAndSurvivesAChildThatClosesItsStdin) {
  auto p = Subprocess::Start({"/bin/sh", "-c", "echo out; echo err >&2; exec 0<&-; exit 7"}, 10.0);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  ::usleep(100'000);  // let the child exit, so the write below meets a closed pipe
  const std::string big(1 << 20, 'x');
  EXPECT_FALSE((*p)->Write(big).ok());  // EPIPE reported, no SIGPIPE
  const ProcessOutput out = (*p)->Wait();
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
