// gridworld/puddle.h — "gridworld/puddle": the language-instruction puddle world (Janner et al.
// 2018), the InfoBot paper's last single-agent table. The map, the objects, the instructions and
// their split are gridworld/puddle_world.h's rules; this is the scenario around them.
//
// Each episode draws a fresh map, then one instruction uniformly among the map's valid ones of
// the chosen kinds (`instructions`) and split (`split`), then the start uniformly among the cells
// that are not water, not the goal, and from which the best return is positive (a map where no
// such cell exists is drawn again). Actions: Discrete(4): 0 up (north), 1 right (east), 2 down,
// 3 left; a move off the map stays. Entering a cell pays puddle_world.h's Returns (goal 3, water
// -1, step_cost 0 by default); the goal ends the episode (terminated); truncated at max_steps.
//
// Observation (`observation`):
//   "map"         the whole map, 12 channels per cell: water, the 10 objects (one-hot), the agent.
//   "egocentric"  a view_size x view_size window centred on the agent, 12 channels: water, the 10
//                 objects, outside-the-map.
//   `layout`: "hwc" flat [H * W * 12] (the mlp body) or "chw" [12, H, W] (the cnn body).
// Goal channel: the instruction as token ids, [L = 12 ids, length] (AgentSpec::goal_vocabulary
// lists the words; the agents' instruction encoder reads it).
// Metrics: success (reached the goal); quality, the paper's policy quality: the episode's return
// discounted by `quality_gamma` divided by the best such return from its start within max_steps
// (exact, puddle_world.h's OptimalReturns), 1 for an optimal path, below 0 for a path whose water
// costs more than the goal pays; water_steps (steps that entered water); local (1 when the
// instruction is a local one, so a mixed run can be split).
#pragma once

#include "gridworld/puddle_world.h"
#include "scenarios/scenario.h"

namespace infobot::gridworld {

class Puddle : public scenarios::Scenario {
 public:
  static scenarios::ParamTable Table();
  static scenarios::ScenarioPtr Make(const scenarios::Params& p, const std::string& path);
  std::unique_ptr<scenarios::Env> MakeEnv(uint64_t seed) const override;

  static constexpr int kChannels = 12;
  const puddle::MapRules& rules() const { return rules_; }
  const puddle::Returns& returns() const { return returns_; }

 private:
  Puddle(scenarios::ScenarioInfo info, scenarios::Params params);
  friend class PuddleEnv;
  puddle::MapRules rules_;
  puddle::Returns returns_;
  puddle::Split split_ = puddle::Split::kTrain;
  bool local_ = true, global_ = false, egocentric_ = false, chw_ = false;
  int view_ = 5, max_steps_ = 50;
  double quality_gamma_ = 0.9;
};

}  // namespace infobot::gridworld
