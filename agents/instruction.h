// agents/instruction.h — the instruction encoder: token ids on the goal channel -> the goal vector g
// that the bottleneck (or, without one, the actor and critic) reads (LibTorch).
//
//   goal row [L + 1]: L token ids (floats; 0 pads after the instruction), then the length n in [1, L]
//        ──Embedding(V, E; id 0 = padding, a zero vector)──> [L, E]
//   "lstm": one LSTM layer (E -> H) over the L embeddings; g = its output after word n
//           (the padding after the instruction cannot reach it: the LSTM reads left to right)
//   "bow":  g = tanh(W · mean of the first n embeddings + b), an order-free ablation
//
// Trained end to end with the policy: the loss's gradient reaches the embeddings through g. Ids and
// lengths outside their ranges, or not numbers (a damaged row), are clamped into them (NaN reads
// as 0), never read out of bounds.
#pragma once

#include <string>

#include "agents/pch.h"

namespace infobot::agents {

struct InstructionOptions {
  int vocabulary = 0;          // V: words, the padding id 0 included
  int max_length = 0;          // L
  std::string kind = "lstm";   // "lstm" | "bow"
  int embed = 16;              // E
  int hidden = 32;             // H: the width of g
};

class InstructionEncoderImpl : public torch::nn::Module {
 public:
  explicit InstructionEncoderImpl(const InstructionOptions& options);
  // goal [N, L + 1] -> g [N, H].
  torch::Tensor forward(const torch::Tensor& goal);
  const InstructionOptions& options() const { return options_; }

 private:
  InstructionOptions options_;
  torch::nn::Embedding embedding_{nullptr};
  torch::nn::LSTM lstm_{nullptr};
  torch::nn::Linear bow_{nullptr};
};
TORCH_MODULE(InstructionEncoder);

}  // namespace infobot::agents
