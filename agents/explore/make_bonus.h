// agents/explore/make_bonus.h — agent.bonus (options.h: its type and resolved parameter table)
// into a Bonus for a policy of `shape` trained on `rows` rows. Its random draws (SimHash's
// projection, the learned bonuses' initial weights, VIME's weight samples) come from its own
// generator, seeded from the run's seed: they never move the trainer's.
#pragma once

#include <memory>

#include "agents/explore/bonus.h"
#include "agents/options.h"
#include "agents/policy.h"

namespace infobot::agents {

// nullptr for type "none". RuntimeError for an infobot checkpoint that does not fit `shape`.
std::shared_ptr<Bonus> MakeBonus(const BonusOptions& options, const NetworkShape& shape, int64_t rows, uint64_t seed);

}  // namespace infobot::agents
