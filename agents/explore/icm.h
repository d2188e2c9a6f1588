// agents/explore/icm.h — the Intrinsic Curiosity Module (Pathak et al. 2017, "Curiosity-driven
// exploration by self-supervised prediction"), the paper's curiosity baseline.
//
// phi: an MLP embedding of the flattened observation ([N, D] -> [N, feature_dim]); the inverse
// model predicts the action from [phi(s), phi(s')] (cross-entropy per discrete component, squared
// error for box actions); the forward model predicts phi(s') from [phi(s), a]. Its loss is
// (1 - w) * L_inverse + w * L_forward with L_forward = 0.5 * ||f - phi(s')||^2 summed over features
// (the paper's w = 0.2); the bonus is eta * 0.5 * ||f - phi(s')||^2 of each transition (eta: beta).
// The forward loss reaches phi through both sides as in the paper's code; the inverse loss is what
// keeps phi from collapsing. Trained once per trainer update on that rollout's transitions, in its
// own Adam (the paper trains it jointly with the policy, its loss weighted by lambda = 0.1 against
// the policy's: with separate optimisers lambda only rescales its learning rate, so it is not a
// parameter here). Deviation: the paper's phi is a four-layer CNN on 42x42 frames; ours is an MLP,
// since our observations are small grids and 10x10 screens.
#pragma once

#include "agents/explore/bonus_nets.h"

namespace infobot::agents {

struct IcmOptions {
  double eta = 0.01;
  int64_t feature_dim = 288, hidden = 256;
  double forward_weight = 0.2, lr = 1e-3;
  int epochs = 1;
  uint64_t seed = 0;
};

class IcmBonus : public Bonus {
 public:
  // obs_dim: the flattened observation's size; nvec / box_dim: the action space.
  IcmBonus(int64_t obs_dim, std::vector<int64_t> nvec, int box_dim, const IcmOptions& options);
  std::string name() const override { return "icm"; }
  torch::Tensor Reward(const Transition& step) override;
  void Update() override;
  std::vector<std::pair<std::string, double>> Stats() const override;
  void Save(torch::serialize::OutputArchive& archive) const override;
  void Load(torch::serialize::InputArchive& archive) override;

  // The two losses on a batch (for tests): [forward, inverse], differentiable.
  std::pair<torch::Tensor, torch::Tensor> Losses(const Transition& batch);
  torch::nn::Module& networks() { return *nets_; }

 private:
  struct Nets : torch::nn::Module {
    torch::nn::Sequential phi{nullptr}, inverse{nullptr}, forward{nullptr};
  };
  torch::Tensor ForwardError(const Transition& batch);  // [N] 0.5 * ||f - phi(s')||^2

  IcmOptions options_;
  std::vector<int64_t> nvec_;
  int box_dim_;
  at::Generator gen_;
  std::shared_ptr<Nets> nets_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::vector<Transition> rollout_;  // since the last Update (empty in a checkpoint: saved between updates)
  double forward_loss_ = 0, inverse_loss_ = 0;  // the last Update's
};

}  // namespace infobot::agents
