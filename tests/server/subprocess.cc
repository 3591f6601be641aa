#include "subprocess.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace lipcart::server::testing {

std::unique_ptr<Subprocess> Subprocess::Spawn(const std::vector<std::string>& argv,
                                              std::string* error) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    *error = std::string("pipe: ") + std::strerror(errno);
    return nullptr;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // dup2 clears O_CLOEXEC on the copies, so only fds 1 and 2 reach the child.
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::unique_ptr<Subprocess> child(new Subprocess());
  const int rc = posix_spawn(&child->pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    *error = "cannot run " + argv[0] + ": " + std::strerror(rc);
    return nullptr;
  }
  child->read_fd_ = fds[0];
  child->reader_ = std::thread([c = child.get()] { c->ReadLoop(); });
  return child;
}

Subprocess::~Subprocess() {
  if (!exit_status_) {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  // The pipe reaches EOF once the child (its only writer) is gone.
  if (reader_.joinable()) reader_.join();
  if (read_fd_ >= 0) close(read_fd_);
}

void Subprocess::ReadLoop() {
  char buf[4096];
  for (;;) {
    const ssize_t n = read(read_fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    std::lock_guard lock(mu_);
    if (n <= 0) {
      eof_ = true;
      changed_.notify_all();
      return;
    }
    output_.append(buf, static_cast<size_t>(n));
    changed_.notify_all();
  }
}

std::string Subprocess::output() const {
  std::lock_guard lock(mu_);
  return output_;
}

bool Subprocess::WaitForOutput(const std::function<bool(const std::string&)>& found,
                               std::chrono::milliseconds limit) const {
  std::unique_lock lock(mu_);
  return changed_.wait_for(lock, limit, [&] { return found(output_) || eof_; }) && found(output_);
}

std::optional<int> Subprocess::WaitExit(std::chrono::milliseconds limit) {
  if (exit_status_) return exit_status_;
  const auto end = std::chrono::steady_clock::now() + limit;
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return exit_status_;
    }
    if (r < 0 && errno != EINTR) return std::nullopt;
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    // There is no waitable handle for a child's exit here; a 5 ms poll is bounded by `limit`.
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool Subprocess::Signal(int sig) const { return !exit_status_ && kill(pid_, sig) == 0; }

}  // namespace lipcart::server::testing
