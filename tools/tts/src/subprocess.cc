#include "lipcart/tts/subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

extern char** environ;

namespace lipcart::tts {
namespace {

void CloseFd(int* fd) {
  if (*fd >= 0) ::close(*fd);
  *fd = -1;
}

// Reads both pipes until both reach EOF.
void DrainPipes(int out_fd, int err_fd, std::string* out, std::string* err) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  std::string* sinks[2] = {out, err};
  char buffer[1 << 14];
  int open = 2;
  while (open > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      return;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[i]->append(buffer, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        fds[i].fd = -1;  // poll ignores negative descriptors
        --open;
      }
    }
  }
}

}  // namespace

std::string ProcessOutput::StderrTail(int max_lines) const {
  size_t end = stderr_text.size();
  while (end > 0 && (stderr_text[end - 1] == '\n' || stderr_text[end - 1] == '\r')) --end;
  size_t start = end;
  for (int lines = 0; start > 0; --start) {
    if (stderr_text[start - 1] == '\n' && ++lines == max_lines) break;
  }
  return stderr_text.substr(start, end - start);
}

namespace {

// now + seconds, with seconds clamped to [0, 1 year] so that no conversion can overflow.
std::chrono::steady_clock::time_point DeadlineIn(double seconds) {
  const double s = std::isfinite(seconds) ? std::clamp(seconds, 0.0, 365.0 * 86400.0)
                                          : (seconds > 0 ? 365.0 * 86400.0 : 0.0);
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
             std::chrono::duration<double>(s));
}

}  // namespace

Result<std::unique_ptr<Subprocess>> Subprocess::Start(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0].empty()) return InvalidArgumentError("no program to run");
  int in[2], out[2], err[2];
  if (::pipe2(in, O_CLOEXEC) != 0) return IoError("pipe: " + std::string(std::strerror(errno)));
  if (::pipe2(out, O_CLOEXEC) != 0) {
    ::close(in[0]), ::close(in[1]);
    return IoError("pipe: " + std::string(std::strerror(errno)));
  }
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(in[0]), ::close(in[1]), ::close(out[0]), ::close(out[1]);
    return IoError("pipe: " + std::string(std::strerror(errno)));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err[1], 2);
  // The child must not inherit a blocked SIGPIPE or ignored signals from this process.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all_default;
  sigemptyset(&none);
  sigemptyset(&all_default);
  sigaddset(&all_default, SIGPIPE);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all_default);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, argv[0].c_str(), &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(in[0]), ::close(out[1]), ::close(err[1]);
  if (rc != 0) {
    ::close(in[1]), ::close(out[0]), ::close(err[0]);
    const std::string where = argv[0].find('/') == std::string::npos ? " (looked up on PATH)" : "";
    return NotFoundError("cannot run '" + argv[0] + "'" + where + ": " + std::strerror(rc));
  }
  auto p = std::unique_ptr<Subprocess>(new Subprocess());
  p->pid_ = pid;
  p->stdin_fd_ = in[1];
  p->stdout_fd_ = out[0];
  p->stderr_fd_ = err[0];
  // Non-blocking, so that Write can give up on a stalled child instead of blocking in write().
  const int flags = ::fcntl(in[1], F_GETFL);
  if (flags < 0 || ::fcntl(in[1], F_SETFL, flags | O_NONBLOCK) != 0) {
    return IoError("cannot make the pipe to '" + argv[0] + "' non-blocking: " +
                   std::strerror(errno));  // ~Subprocess kills and reaps the child
  }
  Subprocess* raw = p.get();
  p->reader_ =
      std::thread([raw] { DrainPipes(raw->stdout_fd_, raw->stderr_fd_, &raw->out_, &raw->err_); });
  return p;
}

Status Subprocess::Write(std::string_view data, double stall_timeout_s) {
  if (stdin_fd_ < 0) return FailedPreconditionError("the child's stdin is closed");
  // Block SIGPIPE in this thread for the write: a child that exits early gives EPIPE, which
  // the caller reports, instead of a signal that would end the whole program.
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  Status status;
  auto stall_deadline = DeadlineIn(stall_timeout_s);
  while (!data.empty()) {
    const ssize_t n = ::write(stdin_fd_, data.data(), data.size());
    if (n >= 0) {
      data.remove_prefix(static_cast<size_t>(n));
      stall_deadline = DeadlineIn(stall_timeout_s);  // the child is reading
      continue;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN) {
      status = IoError("writing to the child's stdin: " + std::string(std::strerror(errno)));
      break;
    }
    // The pipe is full: wait until the child reads, or gives up.
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        stall_deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%g", stall_timeout_s);
      status = IoError(std::string("writing to the child's stdin: it read nothing for ") + seconds +
                       " s (" + std::to_string(data.size()) + " bytes left)");
      break;
    }
    pollfd fd{stdin_fd_, POLLOUT, 0};
    ::poll(&fd, 1, static_cast<int>(std::min<int64_t>(left.count(), 1000)));  // then retry
  }
  if (!status.ok()) {
    // Consume the SIGPIPE raised by the failed write before unblocking it.
    timespec zero{0, 0};
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE)) sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return status;
}

ProcessOutput Subprocess::Wait(double timeout_s) {
  ProcessOutput result;
  CloseFd(&stdin_fd_);
  const auto deadline = DeadlineIn(timeout_s);
  int wstatus = 0;
  while (true) {
    const pid_t r = ::waitpid(pid_, &wstatus, WNOHANG);
    if (r == pid_ || (r < 0 && errno != EINTR)) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &wstatus, 0);
      result.timed_out = true;
      break;
    }
    ::usleep(2000);
  }
  waited_ = true;
  if (reader_.joinable()) reader_.join();
  CloseFd(&stdout_fd_);
  CloseFd(&stderr_fd_);
  if (WIFEXITED(wstatus)) {
    result.exit_code = WEXITSTATUS(wstatus);
  } else if (WIFSIGNALED(wstatus)) {
    result.term_signal = WTERMSIG(wstatus);
  }
  result.stdout_text = std::move(out_);
  result.stderr_text = std::move(err_);
  return result;
}

Subprocess::~Subprocess() {
  if (!waited_ && pid_ > 0) {
    CloseFd(&stdin_fd_);
    ::kill(pid_, SIGKILL);
    int wstatus = 0;
    ::waitpid(pid_, &wstatus, 0);
  }
  if (reader_.joinable()) reader_.join();
  CloseFd(&stdin_fd_);
  CloseFd(&stdout_fd_);
  CloseFd(&stderr_fd_);
}

Result<ProcessOutput> RunProcess(const std::vector<std::string>& argv, std::string_view input,
                                 double timeout_s) {
  auto p = Subprocess::Start(argv);
  if (!p.ok()) return p.status();
  // A child that does not read its stdin is not an error here; its exit status says more.
  if (!input.empty()) (void)(*p)->Write(input, timeout_s);
  return (*p)->Wait(timeout_s);
}

}  // namespace lipcart::tts
