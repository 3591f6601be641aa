// One thread that runs actions at given times: the load tester's delayed reads and client
// cancels. A thread rather than grpc::Alarm because a delayed-read chain would have to re-arm
// an alarm from inside that alarm's own callback, which grpc::Alarm does not allow.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

namespace lipcart::client {

class TimerThread {
 public:
  using Clock = std::chrono::steady_clock;

  TimerThread() : thread_([this] { Loop(); }) {}
  ~TimerThread() { Stop(); }
  TimerThread(const TimerThread&) = delete;
  TimerThread& operator=(const TimerThread&) = delete;

  // Runs `action` on the timer thread at `when` (at once after FlushAll).
  void At(Clock::time_point when, std::function<void()> action) {
    std::lock_guard<std::mutex> lock(mu_);
    actions_.emplace(flush_ ? Clock::time_point::min() : when, std::move(action));
    cv_.notify_one();
  }

  // From now on every action, pending or new, runs as soon as possible.
  void FlushAll() {
    std::lock_guard<std::mutex> lock(mu_);
    flush_ = true;
    cv_.notify_one();
  }

  // Runs what is pending, then ends the thread. Call once no more actions can be added.
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      flush_ = true;
      quit_ = true;
      cv_.notify_one();
    }
    if (thread_.joinable()) thread_.join();
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      if (actions_.empty()) {
        if (quit_) return;
        cv_.wait(lock);
        continue;
      }
      const auto first = actions_.begin()->first;
      if (!flush_ && first > Clock::now()) {
        cv_.wait_until(lock, first);
        continue;
      }
      // Take every due action and run them unlocked: an action may call At, and may end a
      // call (its OnDone can run inline).
      std::vector<std::function<void()>> due;
      const auto now = Clock::now();
      while (!actions_.empty() && (flush_ || actions_.begin()->first <= now)) {
        due.push_back(std::move(actions_.begin()->second));
        actions_.erase(actions_.begin());
      }
      lock.unlock();
      for (auto& action : due) action();
      lock.lock();
    }
  }

  std::mutex mu_;
  std::condition_variable cv_;
  std::multimap<Clock::time_point, std::function<void()>> actions_;
  bool flush_ = false;
  bool quit_ = false;
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace lipcart::client
