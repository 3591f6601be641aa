// RunLoad: `concurrency` slots, each running one Animate call at a time on the callback API
// and starting the next from OnDone (which does not block) until the run's end, when the
// calls still open are cancelled. Samples are gathered per call and merged once per call,
// so the shared lock is taken once per call, not once per frame.
#include "load.h"

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "../src/convert.h"
#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::client {
namespace {

using Clock = std::chrono::steady_clock;
using lipcart::v1::FrameChunk;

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
  explicit Reservoir(size_t cap) : cap_(cap) {}
  void Add(double x) {
    ++seen_;
    if (samples_.size() < cap_) {
      samples_.push_back(x);
    } else {
      const uint64_t j = std::uniform_int_distribution<uint64_t>(0, seen_ - 1)(rng_);
      if (j < cap_) samples_[j] = x;
    }
  }
  const std::vector<double>& samples() const { return samples_; }

 private:
  size_t cap_;
  uint64_t seen_ = 0;
  std::vector<double> samples_;
  std::mt19937_64 rng_{12345};
};

class Runner;

class LoadCall final : public grpc::ClientReadReactor<FrameChunk> {
 public:
  LoadCall(Runner* runner, lipcart::v1::Animator::Stub* stub,
           const lipcart::v1::AnimateRequest& request, Clock::time_point deadline);
  void Start();
  void OnReadDone(bool ok) override;
  void OnDone(const grpc::Status& status) override;
  void Cancel() {
    cut_off_ = true;
    ctx_.TryCancel();
  }

  int64_t chunks = 0, frames = 0, bytes = 0;
  double ttff_ms = -1;
  std::vector<double> lateness_ms;

 private:
  Runner* runner_;
  grpc::ClientContext ctx_;
  FrameChunk chunk_;
  Clock::time_point start_;
  std::atomic<bool> cut_off_{false};
  friend class Runner;
};

class Runner {
 public:
  Runner(const LoadOptions& o, std::vector<std::unique_ptr<lipcart::v1::Animator::Stub>> stubs)
      : o_(o), stubs_(std::move(stubs)), ttff_(o.max_samples), lateness_(o.max_samples) {
    ToProto(o.phones.empty() ? HelloWorld() : o.phones, request_.mutable_phones());
    AnimateOptions ao;
    ao.model = o.model;
    ao.encoding = o.int16 ? Encoding::kInt16 : Encoding::kFloat32;
    ao.pacing = o.paced ? Pacing::kRealtime : Pacing::kAsFastAsPossible;
    ao.frames_per_chunk = o.frames_per_chunk != 0 ? o.frames_per_chunk : (o.paced ? 1 : 0);
    ao.output_rate = o.rate;
    ToProto(ao, request_.mutable_options());
    const auto& last = request_.phones(request_.phones_size() - 1);
    utterance_ = std::chrono::nanoseconds(last.ticks().end() * 100);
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
        LoadCall* call = nullptr;
        {
          std::lock_guard<std::mutex> lock(mu_);
          if (Clock::now() >= end_) break;
          call = NewCallLocked(i);
        }
        call->Start();
      }
    } else {
      std::vector<LoadCall*> first;
      {
        std::lock_guard<std::mutex> lock(mu_);
        for (int i = 0; i < o_.concurrency; ++i) first.push_back(NewCallLocked(i));
      }
      for (LoadCall* c : first) c->Start();
    }
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_until(lock, end_, [&] { return active_.empty(); });
    stopping_ = true;
    for (LoadCall* c : active_) c->Cancel();
    // Cancellation always ends a call, so this wait is short. It also waits until every call
    // object is deleted: one still being destroyed on a gRPC thread while the process exits
    // would race gRPC's own teardown.
    cv_.wait(lock, [&] { return active_.empty() && live_ == 0; });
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
    return report_;
  }

  // Merges a finished call and starts the slot's next one (non-blocking).
  void Done(LoadCall* call, const grpc::Status& status) {
    LoadCall* next = nullptr;
    std::unique_lock<std::mutex> lock(mu_);
    active_.erase(call);
    report_.chunks += call->chunks;
    report_.frames += call->frames;
    report_.bytes += call->bytes;
    if (call->ttff_ms >= 0) ttff_.Add(call->ttff_ms);
    for (double l : call->lateness_ms) lateness_.Add(l);
    if (status.ok()) {
      ++report_.calls_ok;
    } else if (!call->cut_off_) {
      ++report_.errors[CodeName(static_cast<Code>(status.error_code()))];
    }
    if (!stopping_ && Clock::now() < end_) next = NewCallLocked(next_slot_++);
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

  const LoadOptions& options() const { return o_; }

 private:
  LoadCall* NewCallLocked(int slot) {
    // Paced calls last the utterance; give them that plus slack, fast ones a fixed 30 s.
    const auto deadline = Clock::now() + (o_.paced ? utterance_ + std::chrono::seconds(10)
                                                   : std::chrono::seconds(30));
    auto* call = new LoadCall(this, stubs_[slot % stubs_.size()].get(), request_, deadline);
    active_.insert(call);
    ++live_;
    ++report_.calls_started;
    return call;
  }

  const LoadOptions o_;
  std::vector<std::unique_ptr<lipcart::v1::Animator::Stub>> stubs_;
  lipcart::v1::AnimateRequest request_;
  std::chrono::nanoseconds utterance_{0};
  Clock::time_point start_, end_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::set<LoadCall*> active_;
  int live_ = 0;  // call objects not yet deleted (active_ loses them just before)
  bool stopping_ = false;
  int next_slot_ = 0;
  LoadReport report_;
  Reservoir ttff_, lateness_;
};

LoadCall::LoadCall(Runner* runner, lipcart::v1::Animator::Stub* stub,
                   const lipcart::v1::AnimateRequest& request, Clock::time_point deadline)
    : runner_(runner) {
  ctx_.set_deadline(std::chrono::system_clock::now() + (deadline - Clock::now()));
  start_ = Clock::now();
  stub->async()->Animate(&ctx_, &request, this);
}

void LoadCall::Start() {
  StartRead(&chunk_);
  StartCall();
}

void LoadCall::OnReadDone(bool ok) {
  if (!ok) return;  // OnDone follows with the status
  const auto now = Clock::now();
  const double since_start_ms = std::chrono::duration<double, std::milli>(now - start_).count();
  if (chunks == 0) ttff_ms = since_start_ms;
  ++chunks;
  frames += chunk_.frame_count();
  bytes += static_cast<int64_t>(chunk_.ByteSizeLong());
  if (runner_->options().paced) {
    const FrameRate& r = runner_->options().rate;
    for (uint32_t i = 0; i < chunk_.frame_count(); ++i) {
      const double due_ms = r.FrameSeconds(chunk_.first_frame() + i) * 1e3;
      lateness_ms.push_back(std::max(0.0, since_start_ms - due_ms));
    }
  }
  StartRead(&chunk_);
}

void LoadCall::OnDone(const grpc::Status& status) {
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
  for (int i = 0; i < channels; ++i) {
    grpc::ChannelArguments args;
    // A distinct argument per channel gives each its own TCP connection.
    args.SetInt("lipcart.load_channel", i);
    args.SetMaxReceiveMessageSize(16 << 20);
    stubs.push_back(lipcart::v1::Animator::NewStub(
        grpc::CreateCustomChannel(o.server, grpc::InsecureChannelCredentials(), args)));
  }
  Runner runner(o, std::move(stubs));
  return runner.Run();
}

}  // namespace lipcart::client
