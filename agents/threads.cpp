// agents/threads.cpp — see threads.h.
#include "agents/threads.h"

#include <dlfcn.h>

#include "agents/pch.h"

namespace infobot::agents {

void PinThreads() {
  torch::set_num_threads(1);
  // OpenBLAS is loaded through LibTorch; find its setter at run time (absent with another BLAS).
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
}

}  // namespace infobot::agents
