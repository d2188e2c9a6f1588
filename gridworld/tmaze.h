// gridworld/tmaze.h — "gridworld/tmaze": the smallest world with a decision state.
//
// A T-shaped maze: a vertical stem of `corridor_length` cells below a horizontal bar with
// `arm_length` cells on each side of the junction. The agent starts at the foot of the stem; each
// episode one end of the bar is the goal (drawn uniformly, or fixed by `goal_side`) and is given on
// the goal channel. Only at the junction does the goal change the right action, which is what the
// decision-state test of the bottleneck measures.
//
//   y=0   L . . J . . R      bar: x in [0, 2A], the junction J at x = A
//   y=1         .            stem: x = A, y in [1, C]; the start S at y = C
//   y=C         S
//
// Actions: Discrete(4): 0 up (-y), 1 right (+x), 2 down (+y), 3 left (-x); a move into a wall
// leaves the agent in place. Reaching either end terminates the episode: `goal_reward` at the goal
// end, `wrong_reward` at the other; `step_cost` is subtracted every step. Truncated at max_steps.
//
// Observation (`observation`):
//   "onehot"  one-hot over the 2A+1+C cells: bar cells are indices 0..2A (index = x), stem cell y
//             is index 2A+y.
//   "coords"  [x / 2A, y / C] in [0, 1].
// Goal channel (`goal_channel`):
//   "relative" the goal's position relative to the agent, [(gx-x) / 2A, (gy-y) / C] in [-1, 1]
//              (the paper's "relative distance to the goal").
//   "side"     one-hot [left, right] of the goal end.
// Metrics: success (reached the goal end), wrong_end (reached the other end).
#pragma once

#include "scenarios/scenario.h"

namespace infobot::gridworld {

class TMaze : public scenarios::Scenario {
 public:
  static scenarios::ParamTable Table();
  static scenarios::ScenarioPtr Make(const scenarios::Params& p, const std::string& path);
  std::unique_ptr<scenarios::Env> MakeEnv(uint64_t seed) const override;

  int corridor_length() const { return corridor_; }
  int arm_length() const { return arm_; }
  int num_cells() const { return 2 * arm_ + 1 + corridor_; }
  // Cell index of (x, y) (see the layout above), or -1 for a wall.
  int CellIndex(int x, int y) const;
  bool IsJunction(int x, int y) const { return x == arm_ && y == 0; }

 private:
  TMaze(scenarios::ScenarioInfo info, scenarios::Params params);
  friend class TMazeEnv;
  int corridor_, arm_, goal_side_;  // goal_side_: -1 random, 0 left, 1 right
  bool onehot_obs_, relative_goal_;
  float goal_reward_, wrong_reward_, step_cost_;
};

}  // namespace infobot::gridworld
