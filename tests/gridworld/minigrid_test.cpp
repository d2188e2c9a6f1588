// tests/gridworld/minigrid_test.cpp — the MiniGrid rules of gridworld/minigrid.h, each pinned on a
// hand-built layout, and the egocentric view aligned with a line-by-line transcription of MiniGrid's
// gen_obs_grid (Grid.slice, rotate_left, process_vis) on random layouts.
#include "gridworld/minigrid.h"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "core/rng.h"

using namespace infobot;
using namespace infobot::gridworld;

namespace {

// '#' wall, '.' empty, 'D' closed door, 'd' open door, 'L' locked door (yellow), 'K' yellow key,
// 'k' red key, 'B' ball, 'X' box, 'G' goal, '~' lava; the agent is placed by the caller.
MiniGrid Build(const std::vector<std::string>& rows) {
  MiniGrid m;
  m.grid.Resize(static_cast<int>(rows[0].size()), static_cast<int>(rows.size()));
  for (int y = 0; y < m.grid.height(); ++y)
    for (int x = 0; x < m.grid.width(); ++x) {
      Cell c;
      switch (rows[y][x]) {
        case '#': c = MakeWall(); break;
        case 'D': c = MakeDoor(kBlue, kDoorClosed); break;
        case 'd': c = MakeDoor(kBlue, kDoorOpen); break;
        case 'L': c = MakeDoor(kYellow, kDoorLocked); break;
        case 'K': c = MakeObject(kKey, kYellow); break;
        case 'k': c = MakeObject(kKey, kRed); break;
        case 'B': c = MakeObject(kBall, kPurple); break;
        case 'X': c = MakeObject(kBox, kGreen); break;
        case 'G': c = MakeGoal(); break;
        case '~': c = MakeLava(); break;
        default: break;
      }
      m.grid.Set(x, y, c);
    }
  m.max_steps = 100;
  return m;
}

// Visibility of a 7x7 view as text: view row 0 (farthest) first, '1' visible.
std::string MaskText(const MiniGrid& m, int V) {
  std::vector<Cell> view(V * V);
  std::vector<uint8_t> mask(V * V);
  ComputeView(m, V, false, view.data(), mask.data());
  std::string s;
  for (int j = 0; j < V; ++j) {
    for (int i = 0; i < V; ++i) s += mask[j * V + i] ? '1' : '0';
    s += '\n';
  }
  return s;
}

// ---- a transcription of MiniGrid's gen_obs_grid, kept deliberately literal -----------------------
struct RefGrid {
  int w, h;
  std::vector<Cell> c;  // c[j * w + i]
  Cell get(int i, int j) const { return c[j * w + i]; }
  void set(int i, int j, Cell v) { c[j * w + i] = v; }
};
RefGrid RefSlice(const MiniGrid& m, int topX, int topY, int width, int height) {
  RefGrid g{width, height, std::vector<Cell>(width * height)};
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const int x = topX + i, y = topY + j;
      g.set(i, j, (x >= 0 && x < m.grid.width() && y >= 0 && y < m.grid.height()) ? m.grid.Get(x, y) : MakeWall());
    }
  return g;
}
RefGrid RefRotateLeft(const RefGrid& g) {
  RefGrid r{g.h, g.w, std::vector<Cell>(g.w * g.h)};
  for (int i = 0; i < g.w; ++i)
    for (int j = 0; j < g.h; ++j) r.set(j, r.h - 1 - i, g.get(i, j));
  return r;
}
void RefObs(const MiniGrid& m, int V, std::vector<Cell>& view, std::vector<uint8_t>& mask) {
  int topX, topY;
  const int ax = m.agent_x, ay = m.agent_y;
  if (m.agent_dir == 0) {
    topX = ax;
    topY = ay - V / 2;
  } else if (m.agent_dir == 1) {
    topX = ax - V / 2;
    topY = ay;
  } else if (m.agent_dir == 2) {
    topX = ax - V + 1;
    topY = ay - V / 2;
  } else {
    topX = ax - V / 2;
    topY = ay - V + 1;
  }
  RefGrid g = RefSlice(m, topX, topY, V, V);
  for (int k = 0; k < m.agent_dir + 1; ++k) g = RefRotateLeft(g);
  std::vector<std::vector<bool>> vis(V, std::vector<bool>(V, false));  // vis[i][j]
  vis[V / 2][V - 1] = true;
  for (int j = V - 1; j >= 0; --j) {
    for (int i = 0; i < V - 1; ++i) {
      if (!vis[i][j]) continue;
      if (!SeeBehind(g.get(i, j))) continue;
      vis[i + 1][j] = true;
      if (j > 0) {
        vis[i + 1][j - 1] = true;
        vis[i][j - 1] = true;
      }
    }
    for (int i = V - 1; i > 0; --i) {
      if (!vis[i][j]) continue;
      if (!SeeBehind(g.get(i, j))) continue;
      vis[i - 1][j] = true;
      if (j > 0) {
        vis[i - 1][j - 1] = true;
        vis[i][j - 1] = true;
      }
    }
  }
  g.set(V / 2, V - 1, m.carrying);
  view.assign(V * V, Cell{});
  mask.assign(V * V, 0);
  for (int j = 0; j < V; ++j)
    for (int i = 0; i < V; ++i) {
      view[j * V + i] = g.get(i, j);
      mask[j * V + i] = vis[i][j];
    }
}

}  // namespace

TEST_CASE("minigrid: ids and names follow MiniGrid's tables", "[minigrid]") {
  CHECK(kUnseen == 0);
  CHECK(kWall == 2);
  CHECK(kDoor == 4);
  CHECK(kGoal == 8);
  CHECK(kLava == 9);
  CHECK(kAgentId == 10);
  CHECK(std::string(ColorName(kGrey)) == "grey");
  CHECK(std::string(ObjectName(kBox)) == "box");
  CHECK(kDoorOpen == 0);
  CHECK(kDoorClosed == 1);
  CHECK(kDoorLocked == 2);
  // encode(): walls are grey, goals green, lava red.
  CHECK(MakeWall().color == kGrey);
  CHECK(MakeGoal().color == kGreen);
  CHECK(MakeLava().color == kRed);
}

TEST_CASE("minigrid: turning, moving forward, walls and closed doors block", "[minigrid]") {
  MiniGrid m = Build({"#####", "#..D#", "#####"});
  m.agent_x = 1, m.agent_y = 1, m.agent_dir = 0;
  m.Step(kTurnLeft);
  CHECK(m.agent_dir == 3);
  m.Step(kTurnRight);
  m.Step(kTurnRight);
  CHECK(m.agent_dir == 1);
  m.Step(kForward);  // south is a wall
  CHECK((m.agent_x == 1 && m.agent_y == 1));
  m.Step(kTurnLeft);
  m.Step(kForward);
  CHECK((m.agent_x == 2 && m.agent_y == 1));
  const StepOutcome o = m.Step(kForward);  // the closed door blocks
  CHECK((m.agent_x == 2 && !o.terminated));
  CHECK(m.step_count == 7);
  m.Step(kToggle);
  CHECK(m.grid.Get(3, 1).state == kDoorOpen);
  m.Step(kForward);  // an open door can be stood on
  CHECK(m.agent_x == 3);
}

TEST_CASE("minigrid: door toggling, locked doors need a key of their colour", "[minigrid]") {
  MiniGrid m = Build({"######", "#k.L.#", "######"});
  m.agent_x = 2, m.agent_y = 1, m.agent_dir = 0;
  StepOutcome o = m.Step(kToggle);
  CHECK(m.grid.Get(3, 1).state == kDoorLocked);  // no key
  CHECK(!o.toggled_door);
  m.Step(kTurnLeft), m.Step(kTurnLeft);
  o = m.Step(kPickup);  // the red key
  CHECK(o.picked_up);
  CHECK(m.carrying == MakeObject(kKey, kRed));
  CHECK(m.grid.Get(1, 1).type == kEmpty);
  m.Step(kTurnLeft), m.Step(kTurnLeft);
  m.Step(kToggle);
  CHECK(m.grid.Get(3, 1).state == kDoorLocked);  // wrong colour
  m.carrying = MakeObject(kKey, kYellow);
  o = m.Step(kToggle);
  CHECK(o.toggled_door);
  CHECK(m.grid.Get(3, 1).state == kDoorOpen);  // unlocked and opened
  CHECK(m.carrying.type == kKey);               // the key is kept
  m.Step(kToggle);
  CHECK(m.grid.Get(3, 1).state == kDoorClosed);  // an unlocked door now just closes
  m.Step(kToggle);
  CHECK(m.grid.Get(3, 1).state == kDoorOpen);
}

TEST_CASE("minigrid: pickup and drop", "[minigrid]") {
  MiniGrid m = Build({"#####", "#.BX#", "#...#", "#####"});
  m.agent_x = 1, m.agent_y = 1, m.agent_dir = 0;
  CHECK(m.Step(kPickup).picked_up);
  CHECK(m.carrying.type == kBall);
  m.Step(kForward);
  m.Step(kForward);  // now on (2, 1), facing the box
  CHECK(m.agent_x == 2);
  CHECK(!m.Step(kPickup).picked_up);  // hands full
  CHECK(m.grid.Get(3, 1).type == kBox);
  m.Step(kDrop);  // front is not empty: nothing
  CHECK(m.carrying.type == kBall);
  m.Step(kTurnRight);
  m.Step(kDrop);  // onto the empty cell below
  CHECK(m.carrying.type == kEmpty);
  CHECK(m.grid.Get(2, 2).type == kBall);
  m.Step(kTurnLeft);
  m.Step(kToggle);  // toggling an (empty) box removes it
  CHECK(m.grid.Get(3, 1).type == kEmpty);
  m.Step(kTurnLeft);
  CHECK(!m.Step(kPickup).picked_up);  // a wall cannot be picked up
}

TEST_CASE("minigrid: the goal ends with 1 - 0.9 steps/max_steps, lava with 0", "[minigrid]") {
  MiniGrid m = Build({"#####", "#..G#", "#~..#", "#####"});
  m.max_steps = 40;
  m.agent_x = 1, m.agent_y = 1, m.agent_dir = 0;
  CHECK(m.Step(kForward).reward == 0.f);
  const StepOutcome o = m.Step(kForward);
  CHECK(o.terminated);
  CHECK(o.reached_goal);
  CHECK(o.reward == Approx(1.0 - 0.9 * 2 / 40.0));
  CHECK(m.agent_x == 3);  // the agent moves onto the goal
  MiniGrid l = Build({"#####", "#..G#", "#~..#", "#####"});
  l.agent_x = 1, l.agent_y = 1, l.agent_dir = 1;
  const StepOutcome lava = l.Step(kForward);
  CHECK(lava.terminated);
  CHECK(lava.entered_lava);
  CHECK(lava.reward == 0.f);
  MiniGrid d = Build({"#####", "#..G#", "#####"});
  d.agent_x = 1, d.agent_y = 1, d.agent_dir = 0;
  const StepOutcome done = d.Step(kDone);
  CHECK(!done.terminated);
  CHECK(d.step_count == 1);
}

TEST_CASE("minigrid view: visibility around a wall corner", "[minigrid]") {
  // The agent faces north; a wall row with an opening at its east end, and behind it one more wall
  // cell. Light enters through the opening, reaches the row behind only east of that cell, and
  // then (MiniGrid's sweep runs along whole rows) bleeds across the farthest row.
  MiniGrid m = Build({
      "#######",
      "#.....#",
      "#..#..#",
      "#####.#",
      "#.....#",
      "#.....#",
      "#######",
  });
  m.agent_x = 3, m.agent_y = 5, m.agent_dir = 3;
  // 5x5 view: column i is world x = i + 1, row j is world y = j + 1.
  CHECK(MaskText(m, 5) ==
        "11111\n"
        "00111\n"
        "11111\n"
        "11111\n"
        "11111\n");
}

TEST_CASE("minigrid view: a closed door is opaque, an open one is not", "[minigrid]") {
  std::vector<std::string> rows = {
      "#######",
      "#.....#",
      "#.....#",
      "###D###",
      "#.....#",
      "#.....#",
      "#######",
  };
  MiniGrid m = Build(rows);
  m.agent_x = 3, m.agent_y = 5, m.agent_dir = 3;
  // 5x5 view: rows world y 1..5, columns world x 1..5.
  CHECK(MaskText(m, 5) ==
        "00000\n"
        "00000\n"
        "11111\n"
        "11111\n"
        "11111\n");
  m.grid.Set(3, 3, MakeDoor(kBlue, kDoorOpen));
  // Light passes the open door, spreads diagonally into the row beyond and then along it.
  CHECK(MaskText(m, 5) ==
        "11111\n"
        "11111\n"
        "11111\n"
        "11111\n"
        "11111\n");
}

TEST_CASE("minigrid view: encoding of cells, unseen cells and the carried object", "[minigrid]") {
  MiniGrid m = Build({"#####", "##D##", "#...#", "#####"});
  m.agent_x = 2, m.agent_y = 2, m.agent_dir = 3;
  m.carrying = MakeObject(kKey, kRed);
  const int V = 3;
  std::vector<Cell> view(9);
  std::vector<uint8_t> mask(9);
  ComputeView(m, V, false, view.data(), mask.data());
  std::vector<float> ids(V * V * 3);
  EncodeCells(view.data(), mask.data(), V, Encoding::kIds, ids.data());
  auto at = [&](int i, int j, int c) { return ids[(i * V + j) * 3 + c]; };  // MiniGrid's (i, j, c)
  // The agent's own cell (1, 2) shows the key it carries.
  CHECK(at(1, 2, 0) == kKey);
  CHECK(at(1, 2, 1) == kRed);
  // In front (1, 1): the closed blue door (4, 2, 1).
  CHECK(at(1, 1, 0) == kDoor);
  CHECK(at(1, 1, 1) == kBlue);
  CHECK(at(1, 1, 2) == kDoorClosed);
  // Beyond the closed door (1, 0): the outer wall, but hidden -> (0, 0, 0).
  CHECK(at(1, 0, 0) == kUnseen);
  CHECK(at(0, 0, 0) == kUnseen);
  // Walls encode as (2, grey, 0); visible empty cells as (1, 0, 0).
  CHECK(at(0, 1, 0) == kWall);
  CHECK(at(0, 1, 1) == kGrey);
  CHECK(at(0, 2, 0) == kEmpty);
  CHECK(at(0, 2, 1) == 0);
  CHECK(at(0, 2, 2) == 0);
  std::vector<float> hot(V * V * 20);
  EncodeCells(view.data(), mask.data(), V, Encoding::kOneHot, hot.data());
  const float* door = hot.data() + (1 * V + 1) * 20;
  CHECK(door[kDoor] == 1.f);
  CHECK(door[11 + kBlue] == 1.f);
  CHECK(door[17 + kDoorClosed] == 1.f);
  float sum = 0;
  for (int k = 0; k < 20; ++k) sum += door[k];
  CHECK(sum == 3.f);
}

TEST_CASE("minigrid view: equals the transcription of gen_obs_grid on random layouts", "[minigrid]") {
  Rng rng(7);
  int compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int w = 5 + static_cast<int>(rng.UniformInt(10)), h = 5 + static_cast<int>(rng.UniformInt(10));
    MiniGrid m;
    m.grid.Resize(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double u = rng.Uniform();
        Cell c;
        if (u < 0.25) c = MakeWall();
        else if (u < 0.30) c = MakeDoor(kRed, static_cast<uint8_t>(rng.UniformInt(3)));
        else if (u < 0.33) c = MakeObject(kBall, kBlue);
        else if (u < 0.35) c = MakeGoal();
        m.grid.Set(x, y, c);
      }
    m.agent_x = static_cast<int>(rng.UniformInt(w));
    m.agent_y = static_cast<int>(rng.UniformInt(h));
    m.grid.Set(m.agent_x, m.agent_y, Cell{});
    m.agent_dir = static_cast<int>(rng.UniformInt(4));
    if (rng.Bernoulli(0.3)) m.carrying = MakeObject(kKey, kGreen);
    for (int V : {3, 5, 7}) {
      std::vector<Cell> view(V * V), ref_view;
      std::vector<uint8_t> mask(V * V), ref_mask;
      ComputeView(m, V, false, view.data(), mask.data());
      RefObs(m, V, ref_view, ref_mask);
      for (int k = 0; k < V * V; ++k) {
        INFO("trial " << trial << " V " << V << " dir " << m.agent_dir << " cell " << k);
        REQUIRE(mask[k] == ref_mask[k]);
        REQUIRE(view[k] == ref_view[k]);
      }
      ++compared;
    }
  }
  CHECK(compared == 1200);
}

TEST_CASE("minigrid view: see_through_walls shows every cell", "[minigrid]") {
  MiniGrid m = Build({"#####", "#.#.#", "#...#", "#####"});
  m.agent_x = 1, m.agent_y = 2, m.agent_dir = 0;
  std::vector<Cell> view(9);
  std::vector<uint8_t> mask(9);
  ComputeView(m, 3, true, view.data(), mask.data());
  for (uint8_t v : mask) CHECK(v == 1);
}
