// RunLoad: `concurrency` slots, each running one Animate (or AnimateStream) call at a time on
// the callback API and starting the next from OnDone (which does not block) until the run's
// end, when the calls still open are cancelled. Samples are gathered per call and merged once
// per call, so the shared lock is taken once per call, not once per frame.
//
// Delayed reads (read_fraction) and client cancels (cancel_after_s) run on one timer thread
// (timers.h): they are operations outside a reaction, so such a call holds gRPC's OnDone back
// (AddHold before StartCall) until it will schedule no more of them.
#include "load.h"

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <random>
#include <set>
#include <thread>
#include <type_traits>

#include "../src/convert.h"
#include "lipcart/client/channel.h"
#include "lipcart/v1/lipcart.grpc.pb.h"
#include "timers.h"

namespace lipcart::client {
namespace {

using Clock = std::chrono::steady_clock;
using lipcart::v1::AnimateStreamRequest;
using lipcart::v1::FrameChunk;
using ReadReactor = grpc::ClientReadReactor<FrameChunk>;
using BidiReactor = grpc::ClientBidiReactor<AnimateStreamRequest, FrameChunk>;

constexpr size_t kMaxWindows = 3600;

std::vector<TimedPhone> HelloWorld() {
  const std::vector<std::pair<const char*, double>> spans = {
      {"sil", 0.20}, {"hh", 0.08}, {"ah", 0.07}, {"l", 0.07}, {"ow", 0.16},
      {"w", 0.08},   {"er", 0.14}, {"l", 0.08},  {"d", 0.08}, {"sil", 0.24}};
  std::vector<TimedPhone> out;
  Ticks t = 0;
  for (const auto& [name, seconds] : spans) {
    const auto d = static_cast<Ticks>(seconds * kTicksPerSecond);
    out.push_back({name, t, t + d});
    t += d;
  }
  return out;
}

// Keeps at most `cap` samples, each seen sample equally likely to be kept (Algorithm R).
class Reservoir {
 public:
  explicit Reservoir(size_t cap) : cap_(std::max<size_t>(cap, 1)) {}
  void Add(double x) {
    ++seen_;
    max_ = std::max(max_, x);
    if (samples_.size() < cap_) {
      samples_.push_back(x);
    } else {
      const uint64_t j = std::uniform_int_distribution<uint64_t>(0, seen_ - 1)(rng_);
      if (j < cap_) samples_[j] = x;
    }
  }
  const std::vector<double>& samples() const { return samples_; }
  int64_t seen() const { return static_cast<int64_t>(seen_); }
  double max() const { return max_; }

 private:
  size_t cap_;
  uint64_t seen_ = 0;
  double max_ = 0;
  std::vector<double> samples_;
  std::mt19937_64 rng_{12345};
};

// What the runner sees of a call, whichever RPC it is.
class LoadCallBase {
 public:
  virtual ~LoadCallBase() = default;
  virtual void Start() = 0;
  // The run's end: cancels the call; it is then not counted as an error.
  virtual void Cancel() = 0;

  int64_t chunks = 0, frames = 0, bytes = 0;
  double ttff_ms = -1;
  std::vector<double> lateness_ms;
  std::vector<uint32_t> lateness_window;  // with window_s: each sample's window
  std::atomic<bool> cut_off{false};
  std::atomic<bool> self_cancelled{false};
  Clock::time_point start;
};

class Runner;

// One call of either RPC; R is the callback reactor it is.
template <class R>
class LoadCall final : public R, public LoadCallBase {
 public:
  LoadCall(Runner* runner, lipcart::v1::Animator::Stub* stub, Clock::time_point deadline);
  void Start() override;
  void Cancel() override {
    cut_off = true;
    ctx_.TryCancel();
  }
  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) /* bidi only */;
  void OnDone(const grpc::Status& status) override;

 private:
  void ScheduleRead(Clock::duration delay);
  // A timer action or the read loop's end is over; the last one releases the hold.
  void TimerUserDone();

  Runner* runner_;
  grpc::ClientContext ctx_;
  FrameChunk chunk_;
  bool uses_timers_ = false;
  std::mutex timer_mu_;
  int timer_users_ = 0;  // the read loop (while it may delay reads) + pending cancel timer
};

class Runner {
 public:
  Runner(const LoadOptions& o, std::vector<std::unique_ptr<lipcart::v1::Animator::Stub>> stubs)
      : o_(o),
        stubs_(std::move(stubs)),
        ttff_(o.max_samples),
        lateness_(o.max_samples),
        failed_(o.max_samples) {
    ToProto(o.phones.empty() ? HelloWorld() : o.phones, request_.mutable_phones());
    AnimateOptions ao;
    ao.model = o.model;
    ao.encoding = o.int16 ? Encoding::kInt16 : Encoding::kFloat32;
    ao.pacing = o.paced ? Pacing::kRealtime : Pacing::kAsFastAsPossible;
    ao.frames_per_chunk = o.frames_per_chunk != 0 ? o.frames_per_chunk : (o.paced ? 1 : 0);
    ao.output_rate = o.rate;
    ToProto(ao, request_.mutable_options());
    *stream_request_.mutable_options() = request_.options();
    *stream_request_.mutable_phones() = request_.phones();
    const auto& last = request_.phones(request_.phones_size() - 1);
    utterance_ = std::chrono::nanoseconds(last.ticks().end() * 100);
    if (o.window_s > 0) {
      const size_t n = std::min(kMaxWindows, static_cast<size_t>(o.duration_s / o.window_s) + 2);
      windows_.assign(n, Reservoir(std::max<size_t>(o.max_samples / n, 10'000)));
    }
  }

  LoadReport Run() {
    start_ = Clock::now();
    end_ = start_ + std::chrono::microseconds(static_cast<int64_t>(o_.duration_s * 1e6));
    if (o_.ramp_s > 0) {
      // This is the caller's thread, not a reaction, so it may sleep between starts.
      const auto ramp = std::chrono::duration<double>(o_.ramp_s);
      for (int i = 0; i < o_.concurrency; ++i) {
        std::this_thread::sleep_until(
            start_ + std::chrono::duration_cast<Clock::duration>(ramp * i / o_.concurrency));
        LoadCallBase* call = nullptr;
        {
          std::lock_guard<std::mutex> lock(mu_);
          if (Clock::now() >= end_ || !MayStartLocked()) break;
          call = NewCallLocked(i);
        }
        call->Start();
      }
    } else {
      std::vector<LoadCallBase*> first;
      {
        std::lock_guard<std::mutex> lock(mu_);
        for (int i = 0; i < o_.concurrency && MayStartLocked(); ++i) {
          first.push_back(NewCallLocked(i));
        }
      }
      for (LoadCallBase* c : first) c->Start();
    }
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_until(lock, end_, [&] { return active_.empty(); });
    stopping_ = true;
    for (LoadCallBase* c : active_) c->Cancel();
    lock.unlock();
    timers_.FlushAll();  // delayed reads run now, see the cancelled call, and end
    lock.lock();
    // Cancellation always ends a call, so this wait is short. It also waits until every call
    // object is deleted: one still being destroyed on a gRPC thread while the process exits
    // would race gRPC's own teardown.
    cv_.wait(lock, [&] { return active_.empty() && live_ == 0; });
    lock.unlock();
    timers_.Stop();
    return Finalize();
  }

  // Merges a finished call and starts the slot's next one (non-blocking).
  void Done(LoadCallBase* call, const grpc::Status& status) {
    LoadCallBase* next = nullptr;
    const double total_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - call->start).count();
    std::unique_lock<std::mutex> lock(mu_);
    active_.erase(call);
    report_.chunks += call->chunks;
    report_.frames += call->frames;
    report_.bytes += call->bytes;
    if (call->ttff_ms >= 0) ttff_.Add(call->ttff_ms);
    for (size_t i = 0; i < call->lateness_ms.size(); ++i) {
      lateness_.Add(call->lateness_ms[i]);
      if (!windows_.empty()) windows_[call->lateness_window[i]].Add(call->lateness_ms[i]);
    }
    if (status.ok()) {
      ++report_.calls_ok;
    } else if (call->self_cancelled) {
      ++report_.calls_cancelled;
    } else if (!call->cut_off) {
      ++report_.errors[CodeName(static_cast<Code>(status.error_code()))];
      failed_.Add(total_ms);
    }
    if (!stopping_ && Clock::now() < end_ && MayStartLocked()) next = NewCallLocked(next_slot_++);
    if (active_.empty()) cv_.notify_all();
    lock.unlock();
    // Started outside the lock in case gRPC runs a reaction inline.
    if (next) next->Start();
  }

  // After a call's `delete this`: the last thing a call does with the runner.
  void Released() {
    std::lock_guard<std::mutex> lock(mu_);
    if (--live_ == 0) cv_.notify_all();
  }

  // The window of an arrival at `t`.
  uint32_t WindowOf(Clock::time_point t) const {
    const double s = std::chrono::duration<double>(t - start_).count() / o_.window_s;
    return static_cast<uint32_t>(std::clamp<double>(s, 0, windows_.size() - 1));
  }

  const LoadOptions& options() const { return o_; }
  const lipcart::v1::AnimateRequest& request() const { return request_; }
  const AnimateStreamRequest& stream_request() const { return stream_request_; }
  TimerThread& timers() { return timers_; }

 private:
  bool MayStartLocked() const { return o_.max_calls <= 0 || report_.calls_started < o_.max_calls; }

  LoadCallBase* NewCallLocked(int slot) {
    // Paced calls last the utterance; give them that plus slack, fast ones a fixed 30 s.
    Clock::duration limit =
        o_.paced
            ? std::chrono::duration_cast<Clock::duration>(utterance_ + std::chrono::seconds(10))
            : std::chrono::seconds(30);
    if (o_.deadline_s > 0) {
      limit =
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o_.deadline_s));
    }
    const auto deadline = Clock::now() + limit;
    auto* stub = stubs_[slot % stubs_.size()].get();
    LoadCallBase* call = nullptr;
    if (o_.stream) {
      call = new LoadCall<BidiReactor>(this, stub, deadline);
    } else {
      call = new LoadCall<ReadReactor>(this, stub, deadline);
    }
    active_.insert(call);
    ++live_;
    ++report_.calls_started;
    return call;
  }

  LoadReport Finalize() {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    report_.elapsed_s = elapsed;
    report_.concurrency = o_.concurrency;
    report_.ramp_s = o_.ramp_s;
    report_.paced = o_.paced;
    report_.frames_per_s = elapsed > 0 ? static_cast<double>(report_.frames) / elapsed : 0;
    report_.mb_per_s = elapsed > 0 ? static_cast<double>(report_.bytes) / elapsed / 1e6 : 0;
    report_.ttff_p50_ms = Percentile(ttff_.samples(), 50);
    report_.ttff_p95_ms = Percentile(ttff_.samples(), 95);
    report_.ttff_p99_ms = Percentile(ttff_.samples(), 99);
    report_.lateness_p50_ms = Percentile(lateness_.samples(), 50);
    report_.lateness_p99_ms = Percentile(lateness_.samples(), 99);
    report_.lateness_max_ms = lateness_.max();
    report_.failed_p50_ms = Percentile(failed_.samples(), 50);
    report_.failed_p99_ms = Percentile(failed_.samples(), 99);
    report_.failed_max_ms = failed_.max();
    // Windows up to the run's end only (the last ones may be empty).
    const size_t used =
        windows_.empty() ? 0 : std::min(windows_.size(), WindowOf(Clock::now()) + size_t{1});
    for (size_t w = 0; w < used; ++w) {
      LatenessWindow lw;
      lw.start_s = static_cast<double>(w) * o_.window_s;
      lw.frames = windows_[w].seen();
      lw.p50_ms = Percentile(windows_[w].samples(), 50);
      lw.p99_ms = Percentile(windows_[w].samples(), 99);
      lw.max_ms = windows_[w].max();
      report_.windows.push_back(lw);
    }
    return report_;
  }

  const LoadOptions o_;
  std::vector<std::unique_ptr<lipcart::v1::Animator::Stub>> stubs_;
  lipcart::v1::AnimateRequest request_;
  AnimateStreamRequest stream_request_;
  std::chrono::nanoseconds utterance_{0};
  Clock::time_point start_, end_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::set<LoadCallBase*> active_;
  int live_ = 0;  // call objects not yet deleted (active_ loses them just before)
  bool stopping_ = false;
  int next_slot_ = 0;
  LoadReport report_;
  Reservoir ttff_, lateness_, failed_;
  std::vector<Reservoir> windows_;
  TimerThread timers_;
};

template <class R>
LoadCall<R>::LoadCall(Runner* runner, lipcart::v1::Animator::Stub* stub, Clock::time_point deadline)
    : runner_(runner) {
  ctx_.set_deadline(std::chrono::system_clock::now() + (deadline - Clock::now()));
  start = Clock::now();
  if constexpr (std::is_same_v<R, BidiReactor>) {
    stub->async()->AnimateStream(&ctx_, this);
  } else {
    stub->async()->Animate(&ctx_, &runner->request(), this);
  }
}

template <class R>
void LoadCall<R>::Start() {
  const LoadOptions& o = runner_->options();
  if (o.read_fraction > 0) ++timer_users_;
  if (o.cancel_after_s > 0) ++timer_users_;
  uses_timers_ = timer_users_ > 0;
  // Holds must be added before StartCall; the one hold is released by TimerUserDone.
  if (uses_timers_) this->AddHold();
  if constexpr (std::is_same_v<R, BidiReactor>) {
    if (o.half_close == HalfClose::kBeforeAnyMessage) {
      this->StartWritesDone();
    } else {
      this->StartWrite(&runner_->stream_request());
    }
  }
  this->StartRead(&chunk_);
  this->StartCall();
  if (o.cancel_after_s > 0) {
    runner_->timers().At(start + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(o.cancel_after_s)),
                         [this] {
                           if (!cut_off) {
                             self_cancelled = true;
                             ctx_.TryCancel();
                           }
                           TimerUserDone();
                         });
  }
}

template <class R>
void LoadCall<R>::OnWriteDone(bool ok) {
  if constexpr (std::is_same_v<R, BidiReactor>) {
    if (ok && runner_->options().half_close == HalfClose::kAfterPhones) this->StartWritesDone();
  }
}

template <class R>
void LoadCall<R>::OnReadDone(bool ok) {
  const LoadOptions& o = runner_->options();
  if (!ok) {  // OnDone follows with the status
    if (o.read_fraction > 0) TimerUserDone();
    return;
  }
  const auto now = Clock::now();
  const double since_start_ms = std::chrono::duration<double, std::milli>(now - start).count();
  if (chunks == 0) ttff_ms = since_start_ms;
  ++chunks;
  frames += chunk_.frame_count();
  bytes += static_cast<int64_t>(chunk_.ByteSizeLong());
  if (o.paced) {
    const uint32_t window = o.window_s > 0 ? runner_->WindowOf(now) : 0;
    for (uint32_t i = 0; i < chunk_.frame_count(); ++i) {
      const double due_ms = o.rate.FrameSeconds(chunk_.first_frame() + i) * 1e3;
      lateness_ms.push_back(std::max(0.0, since_start_ms - due_ms));
      if (o.window_s > 0) lateness_window.push_back(window);
    }
  }
  if (o.stop_reading_after > 0 && chunks >= o.stop_reading_after) {
    // No more reads: OnDone comes with the status once the call ends some other way.
    if (o.read_fraction > 0) TimerUserDone();
    return;
  }
  if (o.read_fraction > 0) {
    const double seconds = chunk_.frame_count() / (o.rate.hz() * o.read_fraction);
    return ScheduleRead(
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)));
  }
  this->StartRead(&chunk_);
}

template <class R>
void LoadCall<R>::ScheduleRead(Clock::duration delay) {
  // The hold keeps the call alive until this read has started and come back not ok. After
  // the run's end the timer thread runs it at once; the read then fails and the loop ends.
  runner_->timers().At(Clock::now() + delay, [this] { this->StartRead(&chunk_); });
}

template <class R>
void LoadCall<R>::TimerUserDone() {
  bool release = false;
  {
    std::lock_guard<std::mutex> lock(timer_mu_);
    release = --timer_users_ == 0;
  }
  // May run OnDone (and delete this) inline: nothing touches `this` after it.
  if (release) this->RemoveHold();
}

template <class R>
void LoadCall<R>::OnDone(const grpc::Status& status) {
  Runner* runner = runner_;
  runner->Done(this, status);
  delete this;
  runner->Released();
}

}  // namespace

Result<LoadReport> RunLoad(const LoadOptions& o) {
  if (o.concurrency < 1 || o.concurrency > kMaxLoadConcurrency) {
    return Status(Code::kInvalidArgument,
                  "concurrency must be in 1.." + std::to_string(kMaxLoadConcurrency));
  }
  if (!(o.duration_s > 0 && o.duration_s <= kMaxLoadDurationS)) {
    return Status(Code::kInvalidArgument, "duration must be in (0, 3600] s");
  }
  if (!o.rate.valid()) return Status(Code::kInvalidArgument, "invalid rate");
  if (!(o.ramp_s >= 0 && o.ramp_s <= o.duration_s)) {
    return Status(Code::kInvalidArgument, "ramp must be in [0, duration] s");
  }
  if (!(o.read_fraction >= 0 && o.read_fraction <= 1)) {
    return Status(Code::kInvalidArgument, "read fraction must be in (0, 1], or 0 for full speed");
  }
  if (o.stop_reading_after < 0 || o.max_calls < 0) {
    return Status(Code::kInvalidArgument, "stop-reading-after and max-calls must be >= 0");
  }
  if (!(o.cancel_after_s >= 0 && o.cancel_after_s <= kMaxLoadDurationS) ||
      !(o.deadline_s >= 0 && o.deadline_s <= kMaxLoadDurationS)) {
    return Status(Code::kInvalidArgument, "cancel-after and deadline must be in [0, 3600] s");
  }
  if (!(o.window_s >= 0) || (o.window_s > 0 && o.duration_s / o.window_s > kMaxWindows)) {
    return Status(Code::kInvalidArgument, "window must be >= 0 and give at most 3600 windows");
  }
  if (!o.allow_remote && !IsLoopbackAddress(o.server)) {
    return Status(Code::kPermissionDenied, "'" + o.server +
                                               "' is not a loopback address; pass "
                                               "--allow-remote to load a remote server");
  }
  for (const auto& p : o.phones) {
    if (p.end <= p.start) return Status(Code::kInvalidArgument, "phone '" + p.name + "' is empty");
  }
  const int channels = o.channels > 0 ? o.channels : std::clamp((o.concurrency + 99) / 100, 1, 16);
  std::vector<std::unique_ptr<lipcart::v1::Animator::Stub>> stubs;
  std::vector<std::shared_ptr<grpc::Channel>> channels_for_connect;
  for (int i = 0; i < channels; ++i) {
    grpc::ChannelArguments args;
    // A distinct argument per channel gives each its own TCP connection.
    args.SetInt("lipcart.load_channel", i);
    args.SetMaxReceiveMessageSize(16 << 20);
    auto channel = CreateChannel(o.server, o.connection, args);
    if (!channel.ok()) return channel.status();
    stubs.push_back(lipcart::v1::Animator::NewStub(*channel));
    if (o.connect_first) channels_for_connect.push_back(*channel);
  }
  if (o.connect_first) {
    const auto deadline = std::chrono::system_clock::now() + std::chrono::seconds(5);
    // A channel that does not connect in time is not an error here: its calls then fail
    // (UNAVAILABLE) and are counted.
    for (auto& channel : channels_for_connect) (void)channel->WaitForConnected(deadline);
  }
  Runner runner(o, std::move(stubs));
  return runner.Run();
}

}  // namespace lipcart::client
