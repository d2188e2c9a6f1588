// gridworld/minigrid.h — the MiniGrid rules: cells, the agent, the seven actions, the egocentric
// view with MiniGrid's visibility sweep, and its (object, colour, state) encoding. The scenarios
// multiroom, findobj and ascii are generators on top of this core (grid_env.h); every rule here
// follows Farama MiniGrid (minigrid/core/*.py, minigrid/minigrid_env.py) and is pinned by a test in
// tests/gridworld/minigrid_test.cpp (shared/REFERENCE.md §3 lists them).
//
// Coordinates: x to the east (columns), y to the south (rows), (0, 0) the north-west corner, as in
// MiniGrid. Directions: 0 east (+x), 1 south (+y), 2 west, 3 north. Outside the grid is wall.
//
// Differences from MiniGrid, all deliberate:
//   - A box holds nothing: toggling it removes it (MiniGrid's Box(contains=None)); no level here puts
//     anything in a box.
//   - The generator is ours (rng.h), so a seed gives a different level than MiniGrid's seed; the
//     level distribution is the same (tests/gridworld/generators_test.cpp checks its invariants).
#pragma once

#include <cstdint>
#include <vector>

namespace infobot::gridworld {

// MiniGrid's OBJECT_TO_IDX, COLOR_TO_IDX and door STATE_TO_IDX.
enum ObjectId : uint8_t {
  kUnseen = 0, kEmpty = 1, kWall = 2, kFloor = 3, kDoor = 4, kKey = 5,
  kBall = 6, kBox = 7, kGoal = 8, kLava = 9, kAgentId = 10,
};
inline constexpr int kNumObjectIds = 11;
enum ColorId : uint8_t { kRed = 0, kGreen = 1, kBlue = 2, kPurple = 3, kYellow = 4, kGrey = 5 };
inline constexpr int kNumColors = 6;
enum DoorState : uint8_t { kDoorOpen = 0, kDoorClosed = 1, kDoorLocked = 2 };
inline constexpr int kNumStates = 3;
enum Action : int32_t { kTurnLeft = 0, kTurnRight = 1, kForward = 2, kPickup = 3, kDrop = 4, kToggle = 5, kDone = 6 };
inline constexpr int kNumActions = 7;

inline constexpr int kDirDx[4] = {1, 0, -1, 0};
inline constexpr int kDirDy[4] = {0, 1, 0, -1};

const char* ObjectName(int id);  // "wall", "door", ...
const char* ColorName(int id);   // "red", ...

// One cell. type kEmpty is MiniGrid's None. Walls are grey, goals green, lava red (their encode()).
struct Cell {
  uint8_t type = kEmpty;
  uint8_t color = 0;
  uint8_t state = 0;  // doors only: DoorState
  uint8_t pad = 0;    // keeps a cell 4 bytes (one load); always 0
  bool operator==(const Cell& o) const { return type == o.type && color == o.color && state == o.state; }
  bool operator!=(const Cell& o) const { return !(*this == o); }
};
inline Cell MakeWall() { return {kWall, kGrey, 0, 0}; }
inline Cell MakeGoal() { return {kGoal, kGreen, 0, 0}; }
inline Cell MakeLava() { return {kLava, kRed, 0, 0}; }
inline Cell MakeFloor() { return {kFloor, kBlue, 0, 0}; }
inline Cell MakeDoor(uint8_t color, uint8_t state) { return {kDoor, color, state, 0}; }
inline Cell MakeObject(uint8_t type, uint8_t color) { return {type, color, 0, 0}; }

// WorldObj.see_behind: walls and closed or locked doors are opaque.
inline bool SeeBehind(const Cell& c) { return !(c.type == kWall || (c.type == kDoor && c.state != kDoorOpen)); }
// WorldObj.can_overlap (None included): the agent may stand here.
inline bool CanOverlap(const Cell& c) {
  return c.type == kEmpty || c.type == kFloor || c.type == kGoal || c.type == kLava ||
         (c.type == kDoor && c.state == kDoorOpen);
}
inline bool CanPickup(const Cell& c) { return c.type == kKey || c.type == kBall || c.type == kBox; }

class Grid {
 public:
  Grid() = default;
  Grid(int width, int height) { Resize(width, height); }
  void Resize(int width, int height);  // all cells empty
  int width() const { return w_; }
  int height() const { return h_; }
  bool Inside(int x, int y) const { return x >= 0 && y >= 0 && x < w_ && y < h_; }
  // Outside the grid reads as a wall (Grid.slice's padding).
  Cell Get(int x, int y) const { return Inside(x, y) ? cells_[y * w_ + x] : MakeWall(); }
  void Set(int x, int y, Cell c) { cells_[y * w_ + x] = c; }
  void Clear() { for (auto& c : cells_) c = Cell{}; }
  // Grid.wall_rect: the border of the rectangle [x, x + w) x [y, y + h).
  void WallRect(int x, int y, int w, int h);
  const std::vector<Cell>& cells() const { return cells_; }
  std::vector<Cell>& cells() { return cells_; }

 private:
  int w_ = 0, h_ = 0;
  std::vector<Cell> cells_;
};

// What one step did.
struct StepOutcome {
  float reward = 0;
  bool terminated = false;
  bool reached_goal = false;
  bool entered_lava = false;
  bool picked_up = false;   // the pickup action took an object this step
  bool toggled_door = false;
};

// The agent in a grid: MiniGridEnv's state and step().
struct MiniGrid {
  Grid grid;
  int agent_x = 0, agent_y = 0, agent_dir = 0;
  Cell carrying;  // type kEmpty: carrying nothing
  int step_count = 0;
  int max_steps = 1;

  int FrontX() const { return agent_x + kDirDx[agent_dir]; }
  int FrontY() const { return agent_y + kDirDy[agent_dir]; }
  // MiniGridEnv._reward: 1 - 0.9 * step_count / max_steps.
  float SuccessReward() const {
    return 1.f - 0.9f * static_cast<float>(step_count) / static_cast<float>(max_steps);
  }
  // MiniGridEnv.step for one action (0..6). Counts the step; the time limit is the caller's.
  StepOutcome Step(int action);
};

// The egocentric view of V x V cells (V odd, >= 3): MiniGrid's gen_obs_grid. view[j * V + i] is the
// cell at view column i, row j, with the agent at (V / 2, V - 1) facing up (row 0 is farthest
// ahead); mask[j * V + i] != 0 where visible (Grid.process_vis). The agent's own cell shows what it
// carries (or empty). With see_through_walls every cell is visible.
void ComputeView(const MiniGrid& m, int view_size, bool see_through_walls, Cell* view, uint8_t* mask);

// Observation encodings of a view (or any V x V block of cells with a mask):
//   kIds     MiniGrid's image: 3 floats per cell (object, colour, state ids), invisible = (0, 0, 0).
//   kOneHot  the same triple one-hot: 11 + 6 + 3 = 20 floats per cell.
// The output order is MiniGrid's numpy order of the (V, V, C) image: out[(i * V + j) * C + c].
enum class Encoding { kIds, kOneHot };
int ChannelsPerCell(Encoding e);
void EncodeCells(const Cell* cells, const uint8_t* mask, int view_size, Encoding e, float* out);

}  // namespace infobot::gridworld
