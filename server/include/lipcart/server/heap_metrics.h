// The process heap as glibc's malloc sees it, exposed with the other metrics. RSS alone cannot
// tell a leak from memory the allocator keeps for reuse after a burst; the bytes malloc has
// handed out and not had back can (docs/reliability.md, client faults).
#pragma once

#include <cstdint>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define LIPCART_SANITIZER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define LIPCART_SANITIZER_ALLOCATOR 1
#endif
#endif

namespace lipcart::server {

// False in ASan/TSan builds: their allocator serves malloc, and glibc's counts stay near 0.
#ifdef LIPCART_SANITIZER_ALLOCATOR
inline constexpr bool kHeapUsageIsMalloc = false;
#else
inline constexpr bool kHeapUsageIsMalloc = true;
#endif

struct HeapUsage {
  uint64_t in_use_bytes = 0;  // allocated and not freed (arena chunks plus mmapped blocks)
  uint64_t free_bytes = 0;    // free but kept by malloc in its arenas
};

// glibc's mallinfo2() over all arenas. It takes each arena's lock briefly, so it is for
// scrapes, not hot paths.
HeapUsage ReadHeapUsage();

}  // namespace lipcart::server
