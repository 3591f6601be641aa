// Prometheus metrics of the service. Counting is lock-free (prometheus-cpp atomics); the
// optional Exposer serves /metrics on its own thread. Nothing here is per frame except
// an atomic add per chunk.
#pragma once

#include <memory>
#include <string>

#include "lipcart/status.h"

namespace prometheus {
class Collectable;
class Counter;
class Exposer;
class Gauge;
class Histogram;
class Registry;
template <typename T>
class Family;
}  // namespace prometheus

namespace lipcart::server {

class Metrics {
 public:
  Metrics();
  ~Metrics();

  // Serves the metrics over HTTP at `address` (host:port; port 0 picks a free one). Fails if
  // it cannot bind.
  Status Expose(const std::string& address);
  // The bound port of the /metrics endpoint (the chosen one for port 0); 0 when not exposed.
  int port() const { return port_; }

  void StreamStarted();
  // StreamEnded's call is then "finishing" until its reactor is deleted.
  void StreamEnded();
  void FinishingStreamDeleted();
  void FramesSent(int64_t frames);
  void TimeToFirstFrame(double seconds);
  // How late a REALTIME chunk went out relative to its last frame's due time, s (>= 0).
  void Lateness(double seconds);
  // One finished call with this gRPC status code (OK included), by its name.
  void CallFinished(int grpc_code);

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  std::shared_ptr<prometheus::Collectable> heap_;  // lipcart_heap_*_bytes, read per scrape
  std::unique_ptr<prometheus::Exposer> exposer_;
  int port_ = 0;
  prometheus::Gauge* active_ = nullptr;
  prometheus::Gauge* finishing_ = nullptr;
  prometheus::Counter* total_ = nullptr;
  prometheus::Counter* frames_ = nullptr;
  prometheus::Histogram* first_frame_ = nullptr;
  prometheus::Histogram* lateness_ = nullptr;
  prometheus::Family<prometheus::Counter>* finished_ = nullptr;
  prometheus::Counter* by_code_[17] = {};
};

}  // namespace lipcart::server
