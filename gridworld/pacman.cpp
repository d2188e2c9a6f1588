// gridworld/pacman.cpp — "gridworld/pacman": the MiniPacMan goal maze of the InfoBot paper (train on
// 6 x 6, evaluate on 11 x 11): corridors with junctions and dead ends, a partial window around the
// agent, reward 1 only at the goal.
//
// The paper gives no generator, so this one is ours (documented here and in the README):
//   - a maze of size x size junction nodes on a (2 size + 1)^2 tile grid: node (i, j) is tile
//     (2i + 1, 2j + 1), and the tile between two adjacent nodes is open when they are connected;
//   - a recursive-backtracker (randomised depth-first) spanning tree from a random node: a perfect
//     maze, all corridors, with junctions and dead ends;
//   - then each remaining wall between two adjacent nodes is opened with probability `loops`
//     (default 0.1), which adds the cycles of a PacMan board;
//   - the agent starts on a uniformly drawn node, the goal is a uniformly drawn other node.
// No pills and no ghosts: this is the goal-reaching maze, not I2A's full game.
//
// Observation: a top-down `window` x `window` block of tiles centred on the agent (north up; outside
// the maze is wall), 2 floats per tile [wall, goal], tile (i, j) of the window at (j * window + i) * 2.
// Actions: Discrete(4): 0 up (-y), 1 right (+x), 2 down (+y), 3 left (-x); a move into a wall stays.
// Goal channel: "relative" [(gx - x) / T, (gy - y) / T] with T the tile side (the paper's UVFA
// "relative distance"), "image" the window centred on the goal (UVFA "goal image"), or "none".
// Reward 1 on reaching the goal (terminates), 0 otherwise. max_steps = 4 * size^2 unless given (our
// choice; the paper gives none): 144 steps on 6 x 6, 484 on 11 x 11, where the shortest path averages
// 16 and 33 steps and the uniform random policy succeeds 19 % and 9 % of the time.
// Metrics: success, shortest_path (the optimal number of steps of the episode, by BFS).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gridworld/grid_env.h"
#include "render/canvas.h"
#include "core/error.h"

namespace infobot::gridworld {

using scenarios::AgentSpec;
using scenarios::EnvIO;
using scenarios::ParamTable;
using scenarios::Params;
using scenarios::ScenarioInfo;
using scenarios::Space;

namespace {

ParamTable PacManTable() {
  ParamTable t;
  t.Int("size", 6, 2, 30, "junction nodes per side (6 for training, 11 for evaluation in the paper)")
      .Float("loops", 0.1, 0.0, 1.0, "probability of opening each wall left by the spanning tree (cycles)")
      .Int("window", 5, 3, 31, "side of the partial window around the agent (odd)")
      .Choice("goal_channel", "relative", {"relative", "image", "none"},
              "goal position relative to the agent, the window around the goal, or nothing")
      .Int("max_steps", 0, 0, 1000000, "episode limit; 0 = 4 * size^2 (a random walk then succeeds 19 % on 6x6, 9 % on 11x11)");
  return t;
}

class PacMan : public scenarios::Scenario {
 public:
  static scenarios::ScenarioPtr Make(const Params& p, const std::string& path);
  std::unique_ptr<scenarios::Env> MakeEnv(uint64_t seed) const override;
  int size, tiles, window;
  double loops;
  GoalChannel goal;

 private:
  PacMan(ScenarioInfo info, Params params) : Scenario(std::move(info), std::move(params)) {
    const Params& p = this->params();
    size = static_cast<int>(p.Int("size"));
    tiles = 2 * size + 1;
    window = static_cast<int>(p.Int("window"));
    loops = p.Float("loops");
    const std::string& g = p.Str("goal_channel");
    goal = g == "relative" ? GoalChannel::kRelative : g == "image" ? GoalChannel::kImage : GoalChannel::kNone;
  }
};

class PacManEnv : public scenarios::Env {
 public:
  PacManEnv(const PacMan& spec, uint64_t seed) : Env(seed), spec_(spec) {
    const int T = spec.tiles;
    wall_.assign(static_cast<size_t>(T) * T, 1);
    dist_.assign(static_cast<size_t>(T) * T, -1);
    queue_.resize(static_cast<size_t>(T) * T);
    stack_.resize(static_cast<size_t>(spec.size) * spec.size);
    stack_tile_.resize(static_cast<size_t>(spec.size) * spec.size);
    fresh_.assign(static_cast<size_t>(spec.size + 2) * (spec.size + 2), 0);
    candidates_.resize(static_cast<size_t>(2) * spec.size * spec.size + 1);
  }

  void Reset(const EnvIO& io) override {
    Generate();
    io.metrics[0] = 0.f;
    io.metrics[1] = static_cast<float>(ShortestPath());
    Write(io);
  }

  bool Step(const EnvIO& io) override {
    static constexpr int kDx[4] = {0, 1, 0, -1}, kDy[4] = {-1, 0, 1, 0};
    const int a = io.discrete_actions[0];
    const int nx = x_ + kDx[a], ny = y_ + kDy[a];
    if (!Wall(nx, ny)) {
      x_ = nx;
      y_ = ny;
    }
    ++steps_;
    const bool done = x_ == gx_ && y_ == gy_;
    io.reward[0] = done ? 1.f : 0.f;
    if (done) io.metrics[0] = 1.f;
    Write(io);
    return done;
  }

  void SaveState(scenarios::StateWriter& w) const override {
    for (uint8_t c : wall_) w.Put(c);
    w.Put(x_);
    w.Put(y_);
    w.Put(gx_);
    w.Put(gy_);
    w.Put(steps_);
    w.PutRng(rng_);
  }
  void LoadState(scenarios::StateReader& r) override {
    const int T = spec_.tiles;
    for (uint8_t& c : wall_) c = r.GetIn<uint8_t>("pacman wall flag", 0, 1);
    x_ = r.GetIn("pacman agent x", 0, T - 1);
    y_ = r.GetIn("pacman agent y", 0, T - 1);
    if (wall_[y_ * T + x_]) scenarios::StateReader::Refuse("pacman agent cell", "a wall");
    gx_ = r.GetIn("pacman goal x", 0, T - 1);
    gy_ = r.GetIn("pacman goal y", 0, T - 1);
    steps_ = r.GetIn("pacman step count", 0, 1 << 30);
    r.GetRng(rng_);
  }

  bool AgentCell(int agent, int* x, int* y) const override {
    if (agent != 0) return false;
    *x = x_;
    *y = y_;
    return true;
  }

  // "wall", "goal", or by the open neighbours: "dead end" (1), "corridor" (2 opposite),
  // "corner" (2 at a right angle), "junction" (3 or 4).
  std::string CellLabel(int x, int y) const override {
    if (Wall(x, y)) return "wall";
    if (x == gx_ && y == gy_) return "goal";
    const bool n = !Wall(x, y - 1), s = !Wall(x, y + 1), e = !Wall(x + 1, y), w = !Wall(x - 1, y);
    const int open = n + s + e + w;
    if (open >= 3) return "junction";
    if (open == 1) return "dead end";
    if (open == 2) return (n && s) || (e && w) ? "corridor" : "corner";
    return "closed";
  }

  bool Render(render::Canvas& cv) const override {
    DrawMaze(cv);
    const int T = spec_.tiles, h = spec_.window / 2;
    for (int y = y_ - h; y <= y_ + h; ++y)
      for (int x = x_ - h; x <= x_ + h; ++x)
        if (x >= 0 && y >= 0 && x < T && y < T) cv.Rect(x, T - 1 - y, x + 1, T - y, {1, 1, 1}, 0.18);
    cv.Circle(x_ + 0.5, T - 1 - y_ + 0.5, 0.4, {1.0, 0.9, 0.0});
    char line[64];
    std::snprintf(line, sizeof line, "step %d", steps_);
    cv.TextPx(6, 16, line, 13, {1, 1, 1});
    return true;
  }

  bool RenderCellMap(render::Canvas& cv, const scenarios::CellMap& map) const override {
    DrawMaze(cv);
    DrawCellMapOverlay(cv, map, spec_.tiles);
    return true;
  }

  int goal_x() const { return gx_; }
  int goal_y() const { return gy_; }
  bool Wall(int x, int y) const {
    const int T = spec_.tiles;
    return x < 0 || y < 0 || x >= T || y >= T || wall_[y * T + x];
  }

 private:
  void Generate() {
    const int N = spec_.size, T = spec_.tiles;
    std::fill(wall_.begin(), wall_.end(), uint8_t{1});
    // Recursive backtracker over nodes; visited nodes are open tiles. fresh_ marks unvisited nodes
    // on an (N + 2)^2 grid with a border that never is, so the neighbour mask needs neither bounds
    // checks nor branches (the mispredicted branches were most of a reset).
    const int P = N + 2;
    std::fill(fresh_.begin(), fresh_.end(), uint8_t{0});
    for (int j = 0; j < N; ++j) std::fill(fresh_.begin() + (j + 1) * P + 1, fresh_.begin() + (j + 1) * P + 1 + N, uint8_t{1});
    const int step_p[4] = {-P, 1, P, -1};  // up, right, down, left (node grid)
    const int step_t[4] = {-T, 1, T, -1};  // the same on the tile grid
    int top = 0;
    const int start = static_cast<int>(rng_.UniformInt(static_cast<uint32_t>(N * N)));
    stack_[top] = (start / N + 1) * P + start % N + 1;
    stack_tile_[top++] = (2 * (start / N) + 1) * T + 2 * (start % N) + 1;
    fresh_[stack_[0]] = 0;
    wall_[stack_tile_[0]] = 0;
    while (top > 0) {
      const int p = stack_[top - 1], t = stack_tile_[top - 1];
      const unsigned mask = fresh_[p - P] | (fresh_[p + 1] << 1) | (fresh_[p + P] << 2) | (fresh_[p - 1] << 3);
      if (mask == 0) {
        --top;
        continue;
      }
      // The r-th of the unvisited neighbours, uniformly.
      unsigned r = rng_.UniformInt(static_cast<uint32_t>(__builtin_popcount(mask)));
      unsigned m = mask;
      while (r--) m &= m - 1;
      const int k = __builtin_ctz(m);
      wall_[t + step_t[k]] = 0;  // the passage
      const int np = p + step_p[k], nt = t + 2 * step_t[k];
      fresh_[np] = 0;
      wall_[nt] = 0;
      stack_[top] = np;
      stack_tile_[top++] = nt;
    }
    // Loops: open each remaining wall between two adjacent nodes with probability `loops`. Drawn as
    // geometric gaps between openings (the same law as one Bernoulli per wall, one draw per opening
    // instead of one per wall: that was a third of a reset).
    if (spec_.loops > 0) {
      const double log_q = spec_.loops < 1.0 ? std::log1p(-spec_.loops) : 0.0;
      auto gap = [&]() -> int64_t {
        if (spec_.loops >= 1.0) return 0;
        double u = rng_.Uniform();
        while (u <= 0.0) u = rng_.Uniform();
        return static_cast<int64_t>(std::floor(std::log(u) / log_q));
      };
      // The closed walls in scan order (row by row, east then south), gathered without branches.
      int closed = 0;
      for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) {
          const int east = (2 * j + 1) * T + 2 * i + 2, south = (2 * j + 2) * T + 2 * i + 1;
          candidates_[closed] = east;
          closed += (i + 1 < N) & wall_[east];
          candidates_[closed] = south;
          closed += (j + 1 < N) & wall_[south];
        }
      for (int64_t k = gap(); k < closed; k += 1 + gap()) wall_[candidates_[k]] = 0;
    }
    const int a = static_cast<int>(rng_.UniformInt(static_cast<uint32_t>(N * N)));
    int g = static_cast<int>(rng_.UniformInt(static_cast<uint32_t>(N * N - 1)));
    if (g >= a) ++g;
    x_ = 2 * (a % N) + 1;
    y_ = 2 * (a / N) + 1;
    gx_ = 2 * (g % N) + 1;
    gy_ = 2 * (g / N) + 1;
    steps_ = 0;
  }

  // Breadth-first over junction nodes (start and goal are nodes; a passage between two adjacent
  // nodes is two tiles).
  int ShortestPath() {
    const int N = spec_.size, T = spec_.tiles;
    std::fill(dist_.begin(), dist_.begin() + N * N, -1);
    const int start = (y_ / 2) * N + x_ / 2, goal = (gy_ / 2) * N + gx_ / 2;
    int head = 0, tail = 0;
    queue_[tail++] = start;
    dist_[start] = 0;
    static constexpr int kDi[4] = {0, 1, 0, -1}, kDj[4] = {-1, 0, 1, 0};
    while (head < tail) {
      const int c = queue_[head++], i = c % N, j = c / N;
      if (c == goal) return 2 * dist_[c];
      for (int k = 0; k < 4; ++k) {
        const int ni = i + kDi[k], nj = j + kDj[k];
        if (ni < 0 || nj < 0 || ni >= N || nj >= N || wall_[(2 * j + 1 + kDj[k]) * T + 2 * i + 1 + kDi[k]]) continue;
        const int n = nj * N + ni;
        if (dist_[n] >= 0) continue;
        dist_[n] = dist_[c] + 1;
        queue_[tail++] = n;
      }
    }
    return -1;
  }

  void Window(int cx, int cy, float* out) const {
    const int W = spec_.window, h = W / 2;
    for (int j = 0; j < W; ++j)
      for (int i = 0; i < W; ++i) {
        const int x = cx - h + i, y = cy - h + j;
        float* o = out + (j * W + i) * 2;
        o[0] = Wall(x, y) ? 1.f : 0.f;
        o[1] = (x == gx_ && y == gy_) ? 1.f : 0.f;
      }
  }

  void Write(const EnvIO& io) const {
    Window(x_, y_, io.obs);
    const float T = static_cast<float>(spec_.tiles);
    if (spec_.goal == GoalChannel::kRelative) {
      io.goal[0] = static_cast<float>(gx_ - x_) / T;
      io.goal[1] = static_cast<float>(gy_ - y_) / T;
    } else if (spec_.goal == GoalChannel::kImage) {
      Window(gx_, gy_, io.goal);
    }
  }

  void DrawMaze(render::Canvas& cv) const {
    const int T = spec_.tiles;
    cv.SetView(0, 0, T, T + 0.8);
    cv.Clear({0, 0, 0});
    for (int y = 0; y < T; ++y)
      for (int x = 0; x < T; ++x)
        if (Wall(x, y)) cv.Rect(x, T - 1 - y, x + 1, T - y, {0.13, 0.13, 0.75});
    cv.Circle(gx_ + 0.5, T - 1 - gy_ + 0.5, 0.3, {0.0, 1.0, 0.3});
  }

  const PacMan& spec_;
  std::vector<uint8_t> wall_;
  std::vector<int> dist_, queue_, stack_, stack_tile_, candidates_;
  std::vector<uint8_t> fresh_;
  int x_ = 1, y_ = 1, gx_ = 1, gy_ = 1, steps_ = 0;
};

scenarios::ScenarioPtr PacMan::Make(const Params& p, const std::string& path) {
  if (p.Int("window") % 2 == 0)
    throw ConfigError(JoinPath(path, "window"), "must be odd (the agent sits at its centre), got " +
                                                    std::to_string(p.Int("window")));
  const int N = static_cast<int>(p.Int("size")), W = static_cast<int>(p.Int("window"));
  ScenarioInfo info;
  info.name = "gridworld/pacman";
  AgentSpec a;
  a.name = "agent";
  a.observation = Space::Box({W * W * 2}, 0.f, 1.f);
  const std::string& g = p.Str("goal_channel");
  a.goal = g == "relative" ? Space::Box({2}, -1.f, 1.f) : Space::Box({g == "image" ? W * W * 2 : 0}, 0.f, 1.f);
  a.discrete_actions = Space::Discrete(4);
  info.agents = {a};
  info.max_episode_steps = p.Int("max_steps") > 0 ? static_cast<int>(p.Int("max_steps")) : 4 * N * N;
  info.metric_names = {"success", "shortest_path"};
  info.goal_doc = g == "relative" ? "goal position relative to the agent, [(gx-x)/T, (gy-y)/T]"
                  : g == "image"  ? "the window around the goal, [wall, goal] per tile"
                                  : "none";
  return scenarios::ScenarioPtr(new PacMan(std::move(info), p));
}

std::unique_ptr<scenarios::Env> PacMan::MakeEnv(uint64_t seed) const { return std::make_unique<PacManEnv>(*this, seed); }

}  // namespace

INFOBOT_REGISTER_SCENARIO(kPacManRegistered, "gridworld/pacman",
                          "MiniPacMan goal maze: corridors, junctions and dead ends; reach the goal",
                          PacManTable(), &PacMan::Make);

}  // namespace infobot::gridworld
