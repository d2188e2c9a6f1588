// agents/explore/make_bonus.cpp — see make_bonus.h: one line per bonus type.
#include "agents/explore/make_bonus.h"

#include "agents/explore/count.h"
#include "agents/explore/icm.h"
#include "agents/explore/infobot.h"
#include "agents/explore/rnd.h"
#include "agents/explore/vime.h"

namespace infobot::agents {

namespace {

int64_t ObsSize(const NetworkShape& shape) {
  int64_t n = 1;
  for (int d : shape.obs_shape) n *= d;
  return n;
}

VisitCounts Keys(const scenarios::Params& p, const NetworkShape& shape, uint64_t seed) {
  if (p.Str("key") == "exact") return {};
  const int64_t dim = ObsSize(shape) + (p.Str("state") == "obs_goal" ? shape.goal_dim : 0);
  return VisitCounts::SimHash(dim, static_cast<int>(p.Int("bits")), seed);
}
bool WithGoal(const scenarios::Params& p) { return p.Str("state") == "obs_goal"; }

IcmOptions Icm(const scenarios::Params& p, uint64_t seed) {
  IcmOptions o;
  o.eta = p.Float("beta"), o.feature_dim = p.Int("feature_dim"), o.hidden = p.Int("hidden");
  o.forward_weight = p.Float("forward_weight"), o.lr = p.Float("lr"), o.epochs = static_cast<int>(p.Int("epochs"));
  o.seed = seed;
  return o;
}

RndOptions Rnd(const scenarios::Params& p, uint64_t seed) {
  RndOptions o;
  o.beta = p.Float("beta"), o.feature_dim = p.Int("feature_dim"), o.hidden = p.Int("hidden"), o.lr = p.Float("lr");
  o.gamma = p.Float("gamma"), o.obs_clip = p.Float("obs_clip"), o.epochs = static_cast<int>(p.Int("epochs"));
  o.seed = seed;
  return o;
}

VimeOptions Vime(const scenarios::Params& p, uint64_t seed) {
  VimeOptions o;
  o.eta = p.Float("beta"), o.hidden = p.Int("hidden"), o.prior_sd = p.Float("prior_sd");
  o.likelihood_sd = p.Float("likelihood_sd"), o.step_size = p.Float("step_size"), o.lr = p.Float("lr");
  o.pool = p.Int("pool"), o.batch = p.Int("batch"), o.train_every = p.Int("train_every");
  o.train_steps = p.Int("train_steps"), o.median_window = p.Int("median_window");
  o.seed = seed;
  return o;
}

}  // namespace

std::shared_ptr<Bonus> MakeBonus(const BonusOptions& options, const NetworkShape& shape, int64_t rows, uint64_t seed) {
  const auto& p = options.params;
  const uint64_t s = seed * 0x9E3779B97F4A7C15ull + 0xB0B5;  // apart from the trainer's streams
  const int64_t D = ObsSize(shape);
  if (options.type == "none") return nullptr;
  if (options.type == "count") return std::make_shared<CountBonus>(p.Float("beta"), Keys(p, shape, s), WithGoal(p));
  if (options.type == "infobot")  // the frozen network reads what this policy reads
    return std::make_shared<InfoBotBonus>(InfoBotBonus::FrozenEncoder(p.Str("checkpoint"), shape), p.Float("beta"),
                                          p.Bool("counts"), Keys(p, shape, s), WithGoal(p));
  if (options.type == "icm") return std::make_shared<IcmBonus>(D, shape.nvec, shape.box_dim, Icm(p, s));
  if (options.type == "rnd") return std::make_shared<RndBonus>(D, rows, Rnd(p, s));
  if (options.type == "vime") return std::make_shared<VimeBonus>(D, shape.nvec, shape.box_dim, Vime(p, s));
  throw RuntimeError("unknown bonus type \"" + options.type + "\" (explore/make_bonus.cpp has no line for it)");
}

}  // namespace infobot::agents
