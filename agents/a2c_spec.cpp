// agents/a2c_spec.cpp — A2C's parameter table and registration, the torch-free half of a2c.cpp
// (pytorch-a2c-ppo-acktr's defaults: n-step 5, RMSProp lr 7e-4, alpha 0.99, eps 1e-5).
#include "agents/algorithm.h"

namespace infobot::agents {

namespace {
AlgorithmSpec Spec() {
  const A2COptions d;
  AlgorithmSpec s;
  s.name = "a2c";
  s.doc = "synchronous advantage actor-critic: n-step returns over many envs, RMSProp";
  s.comm_aids = true;
  s.central_critic = true;
  AddCommonOptions(&s.options, d.common);
  s.options.Int("n_steps", d.n_steps, 1, 100000, "rollout length per env row")
      .Float("rms_alpha", d.rms_alpha, 0.0, 1.0, "RMSProp smoothing constant")
      .Float("rms_eps", d.rms_eps, 1e-12, 1.0, "RMSProp epsilon");
  return s;
}
}  // namespace

INFOBOT_REGISTER_ALGORITHM(kA2CSpec, Spec());

A2COptions A2COptions::From(const scenarios::Params& p, uint64_t seed) {
  A2COptions o;
  o.common = ReadCommonOptions(p, seed);
  o.n_steps = static_cast<int>(p.Int("n_steps"));
  o.rms_alpha = p.Float("rms_alpha");
  o.rms_eps = p.Float("rms_eps");
  return o;
}

}  // namespace infobot::agents
