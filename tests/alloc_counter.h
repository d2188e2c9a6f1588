// tests/alloc_counter.h — counts heap allocations made between Start() and Stop() on this thread
// (the test binary replaces the global operator new). Used to show that stepping allocates nothing.
#pragma once
#include <cstddef>

namespace infobot::testing {
void StartCountingAllocations();
size_t StopCountingAllocations();  // allocations since Start()
// False in sanitizer builds: ASan owns operator new there, so allocations are not counted.
bool CountingAvailable();
}  // namespace infobot::testing
