// tests/gridworld/generators_test.cpp — the level generators over thousands of seeds: MultiRoom
// (connected, N rooms, sizes in range, doors never on corners), FindObj (object room and distance,
// every room reachable, the agent's start), the MiniPacMan maze (connected, a tree without loops,
// junctions and dead ends), and the ascii map's parser.
#include <catch2/catch.hpp>
#include <deque>
#include <set>
#include <string>
#include <vector>

#include "gridworld/grid_env.h"
#include "core/error.h"
#include "scenarios/vector_env.h"

using namespace infobot;
using namespace infobot::gridworld;
using namespace infobot::scenarios;

namespace {

// One env instance with its own buffers.
struct One {
  ScenarioPtr s;
  std::unique_ptr<Env> env;
  std::vector<float> obs, goal, reward, metrics;
  std::vector<int32_t> act;
  EnvIO io;
  One(const std::string& name, const std::string& params, uint64_t seed) {
    s = MakeScenario(name, Json::parse(params));
    env = s->MakeEnv(seed);
    obs.resize(s->info().obs_size());
    goal.resize(s->info().goal_size());
    reward.resize(1);
    metrics.resize(s->info().metric_names.size());
    act.resize(1);
    io.obs = obs.data();
    io.goal = goal.data();
    io.reward = reward.data();
    io.metrics = metrics.data();
    io.discrete_actions = act.data();
    env->Reset(io);
  }
  const GridEnv& grid() const { return dynamic_cast<const GridEnv&>(*env); }
};

bool IsWall(const Grid& g, int x, int y) { return g.Get(x, y).type == kWall; }

// Cells reachable from (x, y) through non-wall cells; doors are passable unless `doors_block`.
std::vector<uint8_t> Flood(const Grid& g, int x0, int y0, bool doors_block) {
  std::vector<uint8_t> seen(g.width() * g.height(), 0);
  std::deque<std::pair<int, int>> q{{x0, y0}};
  seen[y0 * g.width() + x0] = 1;
  while (!q.empty()) {
    auto [x, y] = q.front();
    q.pop_front();
    const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (auto& n : nb) {
      if (!g.Inside(n[0], n[1]) || seen[n[1] * g.width() + n[0]]) continue;
      const Cell c = g.Get(n[0], n[1]);
      if (c.type == kWall || (doors_block && c.type == kDoor)) continue;
      seen[n[1] * g.width() + n[0]] = 1;
      q.push_back({n[0], n[1]});
    }
  }
  return seen;
}

// A door lies inside a straight wall: walls on both sides along it, open cells on both sides across.
bool DoorOnStraightWall(const Grid& g, int x, int y) {
  const bool horizontal = IsWall(g, x - 1, y) && IsWall(g, x + 1, y) && !IsWall(g, x, y - 1) && !IsWall(g, x, y + 1);
  const bool vertical = IsWall(g, x, y - 1) && IsWall(g, x, y + 1) && !IsWall(g, x - 1, y) && !IsWall(g, x + 1, y);
  return horizontal || vertical;
}

}  // namespace

TEST_CASE("multiroom: every level is a connected chain of N rooms, doors never on corners", "[gridworld][multiroom]") {
  struct Config {
    int n, s, seeds;
  };
  for (const Config c : {Config{2, 4, 1500}, Config{4, 5, 1500}, Config{6, 10, 1500}, Config{3, 4, 500}}) {
    const std::string params =
        "{\"num_rooms\": " + std::to_string(c.n) + ", \"max_room_size\": " + std::to_string(c.s) + "}";
    for (int seed = 0; seed < c.seeds; ++seed) {
      One one("gridworld/multiroom", params, seed);
      const MiniGrid& m = one.grid().state();
      const Grid& g = m.grid;
      INFO("N" << c.n << " S" << c.s << " seed " << seed);
      REQUIRE(g.width() == 25);
      REQUIRE(one.s->info().max_episode_steps == 20 * c.n);
      REQUIRE(g.Get(m.agent_x, m.agent_y).type == kEmpty);
      const Cell goal = g.Get(one.grid().target_x(), one.grid().target_y());
      REQUIRE(goal.type == kGoal);
      // Doors: N - 1, closed, each inside a straight wall; consecutive colours differ is checked
      // through the chain below.
      int doors = 0;
      for (int y = 0; y < g.height(); ++y)
        for (int x = 0; x < g.width(); ++x)
          if (g.Get(x, y).type == kDoor) {
            ++doors;
            REQUIRE(g.Get(x, y).state == kDoorClosed);
            REQUIRE(DoorOnStraightWall(g, x, y));
          }
      REQUIRE(doors == c.n - 1);
      // Connected: the goal and every door are reachable from the agent.
      const std::vector<uint8_t> reach = Flood(g, m.agent_x, m.agent_y, false);
      REQUIRE(reach[one.grid().target_y() * 25 + one.grid().target_x()]);
      // With the doors shut, the reachable cells fall into exactly N rooms, each of interior size
      // within [2, S - 2] per side.
      std::vector<uint8_t> assigned(625, 0);
      int rooms = 0;
      for (int y = 0; y < 25; ++y)
        for (int x = 0; x < 25; ++x) {
          if (!reach[y * 25 + x] || assigned[y * 25 + x] || g.Get(x, y).type == kDoor) continue;
          const std::vector<uint8_t> room = Flood(g, x, y, true);
          int x0 = 99, x1 = -1, y0 = 99, y1 = -1;
          for (int k = 0; k < 625; ++k)
            if (room[k]) {
              assigned[k] = 1;
              x0 = std::min(x0, k % 25), x1 = std::max(x1, k % 25);
              y0 = std::min(y0, k / 25), y1 = std::max(y1, k / 25);
            }
          REQUIRE(x1 - x0 + 1 >= 2);
          REQUIRE(x1 - x0 + 1 <= c.s - 2);
          REQUIRE(y1 - y0 + 1 >= 2);
          REQUIRE(y1 - y0 + 1 <= c.s - 2);
          ++rooms;
        }
      REQUIRE(rooms == c.n);
    }
  }
}

namespace {
// The colours of a MultiRoom level's doors in chain order (by BFS distance from the agent).
std::vector<int> DoorColours(const std::string& params, int seed) {
  One o("gridworld/multiroom", params, seed);
  const Grid& g = o.grid().state().grid;
  std::vector<std::pair<int, int>> order;  // (distance, colour)
  std::vector<int> dist(625, -1);
  std::deque<int> q{o.grid().state().agent_y * 25 + o.grid().state().agent_x};
  dist[q.front()] = 0;
  while (!q.empty()) {
    const int k = q.front();
    q.pop_front();
    const int x = k % 25, y = k / 25;
    if (g.Get(x, y).type == kDoor) order.push_back({dist[k], g.Get(x, y).color});
    const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (auto& n : nb)
      if (g.Inside(n[0], n[1]) && dist[n[1] * 25 + n[0]] < 0 && !IsWall(g, n[0], n[1])) {
        dist[n[1] * 25 + n[0]] = dist[k] + 1;
        q.push_back(n[1] * 25 + n[0]);
      }
  }
  std::sort(order.begin(), order.end());
  std::vector<int> colours;
  for (const auto& d : order) colours.push_back(d.second);
  return colours;
}
}  // namespace

TEST_CASE("multiroom: door colours change from door to door, the goal channel points at the goal", "[gridworld][multiroom]") {
  One one("gridworld/multiroom", R"({"num_rooms": 6, "max_room_size": 6, "goal_channel": "relative"})", 3);
  const GridEnv& e = one.grid();
  CHECK(one.goal[0] == Approx((e.target_x() - e.state().agent_x) / 25.0));
  CHECK(one.goal[1] == Approx((e.target_y() - e.state().agent_y) / 25.0));
  int same = 0, doors = 0;
  for (int seed = 0; seed < 300; ++seed) {
    const auto c = DoorColours(R"({"num_rooms": 6, "max_room_size": 6})", seed);
    for (size_t i = 1; i < c.size(); ++i, ++doors) same += c[i] == c[i - 1];
  }
  CHECK(doors > 1000);
  CHECK(same == 0);
}

// MiniGrid's rule (multiroom.py): the first door's colour is uniform over COLOR_NAMES (six), every
// later door's uniform over the five colours other than the previous door's.
TEST_CASE("multiroom: every door's colour follows MiniGrid's draw, value by value", "[gridworld][multiroom]") {
  std::vector<int> first(kNumColors, 0);
  std::vector<std::vector<int>> next(kNumColors, std::vector<int>(kNumColors, 0));
  int levels = 0, outside = 0;
  for (int seed = 0; seed < 2400; ++seed) {
    const auto c = DoorColours(R"({"num_rooms": 6, "max_room_size": 6})", seed);
    if (c.empty()) continue;
    ++levels;
    for (int v : c) outside += v < 0 || v >= kNumColors;
    if (outside > 0) break;
    ++first[c[0]];
    for (size_t i = 1; i < c.size(); ++i) ++next[c[i - 1]][c[i]];
  }
  REQUIRE(outside == 0);  // no colour id outside MiniGrid's six (id 6 would read as the "open" state)
  REQUIRE(levels > 2000);
  for (int v = 0; v < kNumColors; ++v) {
    INFO("first door, colour " << v);
    CHECK(static_cast<double>(first[v]) / levels == Approx(1.0 / 6).margin(0.03));
  }
  for (int p = 0; p < kNumColors; ++p) {
    int total = 0;
    for (int v = 0; v < kNumColors; ++v) total += next[p][v];
    REQUIRE(total > 1000);
    for (int v = 0; v < kNumColors; ++v) {
      INFO("previous colour " << p << ", next colour " << v << ": " << next[p][v] << " of " << total);
      if (v == p)
        CHECK(next[p][v] == 0);
      else
        CHECK(static_cast<double>(next[p][v]) / total == Approx(0.2).margin(0.04));
    }
  }
}

TEST_CASE("multiroom: an impossible chain is a clear configuration error", "[gridworld][multiroom]") {
  try {
    MakeScenario("gridworld/multiroom", Json::parse(R"({"num_rooms": 40, "max_room_size": 10, "grid_size": 12})"));
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("/scenario/params/num_rooms") != std::string::npos);
    CHECK(std::string(e.what()).find("lower num_rooms or raise grid_size") != std::string::npos);
  }
  CHECK_THROWS_WITH(MakeScenario("gridworld/multiroom", Json::parse(R"({"view_size": 4})")),
                    Catch::Contains("/scenario/params/view_size") && Catch::Contains("odd"));
}

TEST_CASE("findobj: the object, the doors and the start follow BabyAI's rules", "[gridworld][findobj]") {
  for (const std::string room : {"outer", "any"}) {
    int in_centre = 0;
    for (int S : {5, 7}) {
      const int s = S - 1, side = 3 * s + 1, centre = s + S / 2;
      const std::string params = "{\"room_size\": " + std::to_string(S) + ", \"object_room\": \"" + room + "\"}";
      for (int seed = 0; seed < 1000; ++seed) {
        One one("gridworld/findobj", params, seed);
        const MiniGrid& m = one.grid().state();
        const Grid& g = m.grid;
        INFO(room << " S" << S << " seed " << seed);
        REQUIRE(g.width() == side);
        REQUIRE(one.s->info().max_episode_steps == 20 * S * S);
        int objects = 0, doors = 0, ox = -1, oy = -1;
        for (int y = 0; y < side; ++y)
          for (int x = 0; x < side; ++x) {
            const Cell c = g.Get(x, y);
            if (CanPickup(c)) ++objects, ox = x, oy = y;
            if (c.type == kDoor) {
              ++doors;
              REQUIRE(c.state == kDoorClosed);
              REQUIRE(DoorOnStraightWall(g, x, y));
            }
          }
        REQUIRE(objects == 1);
        REQUIRE((ox == one.grid().target_x() && oy == one.grid().target_y()));
        REQUIRE(std::abs(ox - centre) + std::abs(oy - centre) >= 2);
        const bool centre_room = ox / s == 1 && oy / s == 1;
        if (room == "outer") REQUIRE(!centre_room);
        in_centre += centre_room;
        // The goal channel "object": type one-hot then colour one-hot.
        const Cell obj = g.Get(ox, oy);
        REQUIRE(one.goal[obj.type - kKey] == 1.f);
        REQUIRE(one.goal[3 + obj.color] == 1.f);
        // At least the 8 doors of a spanning tree, at most one per shared wall.
        REQUIRE(doors >= 8);
        REQUIRE(doors <= 12);
        // The agent: in the centre room, not facing an object (the check runs before the doors
        // are added, so it may face a door); every room reachable.
        REQUIRE(m.agent_x / s == 1);
        REQUIRE(m.agent_y / s == 1);
        const Cell front = g.Get(m.FrontX(), m.FrontY());
        REQUIRE((front.type == kEmpty || front.type == kWall || front.type == kDoor));
        const std::vector<uint8_t> reach = Flood(g, m.agent_x, m.agent_y, false);
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i) REQUIRE(reach[(j * s + 1) * side + i * s + 1]);
      }
    }
    // BabyAI's rule draws the centre room one time in nine (some of its cells are excluded).
    if (room == "any") CHECK(in_centre > 100);
    if (room == "outer") CHECK(in_centre == 0);
  }
}

TEST_CASE("findobj: picking the object up succeeds with MiniGrid's reward", "[gridworld][findobj]") {
  // Walk a seeded level with a scripted search: turn and pick up whenever the object is in front.
  int successes = 0;
  for (int seed = 0; seed < 50; ++seed) {
    One one("gridworld/findobj", R"({"room_size": 5})", seed);
    const GridEnv& e = one.grid();
    // Put the agent on a free cell next to the object, facing it.
    MiniGrid& m = dynamic_cast<GridEnv&>(*one.env).mutable_state();
    const int ox = e.target_x(), oy = e.target_y();
    for (int d = 0; d < 4; ++d) {
      const int ax = ox - kDirDx[d], ay = oy - kDirDy[d];
      if (m.grid.Get(ax, ay).type != kEmpty) continue;
      m.agent_x = ax, m.agent_y = ay, m.agent_dir = d;
      one.act[0] = kForward;  // into the object: blocked, one step spent
      CHECK(!one.env->Step(one.io));
      one.act[0] = kPickup;
      const bool done = one.env->Step(one.io);
      CHECK(done);
      CHECK(one.metrics[0] == 1.f);
      CHECK(one.reward[0] == Approx(1.0 - 0.9 * 2 / 500.0));
      ++successes;
      break;
    }
  }
  CHECK(successes > 40);
}

TEST_CASE("pacman: connected mazes with junctions and dead ends, a tree without loops", "[gridworld][pacman]") {
  for (const int N : {6, 11}) {
    for (const double loops : {0.0, 0.1}) {
      int junctions = 0, dead_ends = 0;
      for (int seed = 0; seed < 500; ++seed) {
        const std::string params = "{\"size\": " + std::to_string(N) + ", \"loops\": " + std::to_string(loops) + "}";
        One one("gridworld/pacman", params, seed);
        const int T = 2 * N + 1;
        int ax = 0, ay = 0;
        REQUIRE(one.env->AgentCell(0, &ax, &ay));
        INFO("N" << N << " loops " << loops << " seed " << seed);
        std::vector<uint8_t> open(T * T), seen(T * T);
        int open_tiles = 0;
        for (int y = 0; y < T; ++y)
          for (int x = 0; x < T; ++x) {
            open[y * T + x] = one.env->CellLabel(x, y) != "wall";
            open_tiles += open[y * T + x];
            const std::string l = one.env->CellLabel(x, y);
            junctions += l == "junction";
            dead_ends += l == "dead end";
          }
        // The border is wall; every open tile is reachable from the agent.
        for (int k = 0; k < T; ++k) REQUIRE(!open[k]);
        std::deque<int> q{ay * T + ax};
        seen[ay * T + ax] = 1;
        int reached = 1;
        while (!q.empty()) {
          const int k = q.front();
          q.pop_front();
          for (int d : {1, -1, T, -T})
            if (open[k + d] && !seen[k + d]) seen[k + d] = 1, ++reached, q.push_back(k + d);
        }
        REQUIRE(reached == open_tiles);
        if (loops == 0.0) REQUIRE(open_tiles == 2 * N * N - 1);  // N^2 nodes, N^2 - 1 passages
        REQUIRE(one.metrics[1] > 0);                               // shortest path; the goal is elsewhere
      }
      CHECK(junctions > 500);
      CHECK(dead_ends > 500);
    }
  }
}

TEST_CASE("pacman: moves, walls and the goal reward", "[gridworld][pacman]") {
  One one("gridworld/pacman", R"({"size": 6, "window": 3})", 5);
  int x = 0, y = 0;
  one.env->AgentCell(0, &x, &y);
  // The window's centre is the agent's own (open) tile.
  CHECK(one.obs[(1 * 3 + 1) * 2] == 0.f);
  // Follow the BFS shortest path using the observation-free labels: breadth-first over tiles.
  const int T = 13;
  std::vector<int> prev(T * T, -1);
  std::deque<int> q{y * T + x};
  prev[y * T + x] = y * T + x;
  const int gx = static_cast<int>(std::lround(x + one.goal[0] * T)), gy = static_cast<int>(std::lround(y + one.goal[1] * T));
  while (!q.empty()) {
    const int k = q.front();
    q.pop_front();
    for (int d : {1, -1, T, -T})
      if (prev[k + d] < 0 && one.env->CellLabel((k + d) % T, (k + d) / T) != "wall") prev[k + d] = k, q.push_back(k + d);
  }
  std::vector<int> path;
  for (int k = gy * T + gx; k != y * T + x; k = prev[k]) path.push_back(k);
  CHECK(static_cast<float>(path.size()) == one.metrics[1]);
  bool done = false;
  for (int i = static_cast<int>(path.size()) - 1; i >= 0; --i) {
    int cx = 0, cy = 0;
    one.env->AgentCell(0, &cx, &cy);
    const int d = path[i] - (cy * T + cx);
    one.act[0] = d == -T ? 0 : d == 1 ? 1 : d == T ? 2 : 3;
    done = one.env->Step(one.io);
    CHECK(one.reward[0] == (i == 0 ? 1.f : 0.f));
  }
  CHECK(done);
  CHECK(one.metrics[0] == 1.f);
}

TEST_CASE("ascii: the legend, colours and the map's errors", "[gridworld][ascii]") {
  One one("gridworld/ascii",
          R"({"map": "#######|#>.L.G#|#K..D.#|#######", "colors": ".......|...r...|.r..b..|.......", "goal_channel": "relative"})",
          0);
  const MiniGrid& m = one.grid().state();
  CHECK((m.agent_x == 1 && m.agent_y == 1 && m.agent_dir == 0));
  CHECK(m.grid.Get(3, 1) == MakeDoor(kRed, kDoorLocked));
  CHECK(m.grid.Get(1, 2) == MakeObject(kKey, kRed));
  CHECK(m.grid.Get(4, 2) == MakeDoor(kBlue, kDoorClosed));
  CHECK(one.goal[0] == Approx(4 / 7.0));
  auto err = [](const std::string& params) {
    try {
      MakeScenario("gridworld/ascii", Json::parse(params));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(err(R"({"map": "#####|#>?G#|#####"})"), Catch::Contains("/scenario/params/map") && Catch::Contains("unknown cell '?' at row 1, column 2"));
  CHECK_THAT(err(R"({"map": "#####|#>.G#|####"})"), Catch::Contains("row 2 has 4 cells but row 0 has 5"));
  CHECK_THAT(err(R"({"map": "#####|#>.<#|#####", "goal_channel": "none"})"), Catch::Contains("second agent at row 1, column 3"));
  CHECK_THAT(err(R"({"map": "#####|#..G#|#####"})"), Catch::Contains("no agent"));
  CHECK_THAT(err(R"({"map": "#####|#>..#|#####"})"), Catch::Contains("0 goals (G)") && Catch::Contains("goal_channel"));
  CHECK_THAT(err(R"({"map": "#####|#>.G#|#####", "colors": "..|.."})"), Catch::Contains("/scenario/params/colors"));
  CHECK_THAT(err(R"({"mapp": "x"})"), Catch::Contains("mapp") && Catch::Contains("map"));
}

TEST_CASE("ascii: lava ends the episode with zero reward and the lava metric", "[gridworld][ascii]") {
  One one("gridworld/ascii", R"({"map": "#####|#>~G#|#####"})", 0);
  one.act[0] = kForward;
  CHECK(one.env->Step(one.io));
  CHECK(one.reward[0] == 0.f);
  CHECK(one.metrics[0] == 0.f);
  CHECK(one.metrics[1] == 1.f);
}
