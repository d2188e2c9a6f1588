// agents/pch.h — the precompiled header of every LibTorch target (agents, comm, the runner and
// their tests). One TU including torch/torch.h costs ~35 s to parse on the 2-core machine; with
// this header precompiled once per build, each LibTorch TU compiles in a few seconds.
#pragma once
#include <torch/torch.h>
