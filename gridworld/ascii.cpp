// gridworld/ascii.cpp — "gridworld/ascii": a MiniGrid level read from a text map, for custom levels
// and for tests. The rules are the core's (minigrid.h); the level is the same every episode.
//
// `map`: rows separated by newlines or '|', all of the same length; one character per cell:
//   #  wall            .  (or space) empty     _  floor        G  goal        ~  lava
//   D  closed door     d  open door            L  locked door
//   K  key             B  ball                 X  box
//   >  v  <  ^  the agent, facing east, south, west, north (exactly one)
// `colors` (optional): a second map of the same shape giving the colour of doors, keys, balls and
// boxes: r red, g green, b blue, p purple, y yellow, e grey; any other character keeps
// `default_color`. A locked door opens with a key of its colour.
// The goal channel's target is the single G (required unless goal_channel is "none").
// With `random_start`, the agent starts on a uniformly drawn empty cell with a random direction.
//
// Metrics: success (reached a goal), lava (stepped into lava: terminated, reward 0).
#include <string>
#include <vector>

#include "gridworld/grid_env.h"
#include "core/error.h"

namespace infobot::gridworld {

using scenarios::ParamTable;
using scenarios::Params;
using scenarios::ScenarioInfo;

namespace {

const char* kDefaultMap =
    "#########|"
    "#>..#...#|"
    "#...D...#|"
    "#...#..G#|"
    "#########";

ParamTable AsciiTable() {
  ParamTable t;
  t.String("map", kDefaultMap, "the level, rows separated by newlines or '|' (legend in gridworld/ascii.cpp)")
      .String("colors", "", "optional colour map of the same shape: r g b p y e (grey)")
      .Choice("default_color", "yellow", {"red", "green", "blue", "purple", "yellow", "grey"},
              "colour of doors and objects not given in colors")
      .Bool("random_start", false, "start on a random empty cell with a random direction")
      .Int("max_steps", 100, 1, 1000000, "episode limit (also the denominator of the success reward)");
  AddGridParams(t, 7, {"relative", "egocentric", "image", "none"}, "relative");
  return t;
}

std::vector<std::string> SplitRows(const std::string& text) {
  std::vector<std::string> rows(1);
  for (char c : text) {
    if (c == '\n' || c == '|')
      rows.emplace_back();
    else if (c != '\r')
      rows.back() += c;
  }
  while (!rows.empty() && rows.back().empty()) rows.pop_back();
  return rows;
}

struct Level {
  Grid grid;
  int agent_x = -1, agent_y = -1, agent_dir = 0;
  int goal_x = -1, goal_y = -1, goals = 0;
};

Level Parse(const Params& p, const std::string& path) {
  const std::string map_path = JoinPath(path, "map"), colors_path = JoinPath(path, "colors");
  const std::vector<std::string> rows = SplitRows(p.Str("map"));
  if (rows.empty()) throw ConfigError(map_path, "is empty: give at least one row of cells");
  const size_t width = rows[0].size();
  for (size_t y = 0; y < rows.size(); ++y)
    if (rows[y].size() != width || width == 0)
      throw ConfigError(map_path, "row " + std::to_string(y) + " has " + std::to_string(rows[y].size()) +
                                      " cells but row 0 has " + std::to_string(width) +
                                      ": every row must have the same length");
  if (width > 64 || rows.size() > 64)
    throw ConfigError(map_path, "is " + std::to_string(width) + "x" + std::to_string(rows.size()) +
                                    " cells; the largest level is 64x64");
  const std::vector<std::string> colors = SplitRows(p.Str("colors"));
  if (!colors.empty()) {
    bool same = colors.size() == rows.size();
    for (size_t y = 0; same && y < colors.size(); ++y) same = colors[y].size() == width;
    if (!same)
      throw ConfigError(colors_path, "must have the same shape as map (" + std::to_string(width) + "x" +
                                         std::to_string(rows.size()) + ")");
  }
  static const std::string kColorNames[kNumColors] = {"red", "green", "blue", "purple", "yellow", "grey"};
  uint8_t def = 0;
  for (int c = 0; c < kNumColors; ++c)
    if (p.Str("default_color") == kColorNames[c]) def = static_cast<uint8_t>(c);
  Level lv;
  lv.grid.Resize(static_cast<int>(width), static_cast<int>(rows.size()));
  for (int y = 0; y < static_cast<int>(rows.size()); ++y)
    for (int x = 0; x < static_cast<int>(width); ++x) {
      uint8_t col = def;
      if (!colors.empty()) {
        static const std::string kLetters = "rgbpye";
        const size_t k = kLetters.find(colors[y][x]);
        if (k != std::string::npos) col = static_cast<uint8_t>(k);
      }
      const char ch = rows[y][x];
      Cell c;
      switch (ch) {
        case '#': c = MakeWall(); break;
        case '.': case ' ': break;
        case '_': c = MakeFloor(); break;
        case 'G':
          c = MakeGoal();
          lv.goal_x = x;
          lv.goal_y = y;
          ++lv.goals;
          break;
        case '~': c = MakeLava(); break;
        case 'D': c = MakeDoor(col, kDoorClosed); break;
        case 'd': c = MakeDoor(col, kDoorOpen); break;
        case 'L': c = MakeDoor(col, kDoorLocked); break;
        case 'K': c = MakeObject(kKey, col); break;
        case 'B': c = MakeObject(kBall, col); break;
        case 'X': c = MakeObject(kBox, col); break;
        case '>': case 'v': case '<': case '^': {
          if (lv.agent_x >= 0)
            throw ConfigError(map_path, "has a second agent at row " + std::to_string(y) + ", column " +
                                            std::to_string(x) + ": put exactly one of > v < ^");
          lv.agent_x = x;
          lv.agent_y = y;
          lv.agent_dir = ch == '>' ? 0 : ch == 'v' ? 1 : ch == '<' ? 2 : 3;
          break;
        }
        default:
          throw ConfigError(map_path, std::string("has an unknown cell '") + ch + "' at row " + std::to_string(y) +
                                          ", column " + std::to_string(x) +
                                          "; allowed: # . space _ G ~ D d L K B X > v < ^");
      }
      lv.grid.Set(x, y, c);
    }
  if (lv.agent_x < 0 && !p.Bool("random_start"))
    throw ConfigError(map_path, "has no agent: put one of > v < ^ (or set random_start)");
  if (p.Str("goal_channel") != "none" && lv.goals != 1)
    throw ConfigError(map_path, "has " + std::to_string(lv.goals) + " goals (G) but goal_channel \"" +
                                    p.Str("goal_channel") + "\" needs exactly one; or set goal_channel \"none\"");
  return lv;
}

class Ascii : public GridScenario {
 public:
  static scenarios::ScenarioPtr Make(const Params& p, const std::string& path);
  std::unique_ptr<scenarios::Env> MakeEnv(uint64_t seed) const override;
  Level level;
  bool random_start;

 private:
  Ascii(ScenarioInfo info, Params params, GridOptions o, Level lv)
      : GridScenario(std::move(info), std::move(params), o), level(std::move(lv)) {
    random_start = this->params().Bool("random_start");
  }
};

class AsciiEnv : public GridEnv {
 public:
  AsciiEnv(const Ascii& spec, uint64_t seed) : GridEnv(spec, seed), spec_(spec) {}

 protected:
  void Generate() override {
    const Level& lv = spec_.level;
    m_.grid = lv.grid;
    m_.agent_x = lv.agent_x;
    m_.agent_y = lv.agent_y;
    m_.agent_dir = lv.agent_dir;
    if (spec_.random_start) {
      m_.agent_x = m_.agent_y = -1;
      int x = 0, y = 0;
      auto none = [](int, int) { return false; };
      if (!PlaceInRect(m_, rng_, 0, 0, lv.grid.width(), lv.grid.height(), 1 << 20, none, &x, &y))
        throw RuntimeError("gridworld/ascii: random_start found no empty cell in the map");
      m_.agent_x = x;
      m_.agent_y = y;
      m_.agent_dir = rng_.UniformRange(0, 3);
    }
    target_x_ = lv.goal_x;
    target_y_ = lv.goal_y;
    target_ = MakeGoal();
  }

  bool AfterStep(int action, const StepOutcome& o, float* reward, float* metrics) override {
    if (o.entered_lava) metrics[1] = 1.f;
    return GridEnv::AfterStep(action, o, reward, metrics);
  }

 private:
  const Ascii& spec_;
};

scenarios::ScenarioPtr Ascii::Make(const Params& p, const std::string& path) {
  CheckGridParams(p, path);
  Level lv = Parse(p, path);
  GridOptions o = ReadGridOptions(p);
  o.max_steps = static_cast<int>(p.Int("max_steps"));
  o.width = lv.grid.width();
  o.height = lv.grid.height();
  ScenarioInfo info;
  info.name = "gridworld/ascii";
  info.agents = {GridAgentSpec(o)};
  info.max_episode_steps = o.max_steps;
  info.metric_names = {"success", "lava"};
  info.goal_doc = GridGoalDoc(o);
  info.deterministic = !p.Bool("random_start");
  return scenarios::ScenarioPtr(new Ascii(std::move(info), p, o, std::move(lv)));
}

std::unique_ptr<scenarios::Env> Ascii::MakeEnv(uint64_t seed) const { return std::make_unique<AsciiEnv>(*this, seed); }

}  // namespace

INFOBOT_REGISTER_SCENARIO(kAsciiRegistered, "gridworld/ascii",
                          "a MiniGrid level from a text map (custom levels, tests)", AsciiTable(), &Ascii::Make);

}  // namespace infobot::gridworld
