// gridworld/multiroom.cpp — "gridworld/multiroom": MiniGrid's MultiRoom (minigrid/envs/multiroom.py).
//
// A chain of `num_rooms` rooms in a `grid_size`^2 grid (25 in MiniGrid), each entered through a
// closed door on a wall of the previous room; the goal is in the last room. The level generator is
// MiniGrid's, rule for rule:
//   - room sides are drawn in [4, max_room_size] independently for x and y;
//   - the first room's top-left corner is drawn in [0, grid_size - 3]^2; each later room is placed
//     against the exit door of the previous one, at a random offset along that wall such that the
//     door is never at one of its corners;
//   - a room that leaves the grid (x + w > G, or y + h >= G: MiniGrid's asymmetric test) or
//     overlaps any room but the previous one (MiniGrid's half-open overlap test) is rejected; up to
//     8 exit doors (on a wall other than the entry wall) are tried for the next room;
//   - the longest chain of such attempts is kept until one has num_rooms rooms;
//   - door colours: uniform among the five colours other than the previous door's;
//   - the agent goes on a random free cell of the first room with a random direction, the goal on
//     a random free cell of the last.
// max_steps = 20 * num_rooms unless given. Upstream's registered MultiRoom-N4-S5 builds 6 rooms (a
// known bug of its registration); here num_rooms is what you get.
//
// Metrics: success (reached the goal), rooms_reached (how many rooms of the chain the agent has
// stood in, counting the first; a measure of exploration).
#include <algorithm>
#include <vector>

#include "gridworld/grid_env.h"
#include "core/error.h"

namespace infobot::gridworld {

using scenarios::ParamTable;
using scenarios::Params;
using scenarios::ScenarioInfo;

namespace {

ParamTable MultiRoomTable() {
  ParamTable t;
  t.Int("num_rooms", 2, 1, 40, "rooms in the chain (MiniGrid's N)")
      .Int("max_room_size", 4, 4, 30, "largest room side, walls included (MiniGrid's S; the smallest is 4)")
      .Int("grid_size", 25, 6, 64, "side of the square grid")
      .Int("max_steps", 0, 0, 1000000, "episode limit; 0 = 20 * num_rooms (MiniGrid's)");
  AddGridParams(t, 3, {"relative", "egocentric", "image", "none"}, "relative");
  return t;
}

struct Room {
  int x, y, w, h;
  int entry_x, entry_y;
};

class MultiRoom : public GridScenario {
 public:
  static scenarios::ScenarioPtr Make(const Params& p, const std::string& path);
  std::unique_ptr<scenarios::Env> MakeEnv(uint64_t seed) const override;
  int num_rooms, max_room, grid;

 private:
  MultiRoom(ScenarioInfo info, Params params, GridOptions o) : GridScenario(std::move(info), std::move(params), o) {
    num_rooms = static_cast<int>(this->params().Int("num_rooms"));
    max_room = static_cast<int>(this->params().Int("max_room_size"));
    grid = static_cast<int>(this->params().Int("grid_size"));
  }
};

class MultiRoomEnv : public GridEnv {
 public:
  MultiRoomEnv(const MultiRoom& spec, uint64_t seed) : GridEnv(spec, seed), spec_(spec) {
    rooms_.reserve(spec.num_rooms);
    attempt_.reserve(spec.num_rooms);
    room_of_.assign(static_cast<size_t>(spec.grid) * spec.grid, -1);
  }

  // The rooms of the current level (for tests).
  const std::vector<Room>& rooms() const { return rooms_; }

  std::string CellLabel(int x, int y) const override {
    return m_.grid.Get(x, y).type == kDoor ? "door" : GridEnv::CellLabel(x, y);
  }

 protected:
  void Generate() override {
    const int G = spec_.grid, N = spec_.num_rooms;
    rooms_.clear();
    int tries = 0;
    while (static_cast<int>(rooms_.size()) < N) {
      if (++tries > kMaxChainTries)
        throw RuntimeError("gridworld/multiroom: no chain of " + std::to_string(N) + " rooms of side <= " +
                           std::to_string(spec_.max_room) + " found in a " + std::to_string(G) + "x" +
                           std::to_string(G) + " grid after " + std::to_string(kMaxChainTries) +
                           " tries; lower num_rooms or raise grid_size");
      attempt_.clear();
      const int ex = Rand(0, G - 2), ey = Rand(0, G - 2);  // MiniGrid draws both in [0, width - 2)
      PlaceRoom(N, /*entry_wall=*/2, ex, ey);
      if (attempt_.size() > rooms_.size()) rooms_.swap(attempt_);
    }
    m_.grid.Resize(G, G);
    std::fill(room_of_.begin(), room_of_.end(), int8_t{-1});
    int prev_color = -1;
    for (size_t k = 0; k < rooms_.size(); ++k) {
      const Room& r = rooms_[k];
      m_.grid.WallRect(r.x, r.y, r.w, r.h);
      for (int y = r.y + 1; y < r.y + r.h - 1; ++y)
        for (int x = r.x + 1; x < r.x + r.w - 1; ++x) room_of_[y * G + x] = static_cast<int8_t>(k);
      if (k > 0) {
        // MiniGrid's draw: uniform over the six colours for the first door, over the five other
        // than the previous door's after it (drawn among five, then stepped over the previous).
        int color = Rand(0, prev_color >= 0 ? kNumColors - 2 : kNumColors - 1);
        if (prev_color >= 0 && color >= prev_color) ++color;
        m_.grid.Set(r.entry_x, r.entry_y, MakeDoor(static_cast<uint8_t>(color), kDoorClosed));
        room_of_[r.entry_y * G + r.entry_x] = static_cast<int8_t>(k);
        prev_color = color;
      }
    }
    const Room& first = rooms_.front();
    const Room& last = rooms_.back();
    auto any = [](int, int) { return false; };
    m_.agent_x = m_.agent_y = -1;
    int ax = 0, ay = 0, gx = 0, gy = 0;
    INFOBOT_CHECK(PlaceInRect(m_, rng_, first.x, first.y, first.w, first.h, 1 << 20, any, &ax, &ay));
    m_.agent_x = ax;
    m_.agent_y = ay;
    m_.agent_dir = Rand(0, 3);
    INFOBOT_CHECK(PlaceInRect(m_, rng_, last.x, last.y, last.w, last.h, 1 << 20, any, &gx, &gy));
    m_.grid.Set(gx, gy, MakeGoal());
    target_x_ = gx;
    target_y_ = gy;
    target_ = MakeGoal();
    reached_ = 1;
  }

  bool AfterStep(int action, const StepOutcome& o, float* reward, float* metrics) override {
    const int k = room_of_[m_.agent_y * spec_.grid + m_.agent_x];
    if (k + 1 > reached_) reached_ = k + 1;
    metrics[1] = static_cast<float>(reached_);
    return GridEnv::AfterStep(action, o, reward, metrics);
  }

  void SaveExtra(scenarios::StateWriter& w) const override {
    for (int8_t k : room_of_) w.Put(k);
    w.Put(reached_);
  }
  void LoadExtra(scenarios::StateReader& r) override {
    for (int8_t& k : room_of_) k = r.GetIn<int8_t>("multiroom room index", -1, static_cast<int8_t>(std::min(spec_.num_rooms - 1, 127)));
    reached_ = r.GetIn("multiroom rooms reached", 0, spec_.num_rooms);
  }

 private:
  static constexpr int kMaxChainTries = 100000;
  int Rand(int lo, int hi) { return rng_.UniformRange(lo, hi); }  // inclusive (MiniGrid's _rand_int(lo, hi + 1))

  // MultiRoomEnv._placeRoom, on attempt_.
  bool PlaceRoom(int num_left, int entry_wall, int ex, int ey) {
    const int G = spec_.grid;
    const int w = Rand(4, spec_.max_room), h = Rand(4, spec_.max_room);
    int x = 0, y = 0;
    if (attempt_.empty()) {
      x = ex;
      y = ey;
    } else if (entry_wall == 0) {  // entry door on this room's east wall
      x = ex - w + 1;
      y = Rand(ey - h + 2, ey - 1);
    } else if (entry_wall == 1) {  // south wall
      x = Rand(ex - w + 2, ex - 1);
      y = ey - h + 1;
    } else if (entry_wall == 2) {  // west wall
      x = ex;
      y = Rand(ey - h + 2, ey - 1);
    } else {  // north wall
      x = Rand(ex - w + 2, ex - 1);
      y = ey;
    }
    if (x < 0 || y < 0) return false;
    if (x + w > G || y + h >= G) return false;
    for (size_t k = 0; k + 1 < attempt_.size(); ++k) {
      const Room& r = attempt_[k];
      const bool apart = x + w < r.x || r.x + r.w <= x || y + h < r.y || r.y + r.h <= y;
      if (!apart) return false;
    }
    attempt_.push_back({x, y, w, h, ex, ey});
    if (num_left == 1) return true;
    for (int i = 0; i < 8; ++i) {
      int exit_wall = Rand(0, 2);  // one of the three walls other than the entry wall
      if (exit_wall >= entry_wall) ++exit_wall;
      int dx = 0, dy = 0;
      if (exit_wall == 0) {
        dx = x + w - 1;
        dy = y + Rand(1, h - 2);
      } else if (exit_wall == 1) {
        dx = x + Rand(1, w - 2);
        dy = y + h - 1;
      } else if (exit_wall == 2) {
        dx = x;
        dy = y + Rand(1, h - 2);
      } else {
        dx = x + Rand(1, w - 2);
        dy = y;
      }
      if (PlaceRoom(num_left - 1, (exit_wall + 2) % 4, dx, dy)) break;
    }
    return true;
  }

  const MultiRoom& spec_;
  std::vector<Room> rooms_, attempt_;
  std::vector<int8_t> room_of_;
  int reached_ = 1;
};

scenarios::ScenarioPtr MultiRoom::Make(const Params& p, const std::string& path) {
  CheckGridParams(p, path);
  if (p.Int("max_room_size") >= p.Int("grid_size"))
    throw ConfigError(JoinPath(path, "max_room_size"), "must be smaller than grid_size (" +
                                                           std::to_string(p.Int("grid_size")) + "), got " +
                                                           std::to_string(p.Int("max_room_size")));
  GridOptions o = ReadGridOptions(p);
  const int N = static_cast<int>(p.Int("num_rooms"));
  o.max_steps = p.Int("max_steps") > 0 ? static_cast<int>(p.Int("max_steps")) : 20 * N;
  o.width = o.height = static_cast<int>(p.Int("grid_size"));
  ScenarioInfo info;
  info.name = "gridworld/multiroom";
  info.agents = {GridAgentSpec(o)};
  info.max_episode_steps = o.max_steps;
  info.metric_names = {"success", "rooms_reached"};
  info.goal_doc = GridGoalDoc(o);
  auto s = std::shared_ptr<MultiRoom>(new MultiRoom(std::move(info), p, o));
  // A configuration with no possible chain would spin in Reset: find out now.
  try {
    auto env = s->MakeEnv(0x5eed);
    std::vector<float> obs(s->info().obs_size()), goal(s->info().goal_size()), metrics(2);
    scenarios::EnvIO io;
    io.obs = obs.data();
    io.goal = goal.data();
    io.metrics = metrics.data();
    env->Reset(io);
  } catch (const RuntimeError& e) {
    throw ConfigError(JoinPath(path, "num_rooms"), e.what());
  }
  return s;
}

std::unique_ptr<scenarios::Env> MultiRoom::MakeEnv(uint64_t seed) const {
  return std::make_unique<MultiRoomEnv>(*this, seed);
}

}  // namespace

INFOBOT_REGISTER_SCENARIO(kMultiRoomRegistered, "gridworld/multiroom",
                          "MiniGrid MultiRoom: a chain of rooms joined by closed doors, goal in the last room",
                          MultiRoomTable(), &MultiRoom::Make);

}  // namespace infobot::gridworld
