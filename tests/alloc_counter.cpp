// tests/alloc_counter.cpp — see alloc_counter.h.
#include "tests/alloc_counter.h"

#include <cstdlib>
#include <new>

namespace {
thread_local bool counting = false;
thread_local size_t count = 0;
}  // namespace

namespace infobot::testing {
void StartCountingAllocations() {
  count = 0;
  counting = true;
}
size_t StopCountingAllocations() {
  counting = false;
  return count;
}
}  // namespace infobot::testing

#if defined(__SANITIZE_ADDRESS__)
bool infobot::testing::CountingAvailable() { return false; }
#else
bool infobot::testing::CountingAvailable() { return true; }

void* operator new(std::size_t n) {
  if (counting) ++count;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif
