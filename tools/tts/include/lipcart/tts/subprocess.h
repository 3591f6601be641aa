// Runs a child process with pipes to its stdin, stdout and stderr, for the Festival adapter
// and the ffmpeg encoder. The child is started with posix_spawnp (so a name is looked up on
// PATH); stdout and stderr are drained by a reader thread, so a child that writes a lot
// while the caller is still feeding stdin never deadlocks.
//
// Thread safety: one Subprocess belongs to one thread.
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "lipcart/status.h"

namespace lipcart::tts {

struct ProcessOutput {
  int exit_code = -1;   // the child's exit status, or -1 when it was killed by a signal
  int term_signal = 0;  // the signal that ended it, or 0
  bool timed_out = false;
  std::string stdout_text, stderr_text;
  // The last `max_lines` lines of stderr, for error messages.
  std::string StderrTail(int max_lines = 8) const;
};

class Subprocess {
 public:
  // Starts argv[0] (looked up on PATH when it has no '/'). NotFound when the executable does
  // not exist or cannot be run, naming it.
  static Result<std::unique_ptr<Subprocess>> Start(const std::vector<std::string>& argv);
  ~Subprocess();  // kills and reaps a child still running

  // Writes all of `data` to the child's stdin. Fails (IoError) if the child closed its stdin
  // or exited, or read nothing for `stall_timeout_s` seconds while the pipe was full (a hung
  // child must not hang the caller; a slow one that keeps reading is fine); SIGPIPE is
  // blocked for the write so the caller is not killed.
  Status Write(std::string_view data, double stall_timeout_s);
  // Closes stdin, waits for the child (killing it after `timeout_s`) and returns its output.
  ProcessOutput Wait(double timeout_s);

 private:
  Subprocess() = default;
  pid_t pid_ = -1;
  int stdin_fd_ = -1, stdout_fd_ = -1, stderr_fd_ = -1;
  std::thread reader_;
  std::string out_, err_;
  bool waited_ = false;
};

// Start + Write(input) + Wait.
Result<ProcessOutput> RunProcess(const std::vector<std::string>& argv, std::string_view input,
                                 double timeout_s);

}  // namespace lipcart::tts
