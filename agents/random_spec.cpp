// agents/random_spec.cpp — the random agent's registration, the torch-free half of random.cpp. It
// takes no options, network, bonus or communication aids (they would be silently unused).
#include "agents/algorithm.h"

namespace infobot::agents {

namespace {
AlgorithmSpec Spec() {
  AlgorithmSpec s;
  s.name = "random";
  s.doc = "uniform actions over the declared spaces (Space::Sample): the floor every table starts from";
  s.learns = false;
  return s;
}
}  // namespace

INFOBOT_REGISTER_ALGORITHM(kRandomSpec, Spec());

}  // namespace infobot::agents
