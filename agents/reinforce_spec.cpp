// agents/reinforce_spec.cpp — REINFORCE's parameter table and registration, the torch-free half
// of reinforce.cpp (the paper's update on complete episodes; Adam lr 1e-3).
#include "agents/algorithm.h"

namespace infobot::agents {

namespace {
AlgorithmSpec Spec() {
  const ReinforceOptions d;
  AlgorithmSpec s;
  s.name = "reinforce";
  s.doc = "REINFORCE on complete episodes, optionally with a learned value baseline, Adam";
  s.central_critic = true;
  AddCommonOptions(&s.options, d.common);
  s.options.Bool("value_baseline", d.value_baseline, "subtract a learned value baseline from the returns");
  return s;
}
}  // namespace

INFOBOT_REGISTER_ALGORITHM(kReinforceSpec, Spec());

ReinforceOptions ReinforceOptions::From(const scenarios::Params& p, uint64_t seed) {
  ReinforceOptions o;
  o.common = ReadCommonOptions(p, seed);
  o.value_baseline = p.Bool("value_baseline");
  return o;
}

}  // namespace infobot::agents
