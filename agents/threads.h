// agents/threads.h — one intra-op thread per run, for LibTorch and for OpenBLAS (whose own pool
// ignores LibTorch's setting and would otherwise fight parallel runs over the cores), and glibc's
// allocator told to keep freed memory (see threads.cpp). Call once at the start of a process.
#pragma once

namespace infobot::agents {
void PinThreads();
}  // namespace infobot::agents
