// agents/bottleneck.h — the information bottleneck shared by every experiment (LibTorch).
//
// State features h(s) and side information g (a goal, an instruction, or received messages) go
// through an encoder p(z | s, g) = N(mu, sigma^2) (one linear layer, as in the paper); z is one
// reparameterised sample in training and the mean in evaluation; the decoder input is [h(s), z].
// Alongside z it returns the per-sample KL(p(z|s,g) || q(z|s)), with q either N(0, I) (the
// paper's choice) or a learned state-only encoder (the marginal, "habit" path). That one KL is the
// cost in the objective (beta), the decision-state diagnostic, the frozen exploration bonus and the
// communication gate's measure.
#pragma once

#include <string>
#include <vector>

#include "agents/pch.h"

namespace infobot::agents {

struct BottleneckOptions {
  int state_dim = 0;            // size of h(s)
  int goal_dim = 0;             // size of g
  int z_dim = 16;               // latent size
  std::string prior = "normal"; // "normal": q = N(0, I); "learned": q(z|s) from h(s) alone
  // Hidden layers of the encoder (tanh) before its output layer. The paper's encoder is one linear
  // layer over learned features; over raw [h(s), g] a linear encoder adds W_g g to mu at every
  // state alike, so its KL cannot single out decision states. One hidden layer is the default.
  std::vector<int> hidden{64};
  double min_logvar = -10.0;    // log-variances are clamped to [min_logvar, max_logvar]
  double max_logvar = 4.0;
};

struct BottleneckOutput {
  torch::Tensor z;         // [B, z_dim]
  torch::Tensor kl;        // [B]: KL(p(z|s,g) || q(z|s)), summed over latent dimensions
  torch::Tensor mu;        // [B, z_dim]
  torch::Tensor logvar;    // [B, z_dim]
  torch::Tensor decoder_input;  // [B, state_dim + z_dim] = [h(s), z]
};

// KL(N(mu_p, exp(lv_p)) || N(mu_q, exp(lv_q))) for diagonal Gaussians, summed over the last dim.
torch::Tensor GaussianKL(const torch::Tensor& mu_p, const torch::Tensor& lv_p, const torch::Tensor& mu_q,
                         const torch::Tensor& lv_q);

class BottleneckImpl : public torch::nn::Module {
 public:
  explicit BottleneckImpl(const BottleneckOptions& options);
  // `eps`: standard-normal noise [B, z_dim] for the reparameterised sample z = mu + sigma * eps
  // (training; the trainer draws it from its own generator and keeps it, so the update sees the
  // same z as the rollout), or an undefined tensor for the mean (evaluation).
  BottleneckOutput forward(const torch::Tensor& h, const torch::Tensor& g, const torch::Tensor& eps);
  const BottleneckOptions& options() const { return options_; }
  // The encoder's parameters alone (what a transfer run loads and freezes).
  torch::nn::Sequential encoder() const { return encoder_; }
  torch::nn::Sequential prior_net() const { return prior_; }

 private:
  BottleneckOptions options_;
  torch::nn::Sequential encoder_{nullptr};
  torch::nn::Sequential prior_{nullptr};  // learned prior only
};
TORCH_MODULE(Bottleneck);

}  // namespace infobot::agents
