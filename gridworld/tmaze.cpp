// gridworld/tmaze.cpp — see tmaze.h.
#include "gridworld/tmaze.h"

#include <algorithm>
#include <string>

#include "gridworld/grid_env.h"
#include "render/canvas.h"

namespace infobot::gridworld {

using scenarios::AgentSpec;
using scenarios::EnvIO;
using scenarios::ParamTable;
using scenarios::Params;
using scenarios::ScenarioInfo;
using scenarios::Space;

ParamTable TMaze::Table() {
  ParamTable t;
  t.Int("corridor_length", 4, 1, 64, "cells in the stem below the junction (the start is at its foot)")
      .Int("arm_length", 2, 1, 64, "cells on each side of the junction along the bar")
      .Int("max_steps", 24, 1, 100000, "episode limit (truncation); at least corridor_length + arm_length")
      .Choice("goal_side", "random", {"random", "left", "right"}, "which end is the goal: drawn per episode, or fixed")
      .Choice("observation", "onehot", {"onehot", "coords"}, "one-hot cell index, or normalised (x, y)")
      .Choice("goal_channel", "relative", {"relative", "side"}, "goal relative to the agent, or one-hot side")
      .Float("goal_reward", 1.0, -100.0, 100.0, "reward for reaching the goal end (terminates)")
      .Float("wrong_reward", 0.0, -100.0, 100.0, "reward for reaching the other end (terminates)")
      .Float("step_cost", 0.0, 0.0, 10.0, "subtracted from the reward every step");
  return t;
}

TMaze::TMaze(ScenarioInfo info, Params params) : Scenario(std::move(info), std::move(params)) {
  const Params& p = this->params();
  corridor_ = static_cast<int>(p.Int("corridor_length"));
  arm_ = static_cast<int>(p.Int("arm_length"));
  const std::string& side = p.Str("goal_side");
  goal_side_ = side == "random" ? -1 : (side == "left" ? 0 : 1);
  onehot_obs_ = p.Str("observation") == "onehot";
  relative_goal_ = p.Str("goal_channel") == "relative";
  goal_reward_ = static_cast<float>(p.Float("goal_reward"));
  wrong_reward_ = static_cast<float>(p.Float("wrong_reward"));
  step_cost_ = static_cast<float>(p.Float("step_cost"));
}

scenarios::ScenarioPtr TMaze::Make(const Params& p, const std::string& path) {
  const int64_t shortest = p.Int("corridor_length") + p.Int("arm_length");
  if (p.Int("max_steps") < shortest)
    throw ConfigError(JoinPath(path, "max_steps"),
                      "must be at least corridor_length + arm_length = " + std::to_string(shortest) +
                          " (the shortest path to an end), got " + std::to_string(p.Int("max_steps")));
  const int cells = static_cast<int>(2 * p.Int("arm_length") + 1 + p.Int("corridor_length"));
  ScenarioInfo info;
  info.name = "gridworld/tmaze";
  AgentSpec agent;
  agent.name = "agent";
  agent.observation = p.Str("observation") == "onehot" ? Space::Box({cells}, 0.f, 1.f) : Space::Box({2}, 0.f, 1.f);
  agent.goal = p.Str("goal_channel") == "relative" ? Space::Box({2}, -1.f, 1.f) : Space::Box({2}, 0.f, 1.f);
  agent.discrete_actions = Space::Discrete(4);
  info.agents = {agent};
  info.max_episode_steps = static_cast<int>(p.Int("max_steps"));
  info.metric_names = {"success", "wrong_end"};
  info.goal_doc = p.Str("goal_channel") == "relative" ? "goal position relative to the agent (dx/2A, dy/C)"
                                                      : "one-hot goal side [left, right]";
  return scenarios::ScenarioPtr(new TMaze(std::move(info), p));
}

int TMaze::CellIndex(int x, int y) const {
  if (y == 0 && x >= 0 && x <= 2 * arm_) return x;
  if (x == arm_ && y >= 1 && y <= corridor_) return 2 * arm_ + y;
  return -1;
}

class TMazeEnv : public scenarios::Env {
 public:
  TMazeEnv(const TMaze& spec, uint64_t seed) : Env(seed), spec_(spec) {}

  void Reset(const EnvIO& io) override {
    x_ = spec_.arm_;
    y_ = spec_.corridor_;
    side_ = spec_.goal_side_ >= 0 ? spec_.goal_side_ : static_cast<int>(rng_.UniformInt(2));
    io.metrics[0] = io.metrics[1] = 0.f;
    Write(io);
  }

  bool Step(const EnvIO& io) override {
    static constexpr int kDx[4] = {0, 1, 0, -1};
    static constexpr int kDy[4] = {-1, 0, 1, 0};
    const int a = io.discrete_actions[0];
    const int nx = x_ + kDx[a], ny = y_ + kDy[a];
    if (spec_.CellIndex(nx, ny) >= 0) {
      x_ = nx;
      y_ = ny;
    }
    float r = -spec_.step_cost_;
    bool done = false;
    if (y_ == 0 && (x_ == 0 || x_ == 2 * spec_.arm_)) {
      done = true;
      const bool correct = (x_ == 0) == (side_ == 0);
      r += correct ? spec_.goal_reward_ : spec_.wrong_reward_;
      io.metrics[correct ? 0 : 1] = 1.f;
    }
    io.reward[0] = r;
    Write(io);
    return done;
  }

  void Write(const EnvIO& io) const {
    const int A = spec_.arm_, C = spec_.corridor_;
    if (spec_.onehot_obs_) {
      std::fill(io.obs, io.obs + spec_.num_cells(), 0.f);
      io.obs[spec_.CellIndex(x_, y_)] = 1.f;
    } else {
      io.obs[0] = static_cast<float>(x_) / static_cast<float>(2 * A);
      io.obs[1] = static_cast<float>(y_) / static_cast<float>(C);
    }
    if (spec_.relative_goal_) {
      const int gx = side_ == 0 ? 0 : 2 * A;
      io.goal[0] = static_cast<float>(gx - x_) / static_cast<float>(2 * A);
      io.goal[1] = static_cast<float>(0 - y_) / static_cast<float>(C);
    } else {
      io.goal[0] = side_ == 0 ? 1.f : 0.f;
      io.goal[1] = side_ == 1 ? 1.f : 0.f;
    }
  }

  // The maze on a (2A + 1) x (C + 1) grid: the goal end green, the other end grey.
  void DrawMaze(render::Canvas& cv) const {
    const int W = 2 * spec_.arm_ + 1, H = spec_.corridor_ + 1;
    cv.SetView(0, 0, W, H + 0.8);
    cv.Clear({0, 0, 0});
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        Cell c;
        if (spec_.CellIndex(x, y) < 0) c = MakeWall();
        else if (y == 0 && x == (side_ == 0 ? 0 : 2 * spec_.arm_)) c = MakeGoal();
        else if (y == 0 && (x == 0 || x == 2 * spec_.arm_)) c = MakeFloor();
        gridworld::DrawCell(cv, c, x, y, H);
      }
  }

  void SaveState(scenarios::StateWriter& w) const override {
    w.Put(x_);
    w.Put(y_);
    w.Put(side_);
    w.PutRng(rng_);
  }
  void LoadState(scenarios::StateReader& r) override {
    x_ = r.GetIn("tmaze agent x", 0, 2 * spec_.arm_);
    y_ = r.GetIn("tmaze agent y", 0, spec_.corridor_);
    if (spec_.CellIndex(x_, y_) < 0)
      scenarios::StateReader::Refuse("tmaze agent cell", "(" + std::to_string(x_) + ", " + std::to_string(y_) + "), a wall");
    side_ = r.GetIn("tmaze goal side", 0, 1);
    r.GetRng(rng_);
  }
  // The agent's cell (for decision-state maps and tests).
  int x() const { return x_; }
  int y() const { return y_; }

  bool AgentCell(int agent, int* x, int* y) const override {
    if (agent != 0) return false;
    *x = x_;
    *y = y_;
    return true;
  }
  std::string CellLabel(int x, int y) const override {
    if (spec_.CellIndex(x, y) < 0) return "wall";
    if (spec_.IsJunction(x, y)) return "junction";
    if (y == 0 && (x == 0 || x == 2 * spec_.arm_)) return "end";
    return y == 0 ? "arm" : "corridor";
  }
  bool Render(render::Canvas& cv) const override {
    DrawMaze(cv);
    gridworld::DrawAgent(cv, x_, y_, 3, spec_.corridor_ + 1);
    return true;
  }
  bool RenderCellMap(render::Canvas& cv, const scenarios::CellMap& map) const override {
    DrawMaze(cv);
    gridworld::DrawCellMapOverlay(cv, map, spec_.corridor_ + 1);
    return true;
  }

 private:
  const TMaze& spec_;
  int x_ = 0, y_ = 0, side_ = 0;
};

std::unique_ptr<scenarios::Env> TMaze::MakeEnv(uint64_t seed) const {
  return std::make_unique<TMazeEnv>(*this, seed);
}

INFOBOT_REGISTER_SCENARIO(kTMazeRegistered, "gridworld/tmaze",
                          "T-maze: walk up the stem, turn towards the goal end given on the goal channel",
                          TMaze::Table(), &TMaze::Make);

}  // namespace infobot::gridworld
