// agents/explore/bonus_specs.cpp — see bonus_specs.h. The defaults are each method's published
// ones (REFERENCE.md §6) where they transfer to our small networks; where they do not, the
// parameter's doc line says what we chose and why.
#include "agents/explore/bonus_specs.h"

namespace infobot::agents {

namespace {

// The state key of the visit counts (count and infobot).
void AddKeyParams(scenarios::ParamTable* t) {
  t->Choice("state", "obs", {"obs", "obs_goal"},
            "what s is for c(s): the observation, or the observation with the goal channel (where a small "
            "egocentric view makes many cells look alike, the goal's relative position tells them apart)")
      .Choice("key", "exact", {"exact", "simhash"},
            "what c(s) counts: the exact observation, or SimHash's k-bit key sign(A * phi(s)) (Tang et al. 2017), "
            "A a fixed Gaussian matrix, phi(s) the flattened observation")
      .Int("bits", 32, 1, 64, "SimHash: k, the key's bits (ignored by key \"exact\")");
}

BonusSpec Count() {
  BonusSpec s{"count", "count-based exploration: beta / sqrt(c(s)), c(s) the visits of s so far, starting at 1", {}, {"bonus_states"}};
  s.params.Float("beta", 0.01, 0.0, 1e6, "the bonus weight");
  AddKeyParams(&s.params);
  return s;
}

BonusSpec InfoBot() {
  BonusSpec s{"infobot",
              "the InfoBot transfer bonus (Goyal et al. 2019, Algorithm 1): beta * KL(p_enc(z|s,g) || q(z|s)) / sqrt(c(s)) "
              "from an encoder frozen from a training checkpoint",
              {},
              {"bonus_states", "bonus_kl"}};
  s.params.Float("beta", 0.01, 0.0, 1e6, "the bonus weight")
      .String("checkpoint", "", "the training checkpoint whose encoder and prior are frozen (required)")
      .Bool("counts", true, "divide by sqrt(c(s)) (the paper's bonus); false: beta * KL alone, the decision-state ablation (key and bits unused, bonus_states 0)");
  AddKeyParams(&s.params);
  return s;
}

BonusSpec Icm() {
  BonusSpec s{"icm",
              "curiosity (Pathak et al. 2017): eta * 0.5 * ||f(phi(s), a) - phi(s')||^2 from a forward model in the "
              "feature space of an inverse model, trained beside the policy in its own Adam optimiser",
              {},
              {"icm_forward", "icm_inverse"}};
  s.params.Float("beta", 0.01, 0.0, 1e6, "eta, the bonus weight (the paper's 0.01)")
      .Int("feature_dim", 288, 1, 4096, "phi(s)'s size (the paper's 288)")
      .Int("hidden", 256, 1, 4096, "the hidden width of phi (an MLP on the flattened observation: our observations "
                                   "are small grids and screens, not the paper's 42x42 frames) and of both models")
      .Float("forward_weight", 0.2, 0.0, 1.0, "the paper's beta: loss = (1 - w) * inverse + w * forward")
      .Float("lr", 1e-3, 1e-8, 1.0, "Adam's learning rate (the paper's 1e-3)")
      .Int("epochs", 1, 1, 100, "gradient steps on each rollout's transitions per update");
  return s;
}

BonusSpec Rnd() {
  BonusSpec s{"rnd",
              "random network distillation (Burda et al. 2018): ||g(s') - f(s')||^2 / 2 of a trained predictor g "
              "against a fixed random network f, divided by a running std of its discounted sum",
              {},
              {"rnd_loss", "rnd_raw"}};
  s.params.Float("beta", 0.5, 0.0, 1e6, "the bonus weight (RND's intrinsic : extrinsic coefficients 1 : 2)")
      .Int("feature_dim", 512, 1, 4096, "the embedding size (RND's 512)")
      .Int("hidden", 256, 1, 4096, "the hidden width of both networks (MLPs on the flattened observation)")
      .Float("lr", 1e-4, 1e-8, 1.0, "the predictor's Adam learning rate (RND's 1e-4)")
      .Float("gamma", 0.99, 0.0, 1.0, "the discount of the intrinsic return whose running std scales the bonus (RND's 0.99)")
      .Float("obs_clip", 5.0, 0.1, 1e6, "the normalised observation is clipped to +-obs_clip (RND's 5)")
      .Int("epochs", 1, 1, 100, "predictor gradient steps on each rollout's observations per update");
  return s;
}

BonusSpec Vime() {
  BonusSpec s{"vime",
              "VIME (Houthooft et al. 2016): eta * the information gain of a Bayesian dynamics model about each "
              "transition, divided by the mean of recent batches' median gains",
              {},
              {"vime_gain", "vime_median", "vime_nll"}};
  s.params.Float("beta", 0.1, 0.0, 1e6, "eta, the bonus weight")
      .Int("hidden", 64, 1, 4096, "the Bayesian network's hidden width (one hidden layer, ReLU)")
      .Float("prior_sd", 0.5, 1e-6, 100.0, "the prior's and the initial posterior's weight std (VIME's 0.5)")
      .Float("likelihood_sd", 0.5, 1e-6, 100.0, "the Gaussian likelihood's std of the predicted next observation")
      .Float("step_size", 0.01, 1e-8, 100.0, "lambda of the second-order update whose KL is the gain (VIME's 0.01)")
      .Float("lr", 1e-4, 1e-8, 1.0, "the posterior's Adam learning rate (VIME's 1e-4)")
      .Int("pool", 50000, 10, 1000000, "transitions kept for training the model (VIME's 100000; allocated up front, saved in checkpoints)")
      .Int("batch", 10, 1, 100000, "transitions per gradient step (VIME's 10)")
      .Int("train_every", 5000, 1, int64_t{1} << 40, "transitions (rows: instances x agents) between trainings of the model (one TRPO batch in VIME)")
      .Int("train_steps", 500, 0, 1000000, "gradient steps per training (VIME's 500)")
      .Int("median_window", 10, 1, 100000, "batches (spans between trainings) whose median gains are averaged into the bonus's normaliser (VIME's 10)");
  return s;
}

}  // namespace

const std::vector<BonusSpec>& BonusSpecs() {
  static const std::vector<BonusSpec> specs{Count(), InfoBot(), Icm(), Rnd(), Vime()};
  return specs;
}

const BonusSpec* FindBonusSpec(const std::string& name) {
  for (const auto& s : BonusSpecs())
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::string> BonusTypes() {
  std::vector<std::string> names{"none"};
  for (const auto& s : BonusSpecs()) names.push_back(s.name);
  return names;
}

}  // namespace infobot::agents
