// gridworld/grid_env.h — what every MiniGrid-rule scenario shares: the observation and goal-channel
// parameters, the Env that steps the core (minigrid.h) and writes observations, checkpoints its
// state, and draws the level. A scenario (multiroom.cpp, findobj.cpp, ascii.cpp) adds its own
// parameters and a level generator, and may add a success rule (FindObj's pickup).
//
// Observation (one agent, "agent"): the egocentric V x V view (`view_size`), encoded as
// `encoding` "onehot" (20 floats per cell) or "ids" (MiniGrid's 3 ids per cell), in `image_layout`
// "hwc" (MiniGrid's numpy order, out[(i*V + j)*C + c], i the view column) or "chw" (for the cnn
// body); then, with `direction_in_obs`, the agent's direction one-hot (4), like MiniGrid's
// "direction" entry. The observation space is [V, V, C] / [C, V, V] when no direction is appended.
// Actions: Discrete(7), MiniGrid's left, right, forward, pickup, drop, toggle, done.
//
// Goal channel (`goal_channel`; what it describes is the scenario's target: the goal square, or
// FindObj's object):
//   "relative"    [(tx - x) / W, (ty - y) / H]: the paper's relative distance to the goal, in the
//                 grid's frame (W, H the grid size), in [-1, 1]
//   "egocentric"  the same offset in the agent's frame: [cells ahead, cells to the right] / max(W, H)
//   "image"       a top-down V x V window centred on the target, north up, no occlusion, in the
//                 observation's encoding (the paper's "goal image" baseline)
//   "object"      FindObj only: one-hot object type (key, ball, box) + one-hot colour (6)
//   "none"        empty
// Metric: success (the scenario's task done), plus the scenario's own.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "gridworld/minigrid.h"
#include "scenarios/scenario.h"

namespace infobot::gridworld {

enum class GoalChannel { kNone, kRelative, kEgocentric, kImage, kObject };

struct GridOptions {
  int view_size = 7;
  bool see_through_walls = false;
  Encoding encoding = Encoding::kOneHot;
  bool chw = false;
  bool direction_in_obs = true;
  GoalChannel goal = GoalChannel::kRelative;
  int max_steps = 100;
  int width = 0, height = 0;  // the largest grid a level of the scenario can have (normalisation)
};

// Adds view_size, see_through_walls, encoding, image_layout, direction_in_obs and goal_channel.
void AddGridParams(scenarios::ParamTable& t, int default_view, const std::vector<std::string>& goal_channels,
                   const std::string& default_goal);
// Reads them back (max_steps, width and height are the scenario's to fill in).
GridOptions ReadGridOptions(const scenarios::Params& p);
// Cross-parameter checks of those parameters (view_size odd), errors at `path`/name.
void CheckGridParams(const scenarios::Params& p, const std::string& path);
// The agent's spec and goal documentation for these options.
scenarios::AgentSpec GridAgentSpec(const GridOptions& o);
std::string GridGoalDoc(const GridOptions& o);

class GridScenario : public scenarios::Scenario {
 public:
  const GridOptions& grid_options() const { return options_; }

 protected:
  GridScenario(scenarios::ScenarioInfo info, scenarios::Params params, GridOptions options)
      : Scenario(std::move(info), std::move(params)), options_(options) {}

 private:
  GridOptions options_;
};

class GridEnv : public scenarios::Env {
 public:
  GridEnv(const GridScenario& spec, uint64_t seed);

  void Reset(const scenarios::EnvIO& io) override;
  bool Step(const scenarios::EnvIO& io) override;
  void SaveState(scenarios::StateWriter& w) const override;
  void LoadState(scenarios::StateReader& r) override;
  bool Render(render::Canvas& canvas) const override;
  bool AgentCell(int agent, int* x, int* y) const override;
  std::string CellLabel(int x, int y) const override;
  bool RenderCellMap(render::Canvas& canvas, const scenarios::CellMap& map) const override;

  const MiniGrid& state() const { return m_; }
  // For tests and scripted setups: the level and agent, to edit between steps.
  MiniGrid& mutable_state() { return m_; }
  int target_x() const { return target_x_; }
  int target_y() const { return target_y_; }

 protected:
  // Builds the level: m_.grid, the agent's position and direction, and the target (target_x_,
  // target_y_, target_) the goal channel describes. Called by Reset with step_count and carrying
  // already cleared. May use rng_ and must leave the grid within options().width x height.
  virtual void Generate() = 0;
  // The scenario's rule after the core's step (FindObj: success on picking up the object). The
  // default: success when the goal square is reached. Returns true when the episode terminates.
  virtual bool AfterStep(int action, const StepOutcome& o, float* reward, float* metrics);
  // Extra mutable state of the scenario, for checkpoints.
  virtual void SaveExtra(scenarios::StateWriter& w) const { (void)w; }
  virtual void LoadExtra(scenarios::StateReader& r) { (void)r; }
  const GridOptions& options() const { return spec_.grid_options(); }

  MiniGrid m_;
  int target_x_ = 0, target_y_ = 0;
  Cell target_;

 private:
  void Write(const scenarios::EnvIO& io);
  void DrawLevel(render::Canvas& canvas, bool shade_view) const;
  const GridScenario& spec_;
  std::vector<Cell> view_;
  std::vector<uint8_t> mask_;
  std::vector<float> scratch_;
};

// Places `cell` (or the agent, when place_agent) on a uniformly drawn empty cell of the rectangle
// [x, x + w) x [y, y + h) clipped to the grid, not on the agent, and not where reject(x, y) says
// (MiniGridEnv.place_obj). Returns false after max_tries failures.
template <typename Reject>
bool PlaceInRect(MiniGrid& m, Rng& rng, int x, int y, int w, int h, int max_tries, Reject reject, int* out_x,
                 int* out_y) {
  const int x1 = std::min(x + w, m.grid.width()), y1 = std::min(y + h, m.grid.height());
  for (int t = 0; t < max_tries; ++t) {
    const int px = rng.UniformRange(x, x1 - 1), py = rng.UniformRange(y, y1 - 1);
    if (m.grid.Get(px, py).type != kEmpty) continue;
    if (px == m.agent_x && py == m.agent_y) continue;
    if (reject(px, py)) continue;
    *out_x = px;
    *out_y = py;
    return true;
  }
  return false;
}

// Draws cell (x, y) of a level whose grid has height `h` (world coordinates: the cell is the unit
// square [x, x+1] x [h-1-y, h-y]).
void DrawCell(render::Canvas& canvas, const Cell& c, int x, int y, int h);
// Draws the agent as MiniGrid's red triangle pointing along `dir`.
void DrawAgent(render::Canvas& canvas, int x, int y, int dir, int h);
// Fills the cells of `map` over a level of height `h` with a white-to-red scale (alpha 0.75),
// writes the title and the scale's maximum.
void DrawCellMapOverlay(render::Canvas& canvas, const scenarios::CellMap& map, int h);

}  // namespace infobot::gridworld
