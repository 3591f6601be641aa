// lipcart_heap_in_use_bytes follows what the process holds: a block kept shows up in it, and
// goes when it is freed (RSS would not fall: glibc may keep freed memory).
#include "lipcart/server/heap_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "http_get.h"
#include "test_server.h"

namespace lipcart::server {
namespace {

using testing::HttpGet;
using testing::PrometheusSample;
using testing::StartTestServer;

constexpr size_t kBlock = 64u << 20;  // bytes; far above any allocation noise of an idle server
constexpr double kSlack = 1u << 20;   // bytes other threads may allocate or free meanwhile

// The block escapes through here, so the compiler cannot drop the malloc/free pair.
void* volatile g_escape = nullptr;

double InUse(int port) {
  return PrometheusSample(HttpGet(port, "/metrics"), "lipcart_heap_in_use_bytes");
}

TEST(HeapMetrics, AKeptBlockRaisesTheInUseGaugeAndFreeingItLowersItAgain) {
  if (!kHeapUsageIsMalloc) GTEST_SKIP() << "a sanitizer's allocator serves malloc here";
  Options options;
  options.metrics_address = "127.0.0.1:0";
  auto t = StartTestServer(options);
  ASSERT_NE(t.server, nullptr);
  const int port = t.server->metrics_port();
  const double before = InUse(port);
  ASSERT_FALSE(std::isnan(before)) << "no lipcart_heap_in_use_bytes on /metrics";
  ASSERT_FALSE(std::isnan(PrometheusSample(HttpGet(port, "/metrics"), "lipcart_heap_free_bytes")));

  void* block = std::malloc(kBlock);
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBlock);
  g_escape = block;
  const double held = InUse(port);
  std::free(block);
  const double after = InUse(port);

  EXPECT_GT(held - before, kBlock - kSlack);
  EXPECT_LT(held - before, kBlock + kSlack);
  EXPECT_GT(held - after, kBlock - kSlack);
}

}  // namespace
}  // namespace lipcart::server
