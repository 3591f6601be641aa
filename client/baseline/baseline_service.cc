// The baseline's reactors. Each chunk is built from a template of constant values, so the
// per-chunk cost is copying floats and gRPC's own work: that is what the ratio is against.
#include "baseline_service.h"

#include <grpcpp/alarm.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include <chrono>
#include <cmath>
#include <mutex>

#include "lipcart/timing.h"

namespace lipcart::client {
namespace {

using lipcart::v1::FrameChunk;
using Clock = std::chrono::steady_clock;

// What a call's chunks look like, from its options.
struct Shape {
  FrameRate rate;
  uint32_t frames_per_chunk = 30;
  uint32_t values_per_frame = 174;
  bool int16 = false;
  float fill = 1.0f;
};

grpc::Status ShapeFromOptions(const lipcart::v1::AnimateOptions& o, const BaselineOptions& b,
                              Shape* shape) {
  shape->fill = b.fill_value;
  shape->frames_per_chunk =
      o.frames_per_chunk() == 0 ? b.default_frames_per_chunk : o.frames_per_chunk();
  if (shape->frames_per_chunk > 1000) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "options.frames_per_chunk: at most 1000"};
  }
  shape->values_per_frame =
      o.markers_size() > 0 ? 3 * static_cast<uint32_t>(o.markers_size()) : b.values_per_frame;
  if (o.has_output_rate()) {
    shape->rate = {o.output_rate().num(), o.output_rate().den()};
    if (!shape->rate.valid()) {
      return {grpc::StatusCode::INVALID_ARGUMENT, "options.output_rate: invalid"};
    }
  }
  shape->int16 = o.encoding() == lipcart::v1::ENCODING_INT16;
  return grpc::Status::OK;
}

// Adds the phones' end to *end; checks only what the frame count needs.
grpc::Status AddPhones(const google::protobuf::RepeatedPtrField<lipcart::v1::Phone>& phones,
                       Ticks* end) {
  for (int i = 0; i < phones.size(); ++i) {
    const auto& p = phones[i];
    Ticks e = 0;
    if (p.has_ticks()) {
      e = p.ticks().end();
    } else if (p.has_seconds() && std::isfinite(p.seconds().end())) {
      e = std::llround(p.seconds().end() * kTicksPerSecond);
    } else {
      return {grpc::StatusCode::INVALID_ARGUMENT,
              "phones[" + std::to_string(i) + "]: no finite span"};
    }
    if (e < *end || e > 1'000'000'000'000) {
      return {grpc::StatusCode::INVALID_ARGUMENT,
              "phones[" + std::to_string(i) + "]: end out of order or range"};
    }
    *end = e;
  }
  return grpc::Status::OK;
}

void FillChunk(const Shape& s, int64_t first, int64_t total, FrameChunk* c) {
  const auto count = static_cast<uint32_t>(std::min<int64_t>(s.frames_per_chunk, total - first));
  c->set_first_frame(first);
  c->set_first_frame_seconds(s.rate.FrameSeconds(first));
  c->set_frame_count(count);
  c->set_values_per_frame(s.values_per_frame);
  const size_t n = static_cast<size_t>(count) * s.values_per_frame;
  if (s.int16) {
    // Constant columns quantize to q = 0 with offset = the value and scale = 0.
    c->mutable_int16_values()->assign(2 * n, '\0');
    c->mutable_scale()->Resize(static_cast<int>(s.values_per_frame), 0.0f);
    c->mutable_offset()->Resize(static_cast<int>(s.values_per_frame), s.fill);
  } else {
    c->mutable_values()->Resize(static_cast<int>(n), s.fill);
  }
  const bool last = first + count >= total;
  c->set_last(last);
  c->set_total_frames(last ? total : 0);
}

class AnimateWriter final : public grpc::ServerWriteReactor<FrameChunk> {
 public:
  AnimateWriter(Shape shape, int64_t total, bool paced)
      : shape_(shape), total_(total), paced_(paced), start_(Clock::now()) {
    NextWrite();
  }
  void OnWriteDone(bool ok) override {
    if (!ok) return Finish({grpc::StatusCode::CANCELLED, "write failed"});
    NextWrite();
  }
  void OnCancel() override { alarm_.Cancel(); }
  void OnDone() override { delete this; }

 private:
  void NextWrite() {
    if (next_ >= total_) return Finish(grpc::Status::OK);
    chunk_.Clear();
    FillChunk(shape_, next_, total_, &chunk_);
    next_ += chunk_.frame_count();
    if (!paced_) return StartWrite(&chunk_);
    // As in the server: a chunk goes when its first frame is due, frame n at n / rate.
    const int64_t first = chunk_.first_frame();
    const auto due = start_ + std::chrono::nanoseconds(first * shape_.rate.den * 1'000'000'000 /
                                                       shape_.rate.num);
    if (due <= Clock::now()) return StartWrite(&chunk_);
    const auto wall = std::chrono::system_clock::now() + (due - Clock::now());
    alarm_.Set(wall, [this](bool fired) {
      if (fired) {
        StartWrite(&chunk_);
      } else {
        Finish({grpc::StatusCode::CANCELLED, "cancelled"});
      }
    });
  }

  const Shape shape_;
  const int64_t total_;
  const bool paced_;
  const Clock::time_point start_;
  int64_t next_ = 0;
  FrameChunk chunk_;
  grpc::Alarm alarm_;
};

class StreamChunker final
    : public grpc::ServerBidiReactor<lipcart::v1::AnimateStreamRequest, FrameChunk> {
 public:
  explicit StreamChunker(const BaselineOptions& options) : options_(options) {
    StartRead(&request_);
  }
  void OnReadDone(bool ok) override {
    std::lock_guard<std::mutex> lock(mu_);
    if (finished_) return;
    if (ok) {
      grpc::Status st;
      if (first_) st = ShapeFromOptions(request_.options(), options_, &shape_);
      first_ = false;
      if (st.ok()) st = AddPhones(request_.phones(), &end_);
      if (!st.ok()) return FinishLocked(st);
      if (end_ > 0) ready_ = shape_.rate.LastFrameAtOrBefore(end_);
      StartRead(&request_);
    } else {
      input_done_ = true;
      if (end_ == 0) {
        return FinishLocked({grpc::StatusCode::INVALID_ARGUMENT, "phones: empty"});
      }
      total_ = ready_ = shape_.rate.FramesCovering(end_);
    }
    MaybeWriteLocked();
  }
  void OnWriteDone(bool ok) override {
    std::lock_guard<std::mutex> lock(mu_);
    writing_ = false;
    if (!ok) return FinishLocked({grpc::StatusCode::CANCELLED, "write failed"});
    MaybeWriteLocked();
  }
  void OnDone() override { delete this; }

 private:
  void FinishLocked(const grpc::Status& st) {
    if (finished_ || writing_) return;
    finished_ = true;
    Finish(st);
  }
  void MaybeWriteLocked() {
    if (writing_ || finished_) return;
    if (next_ < ready_) {
      chunk_.Clear();
      // Before half-close the total is unknown; cap the chunk at the ready frames.
      FillChunk(shape_, next_, input_done_ ? total_ : ready_, &chunk_);
      if (!input_done_) {
        chunk_.set_last(false);
        chunk_.set_total_frames(0);
      }
      next_ += chunk_.frame_count();
      writing_ = true;
      StartWrite(&chunk_);
    } else if (input_done_) {
      FinishLocked(grpc::Status::OK);
    }
  }

  const BaselineOptions options_;
  std::mutex mu_;
  lipcart::v1::AnimateStreamRequest request_;
  FrameChunk chunk_;
  Shape shape_;
  bool first_ = true, input_done_ = false, writing_ = false, finished_ = false;
  Ticks end_ = 0;
  int64_t ready_ = 0, total_ = 0, next_ = 0;
};

}  // namespace

BaselineService::BaselineService(BaselineOptions options) : options_(options) {}

grpc::ServerUnaryReactor* BaselineService::GetModelInfo(
    grpc::CallbackServerContext* ctx, const lipcart::v1::GetModelInfoRequest* request,
    lipcart::v1::ModelInfo* reply) {
  auto* reactor = ctx->DefaultReactor();
  if (!request->model().empty() && request->model() != "baseline") {
    reactor->Finish({grpc::StatusCode::NOT_FOUND, "model '" + request->model() + "'"});
    return reactor;
  }
  reply->set_name("baseline");
  reply->set_version("0");
  for (uint32_t m = 0; m < options_.values_per_frame / 3; ++m) {
    // Appending (not "m" + ...) avoids GCC 12's false -Wrestrict warning.
    std::string name = "m";
    name += std::to_string(m);
    reply->add_marker_names(std::move(name));
  }
  reply->set_values_per_frame(options_.values_per_frame);
  reply->mutable_frame_rate()->set_num(60000);
  reply->mutable_frame_rate()->set_den(1001);
  reply->set_is_default(true);
  reply->add_available_models("baseline");
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerWriteReactor<FrameChunk>* BaselineService::Animate(
    grpc::CallbackServerContext* ctx, const lipcart::v1::AnimateRequest* request) {
  Shape shape;
  Ticks end = 0;
  grpc::Status st = ShapeFromOptions(request->options(), options_, &shape);
  if (st.ok()) st = AddPhones(request->phones(), &end);
  if (st.ok() && request->phones_size() == 0) {
    st = {grpc::StatusCode::INVALID_ARGUMENT, "phones: empty"};
  }
  if (!st.ok()) {
    // A reactor that only reports the error.
    class Failed final : public grpc::ServerWriteReactor<FrameChunk> {
     public:
      explicit Failed(const grpc::Status& s) { Finish(s); }
      void OnDone() override { delete this; }
    };
    return new Failed(st);
  }
  const bool paced = request->options().pacing() == lipcart::v1::PACING_REALTIME;
  return new AnimateWriter(shape, shape.rate.FramesCovering(end), paced);
}

grpc::ServerBidiReactor<lipcart::v1::AnimateStreamRequest, FrameChunk>*
BaselineService::AnimateStream(grpc::CallbackServerContext* ctx) {
  return new StreamChunker(options_);
}

std::unique_ptr<BaselineServer> BaselineServer::Start(const BaselineServerOptions& options,
                                                      std::string* error) {
  std::unique_ptr<BaselineServer> s(new BaselineServer());
  s->service_ = std::make_unique<BaselineService>(options.service);
  // The standard health service (SERVING), so `lipcart-client health` works against it.
  grpc::EnableDefaultHealthCheckService(true);
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, grpc::InsecureServerCredentials(), &s->port_);
  builder.RegisterService(s->service_.get());
  s->server_ = builder.BuildAndStart();
  if (!s->server_ || s->port_ == 0) {
    if (error) *error = "cannot listen on " + options.listen;
    return nullptr;
  }
  return s;
}

void BaselineServer::Wait() { server_->Wait(); }

void BaselineServer::Shutdown() {
  if (server_) server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1));
}

BaselineServer::~BaselineServer() { Shutdown(); }

}  // namespace lipcart::client
