// gridworld/puddle.cpp — see puddle.h.
#include "gridworld/puddle.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "gridworld/grid_env.h"
#include "render/canvas.h"

namespace infobot::gridworld {

using puddle::Instruction;
using puddle::kMaxLength;
using scenarios::AgentSpec;
using scenarios::EnvIO;
using scenarios::ParamTable;
using scenarios::Params;
using scenarios::ScenarioInfo;
using scenarios::Space;

ParamTable Puddle::Table() {
  ParamTable t;
  t.Int("size", 10, 5, 20, "the map's side in cells (Janner et al.: 10)")
      .Int("carve_steps", 10, 1, 400, "random-walk strokes that carve grass out of the water (the reference's 10 for 10 x 10)")
      .Int("repeatable_min", 8, 0, 100, "fewest repeatable objects (rock, tree, horse, house) per map")
      .Int("repeatable_max", 11, 0, 100, "most repeatable objects per map (the reference: 8..11)")
      .Choice("instructions", "local", {"local", "global", "both"}, "which instructions: about a unique object, about the map, or both")
      .Choice("split", "train", {"train", "test", "all"},
              "template-object combinations: the training ones, the held-out ones, or all (puddle_world.h)")
      .Choice("observation", "map", {"map", "egocentric"}, "the whole map with the agent marked, or a window around the agent")
      .Int("view_size", 5, 3, 41, "the egocentric window's side (odd)")
      .Choice("layout", "hwc", {"hwc", "chw"}, "flat [H*W*12] for the mlp body, or [12, H, W] for the cnn body")
      .Float("goal_reward", 3.0, -100.0, 100.0, "paid on entering the goal, which ends the episode (Janner et al.: 3)")
      .Float("water_reward", -1.0, -100.0, 100.0, "paid on entering a water cell (Janner et al.: -1)")
      .Float("step_cost", 0.0, 0.0, 10.0, "subtracted every step (Janner et al.: 0)")
      .Float("quality_gamma", 0.9, 0.01, 1.0, "the discount of the policy-quality metric (Janner et al.'s evaluation: 0.9)")
      .Int("max_steps", 50, 1, 100000, "episode limit (truncation)");
  return t;
}

Puddle::Puddle(ScenarioInfo info, Params params) : Scenario(std::move(info), std::move(params)) {
  const Params& p = this->params();
  rules_.size = static_cast<int>(p.Int("size"));
  rules_.carve_steps = static_cast<int>(p.Int("carve_steps"));
  rules_.repeatable_min = static_cast<int>(p.Int("repeatable_min"));
  rules_.repeatable_max = static_cast<int>(p.Int("repeatable_max"));
  returns_.goal = static_cast<float>(p.Float("goal_reward"));
  returns_.water = static_cast<float>(p.Float("water_reward"));
  returns_.step_cost = static_cast<float>(p.Float("step_cost"));
  const std::string& kinds = p.Str("instructions");
  local_ = kinds != "global";
  global_ = kinds != "local";
  const std::string& split = p.Str("split");
  split_ = split == "train" ? puddle::Split::kTrain : split == "test" ? puddle::Split::kTest : puddle::Split::kAll;
  egocentric_ = p.Str("observation") == "egocentric";
  chw_ = p.Str("layout") == "chw";
  view_ = static_cast<int>(p.Int("view_size"));
  max_steps_ = static_cast<int>(p.Int("max_steps"));
  quality_gamma_ = p.Float("quality_gamma");
}

scenarios::ScenarioPtr Puddle::Make(const Params& p, const std::string& path) {
  if (p.Int("repeatable_min") > p.Int("repeatable_max"))
    throw ConfigError(JoinPath(path, "repeatable_min"), "is " + std::to_string(p.Int("repeatable_min")) +
                                                            ", above repeatable_max " + std::to_string(p.Int("repeatable_max")));
  const int64_t side = p.Int("size"), need = puddle::kUnique + p.Int("repeatable_max") + 2;
  if (need > side * side / 2)
    throw ConfigError(JoinPath(path, "repeatable_max"),
                      std::to_string(p.Int("repeatable_max")) + " repeatable objects, the 6 unique ones, a start and a goal need " +
                          std::to_string(need) + " grass cells, more than half of a " + std::to_string(side) + " x " +
                          std::to_string(side) + " map; lower repeatable_max or raise size");
  if (p.Float("goal_reward") <= 0)
    throw ConfigError(JoinPath(path, "goal_reward"), "must be positive (an episode starts only where reaching the goal pays), got " +
                                                         std::to_string(p.Float("goal_reward")));
  if (need > p.Int("carve_steps") * 8 * 3)  // a stroke carves at most 8 x 3 cells
    throw ConfigError(JoinPath(path, "carve_steps"),
                      std::to_string(p.Int("carve_steps")) + " strokes carve at most " + std::to_string(p.Int("carve_steps") * 24) +
                          " grass cells, fewer than the " + std::to_string(need) +
                          " the objects, a start and a goal need; raise carve_steps or lower repeatable_max");
  if (p.Int("view_size") % 2 == 0)
    throw ConfigError(JoinPath(path, "view_size"), "must be odd (the agent is at its centre), got " + std::to_string(p.Int("view_size")));
  const int side_cells = static_cast<int>(p.Str("observation") == "map" ? side : p.Int("view_size"));
  ScenarioInfo info;
  info.name = "gridworld/puddle";
  AgentSpec agent;
  agent.name = "agent";
  agent.observation = p.Str("layout") == "chw" ? Space::Box({kChannels, side_cells, side_cells}, 0.f, 1.f)
                                               : Space::Box({side_cells * side_cells * kChannels}, 0.f, 1.f);
  const auto& vocabulary = puddle::Vocabulary();
  agent.goal = Space::Box({kMaxLength + 1}, 0.f, static_cast<float>(std::max<size_t>(vocabulary.size() - 1, kMaxLength)));
  agent.goal_vocabulary = vocabulary;
  agent.discrete_actions = Space::Discrete(4);
  info.agents = {agent};
  info.max_episode_steps = static_cast<int>(p.Int("max_steps"));
  info.metric_names = {"success", "quality", "water_steps", "local"};
  info.goal_doc = "the instruction: " + std::to_string(kMaxLength) + " token ids (0 pads) and its length, over " +
                  std::to_string(vocabulary.size()) + " words";
  return scenarios::ScenarioPtr(new Puddle(std::move(info), p));
}

class PuddleEnv : public scenarios::Env {
 public:
  PuddleEnv(const Puddle& spec, uint64_t seed) : Env(seed), spec_(spec) {
    const size_t cells = static_cast<size_t>(spec.rules_.size * spec.rules_.size);
    map_.size = spec.rules_.size;
    map_.water.assign(cells, 1);
    map_.object.assign(cells, puddle::kNoObject);
    list_.reserve(puddle::kMaxInstructions);  // Reset never allocates
    best_.assign(cells, 0.0);
    scratch_.assign(cells, 0.0);
  }

  void Reset(const EnvIO& io) override {
    for (int tries = 0;; ++tries) {
      if (tries == 10000)
        throw RuntimeError("gridworld/puddle: 10000 maps in a row gave no instruction of the kinds and split asked for");
      puddle::GenerateMap(spec_.rules_, rng_, &map_);
      puddle::ListInstructions(map_, spec_.local_, spec_.global_, spec_.split_, &list_);
      if (list_.empty()) continue;
      instruction_ = list_[rng_.UniformInt(static_cast<uint32_t>(list_.size()))];
      puddle::OptimalReturns(map_, instruction_.goal_x, instruction_.goal_y, spec_.returns_, spec_.quality_gamma_,
                             spec_.max_steps_, &best_, &scratch_);
      int starts = 0;
      for (int c = 0; c < map_.size * map_.size; ++c) starts += Startable(c);
      if (starts == 0) continue;
      int pick = static_cast<int>(rng_.UniformInt(static_cast<uint32_t>(starts)));
      for (int c = 0; c < map_.size * map_.size; ++c)
        if (Startable(c) && pick-- == 0) x_ = c % map_.size, y_ = c / map_.size;
      break;
    }
    start_x_ = x_, start_y_ = y_;
    optimal_ = best_[static_cast<size_t>(y_ * map_.size + x_)];
    return_ = 0.0, discount_ = 1.0, water_steps_ = 0, success_ = 0;
    Write(io);
  }

  bool Step(const EnvIO& io) override {
    const int a = io.discrete_actions[0];
    const int nx = x_ + puddle::kMoveDx[a], ny = y_ + puddle::kMoveDy[a];
    if (map_.Inside(nx, ny)) x_ = nx, y_ = ny;
    const float r = spec_.returns_.Enter(map_, x_, y_, instruction_.goal_x, instruction_.goal_y);
    return_ += discount_ * r;
    discount_ *= spec_.quality_gamma_;
    water_steps_ += map_.Water(x_, y_);
    const bool done = x_ == instruction_.goal_x && y_ == instruction_.goal_y;
    success_ = done;
    io.reward[0] = r;
    Write(io);
    return done;
  }

  void SaveState(scenarios::StateWriter& w) const override {
    for (uint8_t v : map_.water) w.Put(v);
    for (int8_t v : map_.object) w.Put(v);
    w.Put(static_cast<int8_t>(instruction_.kind));
    w.Put(instruction_.template_id);
    w.Put(instruction_.object);
    w.Put(instruction_.goal_x);
    w.Put(instruction_.goal_y);
    w.Put(x_);
    w.Put(y_);
    w.Put(start_x_);
    w.Put(start_y_);
    w.Put(return_);
    w.Put(discount_);
    w.Put(water_steps_);
    w.Put(success_);
    w.PutRng(rng_);
  }

  // Everything read is checked; the instruction must be one the loaded map gives for this
  // scenario's kinds and split (so its goal and words are the map's), the start a cell an episode
  // can start on, and the best return from it is recomputed rather than saved.
  void LoadState(scenarios::StateReader& r) override {
    const int n = map_.size;
    for (auto& v : map_.water) v = r.GetIn<uint8_t>("puddle water cell", 0, 1);
    for (auto& v : map_.object) v = r.GetIn<int8_t>("puddle object cell", puddle::kNoObject, puddle::kObjects - 1);
    int unique_seen[puddle::kUnique] = {};
    for (int c = 0; c < n * n; ++c) {
      const int o = map_.object[static_cast<size_t>(c)];
      if (o != puddle::kNoObject && map_.water[static_cast<size_t>(c)])
        scenarios::StateReader::Refuse("puddle object cell", "an object in water at cell " + std::to_string(c));
      if (o >= 0 && o < puddle::kUnique) ++unique_seen[o];
    }
    for (int u = 0; u < puddle::kUnique; ++u)
      if (unique_seen[u] != 1)
        scenarios::StateReader::Refuse("puddle map", std::string(puddle::ObjectName(u)) + " appears " +
                                                         std::to_string(unique_seen[u]) + " times, not once");
    const auto kind = static_cast<puddle::Kind>(r.GetIn<int8_t>("puddle instruction kind", 0, 1));
    const int tmpl = r.GetIn("puddle instruction template", 0, puddle::kGlobalTemplates - 1);
    const int object = r.GetIn("puddle instruction object", puddle::kNoObject, puddle::kObjects - 1);
    const int gx = r.GetIn("puddle goal x", 0, n - 1), gy = r.GetIn("puddle goal y", 0, n - 1);
    x_ = r.GetIn("puddle agent x", 0, n - 1);
    y_ = r.GetIn("puddle agent y", 0, n - 1);
    start_x_ = r.GetIn("puddle start x", 0, n - 1);
    start_y_ = r.GetIn("puddle start y", 0, n - 1);
    return_ = r.Get<double>();
    discount_ = r.Get<double>();
    if (!std::isfinite(return_) || !(discount_ >= 0.0 && discount_ <= 1.0))
      scenarios::StateReader::Refuse("puddle return so far", "not finite, or its discount outside [0, 1]");
    water_steps_ = r.GetIn("puddle water steps", 0, 100000000);
    success_ = r.GetIn("puddle success", 0, 1);
    r.GetRng(rng_);
    puddle::ListInstructions(map_, spec_.local_, spec_.global_, spec_.split_, &list_);  // this scenario's kinds and split
    const auto it = std::find_if(list_.begin(), list_.end(), [&](const Instruction& in) {
      return in.kind == kind && in.template_id == tmpl && in.object == object && in.goal_x == gx && in.goal_y == gy;
    });
    if (it == list_.end())
      scenarios::StateReader::Refuse("puddle instruction", "not one this map gives (template " + std::to_string(tmpl) +
                                                              ", goal (" + std::to_string(gx) + ", " + std::to_string(gy) + "))");
    instruction_ = *it;
    puddle::OptimalReturns(map_, gx, gy, spec_.returns_, spec_.quality_gamma_, spec_.max_steps_, &best_, &scratch_);
    if (!Startable(start_y_ * n + start_x_))
      scenarios::StateReader::Refuse("puddle start", "(" + std::to_string(start_x_) + ", " + std::to_string(start_y_) +
                                                         "), a cell no episode starts on (water, the goal, or no positive return)");
    optimal_ = best_[static_cast<size_t>(start_y_ * n + start_x_)];  // quality is measured from the episode's start
  }

  bool AgentCell(int agent, int* x, int* y) const override {
    if (agent != 0) return false;
    *x = x_, *y = y_;
    return true;
  }
  std::string CellLabel(int x, int y) const override {
    if (!map_.Inside(x, y)) return "";
    if (x == instruction_.goal_x && y == instruction_.goal_y) return "goal";
    if (map_.Object(x, y) >= 0) return puddle::ObjectName(map_.Object(x, y));
    return map_.Water(x, y) ? "water" : "grass";
  }
  bool Render(render::Canvas& cv) const override {
    DrawMap(cv);
    const int n = map_.size;
    cv.Circle(x_ + 0.5, n - 1 - y_ + 0.5, 0.3, {0.9, 0.1, 0.1});
    return true;
  }
  bool RenderCellMap(render::Canvas& cv, const scenarios::CellMap& map) const override {
    DrawMap(cv);
    gridworld::DrawCellMapOverlay(cv, map, map_.size);
    return true;
  }

  const puddle::Map& map() const { return map_; }
  const Instruction& instruction() const { return instruction_; }

 private:
  bool Startable(int c) const {
    const int x = c % map_.size, y = c / map_.size;
    return !map_.water[static_cast<size_t>(c)] && !(x == instruction_.goal_x && y == instruction_.goal_y) &&
           best_[static_cast<size_t>(c)] > 0.0;
  }

  // Writes the observation, the goal channel and the metrics of the current state.
  void Write(const EnvIO& io) const {
    const int C = Puddle::kChannels;
    const int side = spec_.egocentric_ ? spec_.view_ : map_.size;
    std::fill(io.obs, io.obs + side * side * C, 0.f);
    auto set = [&](int col, int row, int ch) {
      io.obs[spec_.chw_ ? (ch * side + row) * side + col : (row * side + col) * C + ch] = 1.f;
    };
    const int ox = spec_.egocentric_ ? x_ - spec_.view_ / 2 : 0, oy = spec_.egocentric_ ? y_ - spec_.view_ / 2 : 0;
    for (int row = 0; row < side; ++row)
      for (int col = 0; col < side; ++col) {
        const int x = ox + col, y = oy + row;
        if (!map_.Inside(x, y)) {
          set(col, row, C - 1);  // outside the map (egocentric only)
          continue;
        }
        if (map_.Water(x, y)) set(col, row, 0);
        if (map_.Object(x, y) >= 0) set(col, row, 1 + map_.Object(x, y));
      }
    if (!spec_.egocentric_) set(x_, y_, C - 1);  // the agent
    for (int i = 0; i < kMaxLength; ++i) io.goal[i] = instruction_.tokens[static_cast<size_t>(i)];
    io.goal[kMaxLength] = static_cast<float>(instruction_.length);
    io.metrics[0] = static_cast<float>(success_);
    io.metrics[1] = optimal_ > 0.0 ? static_cast<float>(return_ / optimal_) : 0.f;
    io.metrics[2] = static_cast<float>(water_steps_);
    io.metrics[3] = instruction_.kind == puddle::Kind::kLocal ? 1.f : 0.f;
  }

  // Grass and water, the objects (unique ones as discs, repeatable ones as squares, each labelled),
  // the goal outlined, the instruction above the map.
  void DrawMap(render::Canvas& cv) const {
    const int n = map_.size;
    cv.SetView(0, 0, n, n + 0.8);
    cv.Clear({1, 1, 1});
    static const render::Rgb kColour[puddle::kObjects] = {
        {0.9, 0.5, 0.1}, {0.95, 0.85, 0.1}, {0.6, 0.2, 0.8}, {0.2, 0.7, 0.9}, {0.9, 0.2, 0.4},
        {0.2, 0.2, 0.2}, {0.5, 0.5, 0.5},   {0.1, 0.5, 0.1}, {0.55, 0.35, 0.2}, {0.8, 0.3, 0.2}};
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double wy = n - 1 - y;
        cv.Rect(x, wy, x + 1, wy + 1, map_.Water(x, y) ? render::Rgb{0.3, 0.5, 0.9} : render::Rgb{0.6, 0.85, 0.5});
        const int o = map_.Object(x, y);
        if (o < 0) continue;
        if (o < puddle::kUnique) cv.Circle(x + 0.5, wy + 0.5, 0.4, kColour[o]);  // unique: discs
        else cv.Rect(x + 0.1, wy + 0.1, x + 0.9, wy + 0.9, kColour[o]);            // repeatable: squares
        // The name's first three letters, distinct for all ten (tri sta dia cir hea spa roc tre hor hou).
        cv.Text(x + 0.5, wy + 0.5, std::string(puddle::ObjectName(o)).substr(0, 3), std::max(8.0, cv.scale() / 3.5), {1, 1, 1});
      }
    const double gy = n - 1 - instruction_.goal_y;
    const double gx = instruction_.goal_x;
    for (double d : {0.0, 1.0}) {
      cv.Line(gx, gy + d, gx + 1, gy + d, {1.0, 0.8, 0.0}, 3);
      cv.Line(gx + d, gy, gx + d, gy + 1, {1.0, 0.8, 0.0}, 3);
    }
    cv.Text(n / 2.0, n + 0.4, instruction_.Text(), std::max(10.0, cv.scale() / 3.5), {0, 0, 0});
  }

  const Puddle& spec_;
  puddle::Map map_;
  std::vector<Instruction> list_;      // the current map's instructions (capacity kMaxInstructions)
  std::vector<double> best_, scratch_; // [size * size]: the best return from each cell, and its sweep buffer
  Instruction instruction_;
  int x_ = 0, y_ = 0, start_x_ = 0, start_y_ = 0, water_steps_ = 0, success_ = 0;
  double optimal_ = 0.0, return_ = 0.0, discount_ = 1.0;
};

std::unique_ptr<scenarios::Env> Puddle::MakeEnv(uint64_t seed) const { return std::make_unique<PuddleEnv>(*this, seed); }

INFOBOT_REGISTER_SCENARIO(kPuddleRegistered, "gridworld/puddle",
                          "language puddle world (Janner et al. 2018): follow a local or global instruction over grass and water",
                          Puddle::Table(), &Puddle::Make);

}  // namespace infobot::gridworld
