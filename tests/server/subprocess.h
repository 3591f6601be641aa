// A child process for tests that run a real executable: stdout and stderr merged into one
// pipe read by a background thread, bounded waits, and SIGKILL on destruction if it still
// runs, so a failing test never leaves a server behind.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace lipcart::server::testing {

class Subprocess {
 public:
  // Starts argv[0] (a path) with argv; null and *error set when it cannot be spawned.
  static std::unique_ptr<Subprocess> Spawn(const std::vector<std::string>& argv,
                                           std::string* error);
  ~Subprocess();  // SIGKILL and reap if still running

  pid_t pid() const { return pid_; }
  // Everything the child wrote so far.
  std::string output() const;
  // Waits until `found` is true for the output so far (true), or the limit passes or the
  // output ends (false).
  bool WaitForOutput(const std::function<bool(const std::string&)>& found,
                     std::chrono::milliseconds limit) const;
  // The exit status (128 + signal when killed by one), or nullopt if still running at `limit`.
  std::optional<int> WaitExit(std::chrono::milliseconds limit);
  bool Signal(int sig) const;

 private:
  Subprocess() = default;
  void ReadLoop();

  pid_t pid_ = -1;
  int read_fd_ = -1;
  std::optional<int> exit_status_;
  mutable std::mutex mu_;
  mutable std::condition_variable changed_;
  std::string output_;
  bool eof_ = false;
  std::thread reader_;
};

}  // namespace lipcart::server::testing
