// agents/threads.cpp — see threads.h.
#include "agents/threads.h"

#include <dlfcn.h>
#include <malloc.h>

#include "agents/pch.h"

namespace infobot::agents {

void PinThreads() {
  torch::set_num_threads(1);
  // OpenBLAS is loaded through LibTorch; find its setter at run time (absent with another BLAS).
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
  // glibc's defaults return freed memory to the kernel (trim, and mmap for blocks over a dynamic
  // threshold) and take it back a moment later: a training step's hundreds of short-lived tensors
  // then cost page faults. Measured on A2C, particles/reference: 11,800 -> 21,000 env-steps/s.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
}

}  // namespace infobot::agents
