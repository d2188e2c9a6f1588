// agents/instruction.cpp — see instruction.h.
#include "agents/instruction.h"

#include "core/error.h"

namespace infobot::agents {

InstructionEncoderImpl::InstructionEncoderImpl(const InstructionOptions& options) : options_(options) {
  INFOBOT_CHECK(options_.vocabulary > 1 && options_.max_length > 0 && options_.embed > 0 && options_.hidden > 0);
  embedding_ = register_module(
      "embedding", torch::nn::Embedding(torch::nn::EmbeddingOptions(options_.vocabulary, options_.embed).padding_idx(0)));
  if (options_.kind == "lstm") {
    lstm_ = register_module("lstm", torch::nn::LSTM(torch::nn::LSTMOptions(options_.embed, options_.hidden).batch_first(true)));
  } else {
    INFOBOT_CHECK(options_.kind == "bow");
    bow_ = register_module("bow", torch::nn::Linear(options_.embed, options_.hidden));
  }
}

torch::Tensor InstructionEncoderImpl::forward(const torch::Tensor& goal) {
  const int64_t L = options_.max_length;
  INFOBOT_CHECK(goal.dim() == 2 && goal.size(1) == L + 1);
  const auto row = torch::nan_to_num(goal, 0.0, 0.0, 0.0);  // infinities clamp below as well
  const auto ids = row.narrow(1, 0, L).round().clamp(0, options_.vocabulary - 1).to(torch::kInt64);  // [N, L]
  const auto length = row.select(1, L).round().clamp(1, static_cast<double>(L)).to(torch::kInt64);  // [N]
  const auto e = embedding_->forward(ids);                                                             // [N, L, E]
  if (lstm_) {
    const auto out = std::get<0>(lstm_->forward(e));                                   // [N, L, H]
    const auto at = (length - 1).view({-1, 1, 1}).expand({out.size(0), 1, out.size(2)});  // word n's output
    return out.gather(1, at).squeeze(1);
  }
  const auto positions = torch::arange(L, length.options()).unsqueeze(0);                     // [1, L]
  const auto mask = (positions < length.unsqueeze(1)).to(e.scalar_type()).unsqueeze(2);    // [N, L, 1]
  const auto mean = (e * mask).sum(1) / length.to(e.scalar_type()).unsqueeze(1);
  return torch::tanh(bow_->forward(mean));
}

}  // namespace infobot::agents
