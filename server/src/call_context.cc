#include "lipcart/server/call_context.h"

#include <algorithm>
#include <string>

namespace lipcart::server {

namespace {
std::atomic<int> alive_slots{0};
}  // namespace

int StreamSlot::Alive() { return alive_slots.load(); }

StreamSlot::StreamSlot(ServiceContext* ctx) : ctx_(ctx) {
  alive_slots.fetch_add(1);
  // A read, not a reservation, and only at the start: calls that are open when the count
  // reaches the cap can still finish into it, so it can overshoot by up to
  // max_concurrent_streams (refused calls are in neither count; they are deleted at once).
  if (ctx_->finishing_streams.load() >= ctx_->max_finishing_streams) {
    refused_for_finishing_ = true;
    return;
  }
  // Reserve first, then check: two racing calls can never both take the last slot.
  const int before = ctx_->active_streams.fetch_add(1);
  acquired_ = before < ctx_->max_concurrent_streams;
  if (!acquired_) {
    ctx_->active_streams.fetch_sub(1);
    return;
  }
  ctx_->metrics->StreamStarted();
}

StreamSlot::~StreamSlot() {
  Release();
  if (finishing_) {
    ctx_->finishing_streams.fetch_sub(1);
    ctx_->metrics->FinishingStreamDeleted();
  }
  alive_slots.fetch_sub(1);
}

void StreamSlot::Release() {
  if (!acquired_) return;
  acquired_ = false;
  finishing_ = true;
  ctx_->finishing_streams.fetch_add(1);
  ctx_->active_streams.fetch_sub(1);
  ctx_->metrics->StreamEnded();
}

grpc::Status StreamSlot::RefusalStatus() const {
  if (refused_for_finishing_) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        "the server is at its limit of " +
                            std::to_string(ctx_->max_finishing_streams) +
                            " finished streams whose clients have not yet taken their last "
                            "chunk and status; retry later");
  }
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      "the server is at its limit of " +
                          std::to_string(ctx_->max_concurrent_streams) +
                          " concurrent streams; retry later");
}

grpc::StatusCode CountedCode(const CallEnd& end) {
  if (!end.cancelled) return end.finished;
  const auto timeout = std::max(end.deadline - end.accepted, std::chrono::system_clock::duration{});
  const auto slack =
      kDeadlineSlack + std::chrono::duration_cast<std::chrono::system_clock::duration>(
                           timeout * kDeadlineRoundingFraction);
  // A deadline of "never" is time_point::max(): subtracting from it cannot overflow.
  return end.deadline - slack <= end.now ? grpc::StatusCode::DEADLINE_EXCEEDED
                                         : grpc::StatusCode::CANCELLED;
}

grpc::Status EndedStatus(const grpc::ServerContextBase& call) {
  if (call.deadline() <= std::chrono::system_clock::now()) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "deadline exceeded");
  }
  return grpc::Status::CANCELLED;
}

bool CallEnded(const grpc::ServerContextBase& call) {
  return call.IsCancelled() || call.deadline() <= std::chrono::system_clock::now();
}

void CallCounter::Finished(const grpc::Status& status, bool refusal) {
  finished_ = status.error_code();
  refused_ = refusal;
  if (refused_) metrics_->CallFinished(grpc::StatusCode::RESOURCE_EXHAUSTED);
}

void CallCounter::Count() const {
  if (refused_) return;  // counted by Finished
  CallEnd end;
  end.finished = finished_;
  end.cancelled = call_->IsCancelled();
  end.accepted = accepted_;
  end.deadline = call_->deadline();
  end.now = std::chrono::system_clock::now();
  metrics_->CallFinished(CountedCode(end));
}

FramePump::FramePump(ServiceContext* ctx, CallConfig config,
                     std::unique_ptr<SynthesisStream> stream, Clock::time_point call_start)
    : ctx_(ctx),
      config_(std::move(config)),
      stream_(std::move(stream)),
      encoder_(config_.encoding, config_.frames_per_chunk, stream_->frame_dims(), stream_->rate()),
      start_(call_start) {}

bool FramePump::HasChunk() const {
  if (last_built_) return false;
  return stream_->FramesReady() > 0 || stream_->done();
}

FramePump::Clock::duration FramePump::BuildChunk() {
  const uint32_t frames = encoder_.Fill(stream_.get());
  last_built_ = encoder_.chunk().last();
  if (!config_.realtime || frames == 0) {
    due_ = Clock::now();
    return Clock::duration::zero();
  }
  // Frame n is due n / rate after the call started. A chunk goes when its first frame is due:
  // no frame then waits past its time, and the chunk's later frames are the renderer's
  // look-ahead (at most frames_per_chunk - 1 frames early).
  const int64_t first_frame = encoder_.chunk().first_frame();
  due_ = start_ + std::chrono::duration_cast<Clock::duration>(
                      std::chrono::duration<double>(stream_->rate().FrameSeconds(first_frame)));
  const auto now = Clock::now();
  return due_ > now ? due_ - now : Clock::duration::zero();
}

void FramePump::OnWrite() {
  const auto now = Clock::now();
  const uint32_t frames = encoder_.chunk().frame_count();
  ctx_->metrics->FramesSent(frames);
  if (!first_written_ && frames > 0) {
    first_written_ = true;
    ctx_->metrics->TimeToFirstFrame(std::chrono::duration<double>(now - start_).count());
  }
  if (config_.realtime && frames > 0) {
    ctx_->metrics->Lateness(std::max(0.0, std::chrono::duration<double>(now - due_).count()));
  }
}

std::chrono::system_clock::time_point FramePump::AlarmDeadline(Clock::duration delay) {
  return std::chrono::system_clock::now() +
         std::chrono::duration_cast<std::chrono::system_clock::duration>(delay);
}

}  // namespace lipcart::server
