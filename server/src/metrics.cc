#include "lipcart/server/metrics.h"

#include <prometheus/client_metric.h>
#include <prometheus/collectable.h>
#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/metric_family.h>
#include <prometheus/registry.h>

#include <exception>
#include <vector>

#include "lipcart/server/heap_metrics.h"

namespace lipcart::server {

namespace {

const char* const kCodeNames[17] = {
    "OK",        "CANCELLED",      "UNKNOWN",           "INVALID_ARGUMENT",   "DEADLINE_EXCEEDED",
    "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
    "ABORTED",   "OUT_OF_RANGE",   "UNIMPLEMENTED",     "INTERNAL",           "UNAVAILABLE",
    "DATA_LOSS", "UNAUTHENTICATED"};

// Read at each scrape rather than kept up to date: nothing on the call path pays for it.
class HeapCollectable : public prometheus::Collectable {
 public:
  std::vector<prometheus::MetricFamily> Collect() const override {
    const HeapUsage heap = ReadHeapUsage();
    return {Gauge("lipcart_heap_in_use_bytes", "Bytes malloc has handed out and not had back",
                  heap.in_use_bytes),
            Gauge("lipcart_heap_free_bytes", "Bytes freed but kept by malloc for reuse",
                  heap.free_bytes)};
  }

 private:
  static prometheus::MetricFamily Gauge(const char* name, const char* help, uint64_t value) {
    prometheus::ClientMetric metric;
    metric.gauge.value = static_cast<double>(value);
    return {name, help, prometheus::MetricType::Gauge, {metric}};
  }
};

}  // namespace

Metrics::Metrics()
    : registry_(std::make_shared<prometheus::Registry>()),
      heap_(std::make_shared<HeapCollectable>()) {
  using prometheus::BuildCounter;
  using prometheus::BuildGauge;
  using prometheus::BuildHistogram;
  active_ = &BuildGauge()
                 .Name("lipcart_streams_active")
                 .Help("Streaming calls in progress")
                 .Register(*registry_)
                 .Add({});
  finishing_ = &BuildGauge()
                    .Name("lipcart_streams_finishing")
                    .Help(
                        "Finished streaming calls whose last chunk and status are still "
                        "queued to their client (capped by --max-finishing-streams)")
                    .Register(*registry_)
                    .Add({});
  total_ = &BuildCounter()
                .Name("lipcart_streams_total")
                .Help("Streaming calls started")
                .Register(*registry_)
                .Add({});
  frames_ = &BuildCounter()
                 .Name("lipcart_frames_sent_total")
                 .Help("Frames written to clients")
                 .Register(*registry_)
                 .Add({});
  const prometheus::Histogram::BucketBoundaries latency = {
      0.0001, 0.00025, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 1};
  first_frame_ = &BuildHistogram()
                      .Name("lipcart_time_to_first_frame_seconds")
                      .Help("From call start to the first chunk's write")
                      .Register(*registry_)
                      .Add({}, latency);
  lateness_ = &BuildHistogram()
                   .Name("lipcart_frame_lateness_seconds")
                   .Help("REALTIME: write time minus the due time of the chunk's first frame")
                   .Register(*registry_)
                   .Add({}, latency);
  finished_ = &BuildCounter()
                   .Name("lipcart_calls_finished_total")
                   .Help("Finished calls by gRPC status code")
                   .Register(*registry_);
  for (int c = 0; c < 17; ++c) by_code_[c] = &finished_->Add({{"code", kCodeNames[c]}});
}

Metrics::~Metrics() = default;

Status Metrics::Expose(const std::string& address) {
  try {
    exposer_ = std::make_unique<prometheus::Exposer>(address);
    exposer_->RegisterCollectable(registry_);
    // Under a sanitizer's allocator glibc's counts mean nothing: no figures beat wrong ones.
    if (kHeapUsageIsMalloc) exposer_->RegisterCollectable(heap_);
    const std::vector<int> ports = exposer_->GetListeningPorts();
    port_ = ports.empty() ? 0 : ports.front();
  } catch (const std::exception& e) {
    return IoError("cannot serve metrics on " + address + ": " + e.what());
  }
  return Status::Ok();
}

void Metrics::StreamStarted() {
  active_->Increment();
  total_->Increment();
}
void Metrics::StreamEnded() {
  active_->Decrement();
  finishing_->Increment();
}
void Metrics::FinishingStreamDeleted() { finishing_->Decrement(); }
void Metrics::FramesSent(int64_t frames) { frames_->Increment(static_cast<double>(frames)); }
void Metrics::TimeToFirstFrame(double seconds) { first_frame_->Observe(seconds); }
void Metrics::Lateness(double seconds) { lateness_->Observe(seconds); }
void Metrics::CallFinished(int grpc_code) {
  by_code_[grpc_code >= 0 && grpc_code < 17 ? grpc_code : 2]->Increment();
}

}  // namespace lipcart::server
