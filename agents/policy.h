// agents/policy.h — the actor-critic network every trainer uses, with the bottleneck inside.
//
//   obs ──body──> h(s) ─┬─────────────[h, g]──> critic (3 x 128) ──> V(s, g)   (critic "central":
//                       │                        [h, g] of every agent of the instance, own first)
//                       │   g ──┐
//                       └─> bottleneck p(z|s,g) ──> z ──[h, z]──> actor (2 x 128) ──> heads
//
// body: "mlp" (h(s) = obs), "cnn" (options.conv's convolutions with ReLUs over a [C, H, W]
// observation, then a ReLU linear layer of feature_dim),
// or "gru" (a linear layer, then a GRU cell: the recurrent core for partial observability).
// bottleneck: "kl" (the InfoBot layer; beta weights its KL) or "none" (the goal-conditioned
// baseline: the actor reads [h, g] directly and the KL is zero). Heads: one categorical per
// discrete action component, a diagonal Gaussian (state-independent log-std) for the box part.
// An instruction goal (NetworkShape::vocabulary > 0) is first encoded, g = encoder(tokens)
// (options.instruction: an LSTM or a bag of words, agents/instruction.h), trained end to end; every
// network above reads that g.
#pragma once

#include <string>
#include <vector>

#include "agents/bottleneck.h"
#include "agents/distributions.h"
#include "agents/instruction.h"
#include "agents/kernels/workspace.h"
#include "agents/options.h"
#include "agents/pch.h"
#include "agents/running_norm.h"
#include "core/json_reader.h"

namespace infobot::agents {

// What the network sees of one agent: the scenario's declared sizes.
struct NetworkShape {
  std::vector<int> obs_shape;   // [D] or [C, H, W] for the cnn body
  int goal_dim = 0;             // the goal channel's raw size
  std::vector<int64_t> nvec;    // discrete action components
  int box_dim = 0;              // continuous action size
  int agents = 1;               // agents per instance (rows are instance-major: instance * agents + agent)
  // > 0: the goal channel is an instruction over this many words (AgentSpec::goal_vocabulary):
  // the network reads it through its instruction encoder (agents/instruction.h).
  int vocabulary = 0;
  Json ToJson() const;
};

struct PolicyOutput {
  ActionDistribution dist;
  torch::Tensor value;   // [N]
  torch::Tensor kl;      // [N] bottleneck KL (zeros without a bottleneck)
  torch::Tensor hidden;  // [N, H] next recurrent state (undefined without a gru body)
};

class PolicyImpl : public torch::nn::Module {
 public:
  // `kernels` (the run's agent.fast): Infer runs the mlp and cnn bodies on the raw-buffer kernels
  // (agents/kernels/) and A2C takes its kernel backend (a2c.h); false runs LibTorch throughout.
  // `matmul` (the run's agent.matmul): the kernels' matrix-product backend (kernels/gemm.h).
  // Fixed at construction, never a process-wide setting.
  PolicyImpl(const NetworkShape& shape, const NetworkOptions& options, bool kernels = true,
             kernels::Matmul matmul = kernels::kDefaultMatmul);

  // One step for N rows. `hidden`: [N, H] for the gru body (ignored otherwise). `eps`: [N, z_dim]
  // standard-normal noise for the bottleneck sample, or undefined for the mean (evaluation).
  // `with_value` = false skips the critic (a rollout that only acts): `value` is then undefined.
  PolicyOutput forward(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden,
                       const torch::Tensor& eps, bool with_value = true);
  // T steps of N rows: obs [T, N, ...], goal [T, N, G], eps [T, N, Z] or undefined,
  // starts [T, N] (1 where a new episode begins at t: the recurrent state is zeroed before t),
  // h0 [N, H]. Outputs are flattened to T*N rows.
  PolicyOutput Sequence(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& h0,
                        const torch::Tensor& starts, const torch::Tensor& eps);

  // The state-value alone (for bootstrapping a truncated episode's final observation).
  torch::Tensor Value(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden);

  // forward() and Value() for acting, without gradients: rollouts and evaluation. With the mlp or
  // cnn body and kernels on, the network runs on the kernels' forward pass (kernels::Workspace::Forward, the
  // one A2C's kernel backend rolls out with: the same BLAS, no per-operator dispatch or autograd
  // bookkeeping), equal to forward() up to float rounding (tests/agents/kernels_infer_test.cpp);
  // otherwise forward() under NoGradGuard. The outputs do not require gradients.
  PolicyOutput Infer(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden,
                     const torch::Tensor& eps, bool with_value = true);
  torch::Tensor InferValue(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden);

  // The mlp or cnn network as raw layers (agents/kernels/workspace.h): pointers into the parameters
  // and, with `grads`, into their gradients, which must then be defined (the trainer's flat
  // buffers). False, and *net untouched, for the gru body. Valid until the parameters' storage
  // changes.
  bool KernelLayout(kernels::Net* net, bool grads = true);

  // Running observation normalisation (PPO's normalize_obs; running_norm.h): registers the
  // statistics as the policy's buffers "obs_norm.*", saved with it. The networks then read
  // Normalise(obs): the trainer normalises what it feeds them, evaluation and rendering call
  // Normalise on the raw observation (the statistics stay frozen there). Before the first update.
  void EnableObsNorm();
  bool obs_norm() const { return !obs_norm_.is_empty(); }
  RunningNorm obs_norm_stats() const { return obs_norm_; }
  // The observation as the networks read it: normalised with the current statistics, or unchanged.
  torch::Tensor Normalise(const torch::Tensor& obs) const { return obs_norm_ ? obs_norm_->Normalise(obs) : obs; }

  bool recurrent() const { return options_.body == "gru"; }
  // True with an instruction encoder: A2C then trains through autograd (the kernels have no LSTM).
  bool reads_instruction() const { return !instruction_.is_empty(); }
  // The goal as the networks read it: the instruction's encoding [N, hidden], or the goal itself.
  torch::Tensor EncodeGoal(const torch::Tensor& goal) { return instruction_ ? instruction_->forward(goal) : goal; }
  int hidden_size() const { return recurrent() ? options_.feature_dim : 0; }
  bool has_bottleneck() const { return options_.bottleneck == "kl"; }
  int z_dim() const { return options_.z_dim; }
  const NetworkOptions& options() const { return options_; }
  bool kernels() const { return kernels_; }
  kernels::Matmul matmul() const { return matmul_; }
  const NetworkShape& shape() const { return shape_; }
  Bottleneck bottleneck() const { return bottleneck_; }

 private:
  torch::Tensor Features(const torch::Tensor& obs);  // the non-recurrent part of the body
  // The critic's input from the rows [h, g]: themselves ("local"), or, for the central critic, each
  // row followed by the other agents' rows of its instance.
  torch::Tensor CriticInput(const torch::Tensor& hg) const;
  bool central() const { return options_.critic == "central" && shape_.agents > 1; }
  PolicyOutput Heads(const torch::Tensor& h, const torch::Tensor& goal, const torch::Tensor& eps, bool with_value = true);

  NetworkShape shape_;
  NetworkOptions options_;
  bool kernels_ = true;
  kernels::Matmul matmul_ = kernels::kDefaultMatmul;
  int state_dim_ = 0;
  int goal_width_ = 0;  // the width of g as the networks read it (the encoder's output, or goal_dim)
  InstructionEncoder instruction_{nullptr};
  torch::nn::Sequential cnn_{nullptr};
  torch::nn::Linear feature_{nullptr};
  torch::nn::GRUCell gru_{nullptr};
  Bottleneck bottleneck_{nullptr};
  torch::nn::Sequential actor_{nullptr}, critic_{nullptr};
  torch::nn::Linear logits_{nullptr}, mean_{nullptr}, value_{nullptr};
  torch::Tensor log_std_;
  kernels::Workspace infer_;  // Infer's and InferValue's rows and activations (one step)
  torch::Tensor critic_order_;  // [A * A]: for each agent, itself then the others (central critic)
  RunningNorm obs_norm_{nullptr};
};
TORCH_MODULE(Policy);

}  // namespace infobot::agents
