// agents/explore/rnd.h — Random Network Distillation (Burda et al. 2018, "Exploration by random
// network distillation"): a baseline beyond the InfoBot paper that users now expect.
//
// A fixed random network f and a trained predictor g read the successor observation s',
// normalised by running statistics and clipped to +-obs_clip (RND's observation normalisation);
// the raw bonus is ||g(s') - f(s')||^2 / 2, divided by the running std of its discounted sum
// (a non-episodic intrinsic return per row, discount gamma: RND's reward normalisation), times
// beta. The predictor is trained once per trainer update on that rollout's observations, in its
// own Adam. Deviations, documented in docs/algorithms.md: MLPs on the flattened observation
// instead of RND's CNNs (f: one hidden layer; g: two, as RND's predictor is the deeper one); no
// warm-up of the observation statistics with random steps (they are updated with every step's
// batch before it is normalised); and one value head: the bonus is added to the environment reward
// and both share the trainer's critic and discount, where RND keeps two heads (episodic
// extrinsic, non-episodic intrinsic).
#pragma once

#include "agents/explore/bonus_nets.h"
#include "agents/running_norm.h"

namespace infobot::agents {

struct RndOptions {
  double beta = 0.5;
  int64_t feature_dim = 512, hidden = 256;
  double lr = 1e-4, gamma = 0.99, obs_clip = 5.0;
  int epochs = 1;
  uint64_t seed = 0;
};

class RndBonus : public Bonus {
 public:
  // obs_dim: the flattened observation's size; rows: the trainer's N (one intrinsic return each).
  RndBonus(int64_t obs_dim, int64_t rows, const RndOptions& options);
  std::string name() const override { return "rnd"; }
  torch::Tensor Reward(const Transition& step) override;
  void Update() override;
  std::vector<std::pair<std::string, double>> Stats() const override;
  void Save(torch::serialize::OutputArchive& archive) const override;
  void Load(torch::serialize::InputArchive& archive) override;

  // [N] the raw bonus ||g(s) - f(s)||^2 / 2 of observations (normalised by the current statistics,
  // which it does not change): for tests.
  torch::Tensor Error(const torch::Tensor& obs);

 private:
  struct Nets : torch::nn::Module {
    torch::nn::Sequential target{nullptr}, predictor{nullptr};
    RunningNorm obs_norm{nullptr}, return_norm{nullptr};
    torch::Tensor returns;  // [rows] float64 buffer: each row's discounted intrinsic return
  };
  RndOptions options_;
  at::Generator gen_;
  std::shared_ptr<Nets> nets_;
  std::unique_ptr<torch::optim::Adam> optimizer_;  // the predictor's parameters only
  std::vector<torch::Tensor> rollout_;             // raw next observations since the last Update
  double loss_ = 0, raw_sum_ = 0, raw_ = 0;
  int64_t raw_rows_ = 0;
};

}  // namespace infobot::agents
