#include "lipcart/server/heap_metrics.h"

#include <malloc.h>

namespace lipcart::server {

HeapUsage ReadHeapUsage() {
  const struct mallinfo2 info = mallinfo2();
  return {static_cast<uint64_t>(info.uordblks) + static_cast<uint64_t>(info.hblkhd),
          static_cast<uint64_t>(info.fordblks)};
}

}  // namespace lipcart::server
