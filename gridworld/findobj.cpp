// gridworld/findobj.cpp — "gridworld/findobj": BabyAI's FindObjS{S} (minigrid/envs/babyai/other.py
// on RoomGrid, minigrid/core/roomgrid.py).
//
// A 3 x 3 grid of rooms of side S (walls shared, grid side 3 * (S - 1) + 1). Generation, as BabyAI:
//   1. walls of every room; one candidate door position per shared wall, drawn uniformly among the
//      wall's cells that are not corners (RoomGrid's door_pos, drawn row by row: east, then south);
//   2. one object of a random type (key, ball, box) and colour, on a free cell of its room that is
//      at Manhattan distance >= 2 from the grid centre (RoomGrid's reject_next_to);
//   3. the agent on a random free cell of the centre room with a random direction, redrawn until
//      the cell in front of it is empty or a wall;
//   4. connect_all: closed, unlocked doors of random colours at random (room, side) pairs until
//      every room is reachable from the centre.
// The object's room (`object_room`): "outer" draws one of the eight outer rooms (the InfoBot paper:
// "a randomly chosen outer room", the default); "any" draws among all nine (BabyAI's rule).
// Success: picking the object up (reward 1 - 0.9 * steps / max_steps, terminates). max_steps =
// 20 * S^2 unless given. The goal channel "object" is the object's type and colour (BabyAI's
// mission names only the type: "pick up the {type}").
//
// Metrics: success.
#include <cstdlib>
#include <string>

#include "gridworld/grid_env.h"
#include "core/error.h"

namespace infobot::gridworld {

using scenarios::ParamTable;
using scenarios::Params;
using scenarios::ScenarioInfo;

namespace {

ParamTable FindObjTable() {
  ParamTable t;
  t.Int("room_size", 5, 4, 20, "side S of each of the 3 x 3 rooms, walls included (FindObjS5: 5)")
      .Choice("object_room", "outer", {"outer", "any"},
              "room of the object: one of the eight outer rooms (the paper), or any of nine (BabyAI)")
      .Int("max_steps", 0, 0, 1000000, "episode limit; 0 = 20 * room_size^2 (BabyAI's)");
  AddGridParams(t, 7, {"object", "relative", "egocentric", "image", "none"}, "object");
  return t;
}

class FindObj : public GridScenario {
 public:
  static scenarios::ScenarioPtr Make(const Params& p, const std::string& path);
  std::unique_ptr<scenarios::Env> MakeEnv(uint64_t seed) const override;
  int room_size;
  bool outer_only;

 private:
  FindObj(ScenarioInfo info, Params params, GridOptions o) : GridScenario(std::move(info), std::move(params), o) {
    room_size = static_cast<int>(this->params().Int("room_size"));
    outer_only = this->params().Str("object_room") == "outer";
  }
};

class FindObjEnv : public GridEnv {
 public:
  FindObjEnv(const FindObj& spec, uint64_t seed) : GridEnv(spec, seed), spec_(spec) {}

  std::string CellLabel(int x, int y) const override {
    const int s = spec_.room_size - 1;
    const Cell c = m_.grid.Get(x, y);
    if (c.type == kDoor) return "door";
    if (c.type == kWall || c.type != kEmpty) return GridEnv::CellLabel(x, y);
    return (x / s == 1 && y / s == 1) ? "centre room" : "outer room";
  }

 protected:
  void Generate() override {
    const int S = spec_.room_size, s = S - 1, side = 3 * s + 1;
    m_.grid.Resize(side, side);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) m_.grid.WallRect(i * s, j * s, S, S);
    // Candidate door positions: [room j][room i][side], sides east, south, west, north.
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const int xl = i * s + 1, yl = j * s + 1, xm = i * s + S - 1, ym = j * s + S - 1;
        if (i < 2) door_[j][i][0] = {xm, Rand(yl, ym - 1)};
        if (j < 2) door_[j][i][1] = {Rand(xl, xm - 1), ym};
        if (i > 0) door_[j][i][2] = door_[j][i - 1][0];
        if (j > 0) door_[j][i][3] = door_[j - 1][i][1];
      }
    // RoomGrid puts the agent at the grid centre, facing east, before the mission is generated.
    const int centre = s + S / 2;
    m_.agent_x = m_.agent_y = centre;
    m_.agent_dir = 0;
    int ri = 1, rj = 1;
    if (spec_.outer_only) {
      int k = Rand(0, 7);
      if (k >= 4) ++k;  // skip the centre room (index 4 of 0..8)
      ri = k % 3;
      rj = k / 3;
    } else {
      ri = Rand(0, 2);
      rj = Rand(0, 2);
    }
    static constexpr uint8_t kTypes[3] = {kKey, kBall, kBox};
    const Cell obj = MakeObject(kTypes[Rand(0, 2)], static_cast<uint8_t>(Rand(0, kNumColors - 1)));
    auto near_centre = [&](int x, int y) { return std::abs(x - centre) + std::abs(y - centre) < 2; };
    int ox = 0, oy = 0;
    if (!PlaceInRect(m_, rng_, ri * s, rj * s, S, S, 1000, near_centre, &ox, &oy))
      throw RuntimeError("gridworld/findobj: could not place the object (room_size too small?)");
    m_.grid.Set(ox, oy, obj);
    target_x_ = ox;
    target_y_ = oy;
    target_ = obj;
    // RoomGrid.place_agent(1, 1): redraw until the agent does not face an object.
    auto none = [](int, int) { return false; };
    for (;;) {
      m_.agent_x = m_.agent_y = -1;
      int ax = 0, ay = 0;
      INFOBOT_CHECK(PlaceInRect(m_, rng_, s, s, S, S, 1000, none, &ax, &ay));
      m_.agent_x = ax;
      m_.agent_y = ay;
      m_.agent_dir = Rand(0, 3);
      const Cell front = m_.grid.Get(m_.FrontX(), m_.FrontY());
      if (front.type == kEmpty || front.type == kWall) break;
    }
    ConnectAll();
  }

  bool AfterStep(int action, const StepOutcome& o, float* reward, float* metrics) override {
    (void)action;
    // PickupInstr: success when the pickup action takes the object (the only one in the level).
    if (o.picked_up && m_.carrying == target_) {
      *reward = m_.SuccessReward();
      metrics[0] = 1.f;
      return true;
    }
    return o.terminated;
  }

 private:
  struct Pos {
    int x = -1, y = -1;
  };
  int Rand(int lo, int hi) { return rng_.UniformRange(lo, hi); }

  // RoomGrid.connect_all with unlocked doors of random colours.
  void ConnectAll() {
    bool has[3][3][4] = {};
    static constexpr int kDi[4] = {1, 0, -1, 0}, kDj[4] = {0, 1, 0, -1};
    for (int iter = 0;; ++iter) {
      if (iter > 5000) throw RuntimeError("gridworld/findobj: connect_all failed after 5000 iterations");
      // Rooms reachable from the centre through the doors added so far.
      bool reach[3][3] = {};
      int stack[40][2], top = 0, count = 0;  // each room pushes at most 4
      stack[top][0] = 1;
      stack[top++][1] = 1;
      while (top > 0) {
        --top;
        const int i = stack[top][0], j = stack[top][1];
        if (reach[j][i]) continue;
        reach[j][i] = true;
        ++count;
        for (int k = 0; k < 4; ++k)
          if (has[j][i][k] && !reach[j + kDj[k]][i + kDi[k]]) {
            stack[top][0] = i + kDi[k];
            stack[top++][1] = j + kDj[k];
          }
      }
      if (count == 9) return;
      const int i = Rand(0, 2), j = Rand(0, 2), k = Rand(0, 3);
      const int ni = i + kDi[k], nj = j + kDj[k];
      if (ni < 0 || nj < 0 || ni > 2 || nj > 2) continue;  // no neighbour on that side
      if (has[j][i][k]) continue;
      const uint8_t color = static_cast<uint8_t>(Rand(0, kNumColors - 1));
      const Pos p = door_[j][i][k];
      m_.grid.Set(p.x, p.y, MakeDoor(color, kDoorClosed));
      has[j][i][k] = true;
      has[nj][ni][(k + 2) % 4] = true;
    }
  }

  const FindObj& spec_;
  Pos door_[3][3][4];
};

scenarios::ScenarioPtr FindObj::Make(const Params& p, const std::string& path) {
  CheckGridParams(p, path);
  GridOptions o = ReadGridOptions(p);
  const int S = static_cast<int>(p.Int("room_size"));
  o.max_steps = p.Int("max_steps") > 0 ? static_cast<int>(p.Int("max_steps")) : 20 * S * S;
  o.width = o.height = 3 * (S - 1) + 1;
  ScenarioInfo info;
  info.name = "gridworld/findobj";
  info.agents = {GridAgentSpec(o)};
  info.max_episode_steps = o.max_steps;
  info.metric_names = {"success"};
  info.goal_doc = GridGoalDoc(o);
  return scenarios::ScenarioPtr(new FindObj(std::move(info), p, o));
}

std::unique_ptr<scenarios::Env> FindObj::MakeEnv(uint64_t seed) const {
  return std::make_unique<FindObjEnv>(*this, seed);
}

}  // namespace

INFOBOT_REGISTER_SCENARIO(kFindObjRegistered, "gridworld/findobj",
                          "BabyAI FindObjS{S}: 3x3 rooms joined by closed doors; pick up the one object",
                          FindObjTable(), &FindObj::Make);

}  // namespace infobot::gridworld
