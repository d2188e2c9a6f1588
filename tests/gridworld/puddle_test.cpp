// tests/gridworld/puddle_test.cpp — the puddle world's rules, each pinned: the carving walk and the
// object placement against the reference's rule, every template's goal on hand-made maps, every
// instruction re-read by an independent interpreter (exactly one reachable cell), the split, the
// token encoding, the exact optimal return by hand, and the episode (rewards, quality, checkpoint).
// Longer than our usual file (about 580 lines): the independent interpreter and the hand-made-map
// helpers at the top serve both the rule tests and the episode tests below them.
#include "gridworld/puddle.h"

#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <sstream>

#include "gridworld/puddle_world.h"
#include "scenarios/vector_env.h"

using namespace infobot;
using namespace infobot::gridworld::puddle;

namespace {

Map Blank(int n) {
  Map m;
  m.size = n;
  m.water.assign(static_cast<size_t>(n * n), 0);
  m.object.assign(static_cast<size_t>(n * n), kNoObject);
  return m;
}
void Put(Map* m, int x, int y, int object) { m->object[static_cast<size_t>(y * m->size + x)] = static_cast<int8_t>(object); }
void Wet(Map* m, int x, int y) { m->water[static_cast<size_t>(y * m->size + x)] = 1; }

// The unique objects in row 0 at x = 0..5 need a map of at least 6; tests place them where stated.
void PlaceUniques(Map* m, int y) {
  for (int u = 0; u < kUnique; ++u) Put(m, u, y, u);
}

const Instruction* Find(const std::vector<Instruction>& list, const std::string& text) {
  for (const auto& in : list)
    if (in.Text() == text) return &in;
  return nullptr;
}

int ObjectByName(const std::string& w) {
  for (int o = 0; o < kObjects; ++o)
    if (w == ObjectName(o)) return o;
  return -1;
}

// An independent reading of an instruction's words: the set of cells it names on `m`.
std::set<std::pair<int, int>> Interpret(const Map& m, const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  std::set<std::pair<int, int>> out;
  auto ok = [&](int x, int y) { return m.Inside(x, y) && !m.Water(x, y); };
  REQUIRE(w.size() >= 4);
  REQUIRE((w[0] == "go" && w[1] == "to" && w[2] == "the"));
  if (w.back() == "corner") {
    const int x = w[4] == "left" ? 0 : m.size - 1, y = w[3] == "top" ? 0 : m.size - 1;
    if (ok(x, y)) out.insert({x, y});
    return out;
  }
  const int object = ObjectByName(w.back());
  REQUIRE(object >= 0);
  // The cells of the referenced object (all of them for a plain repeatable name, the extremes' holders otherwise).
  std::vector<std::pair<int, int>> holders;
  for (int y = 0; y < m.size; ++y)
    for (int x = 0; x < m.size; ++x)
      if (m.Object(x, y) == object) holders.push_back({x, y});
  const std::string& before = w[w.size() - 2];
  if (before.size() > 4 && before.substr(before.size() - 4) == "most") {
    if (holders.size() < 3) return out;
    auto key = [&](const std::pair<int, int>& c) {
      if (before == "northernmost") return -c.second;
      if (before == "southernmost") return c.second;
      if (before == "westernmost") return -c.first;
      return c.first;
    };
    int best = -1000;
    for (const auto& c : holders) best = std::max(best, key(c));
    std::vector<std::pair<int, int>> top;
    for (const auto& c : holders)
      if (key(c) == best) top.push_back(c);
    holders = top;
  }
  int dx = 0, dy = 0;
  if (w[3] == "cell") {
    int count = 1;
    for (size_t i = 4; i + 2 < w.size(); ++i) {
      const std::string& t = w[i];
      if (t == "one") count = 1;
      else if (t == "two") count = 2;
      else if (t == "above") dy = -count, count = 1;
      else if (t == "below") dy = count, count = 1;
      else if (t == "left") dx = -count, count = 1;
      else if (t == "right") dx = count, count = 1;
    }
  }
  for (const auto& c : holders)
    if (ok(c.first + dx, c.second + dy)) out.insert({c.first + dx, c.second + dy});
  return out;
}

}  // namespace

TEST_CASE("puddle carving: one stroke is the reference's rectangle, widths 2 or 3 across and 2..8 along", "[puddle]") {
  MapRules rules;
  rules.size = 20;
  rules.carve_steps = 1;
  Map m = Blank(20);
  std::map<int, int> across, along;
  Rng rng(7);
  int inner = 0;
  for (int i = 0; i < 20000; ++i) {
    CarveWalk(rules, rng, &m);
    int x0 = 99, x1 = -1, y0 = 99, y1 = -1, cells = 0;
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 20; ++x)
        if (!m.Water(x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y), ++cells;
    REQUIRE(cells == (x1 - x0 + 1) * (y1 - y0 + 1));  // one full rectangle
    if (x0 == 0 || y0 == 0 || x1 == 19 || y1 == 19) continue;  // clamped by an edge
    ++inner;
    const int w = x1 - x0 + 1, h = y1 - y0 + 1;
    // Which side is "along" is ambiguous only for a 2x2 or 3x3 box (w+1 across, l+1 along).
    const int a = std::min(w, h), b = std::max(w, h);
    if (a <= 3) ++across[a], ++along[b];
  }
  REQUIRE(inner > 10000);
  for (const auto& [k, v] : across) CHECK((k == 2 || k == 3));
  for (const auto& [k, v] : along) CHECK((k >= 2 && k <= 8));
  CHECK(along.count(8) == 1);  // the longest stroke, 7 cells beyond the walker
  CHECK(across[2] > 0);
  CHECK(across[3] > 0);
}

TEST_CASE("puddle maps: 6 unique objects once each, 8..11 repeatables of 4 kinds uniformly, all on grass", "[puddle]") {
  MapRules rules;
  Map m;
  Rng rng(11);
  std::map<int, int> count_share;
  int kind_count[kObjects] = {};
  const int maps = 4000;
  for (int i = 0; i < maps; ++i) {
    GenerateMap(rules, rng, &m);
    int seen[kObjects] = {}, repeatables = 0;
    for (int y = 0; y < m.size; ++y)
      for (int x = 0; x < m.size; ++x) {
        const int o = m.Object(x, y);
        if (o == kNoObject) continue;
        REQUIRE_FALSE(m.Water(x, y));
        REQUIRE((o >= 0 && o < kObjects));
        ++seen[o];
        if (o >= kUnique) ++repeatables, ++kind_count[o];
      }
    for (int u = 0; u < kUnique; ++u) REQUIRE(seen[u] == 1);
    ++count_share[repeatables];
  }
  REQUIRE(count_share.size() == 4);
  for (int k = 8; k <= 11; ++k) CHECK(count_share[k] == Approx(maps / 4.0).margin(maps * 0.03));
  int total = 0;
  for (int o = kUnique; o < kObjects; ++o) total += kind_count[o];
  for (int o = kUnique; o < kObjects; ++o) CHECK(kind_count[o] == Approx(total / 4.0).margin(total * 0.02));
}

TEST_CASE("puddle local templates: each offset's goal on a hand-made map, water and the edge excluded", "[puddle]") {
  Map m = Blank(10);
  Put(&m, 4, 4, 4);  // the heart (object 4) at (4, 4)
  for (int u = 0, x = 0; u < kUnique; ++u, x += 1)
    if (u != 4) Put(&m, x, 9, u);
  Wet(&m, 5, 4);  // one right of the heart is water
  std::vector<Instruction> list;
  ListInstructions(m, true, false, Split::kAll, &list);
  auto goal = [&](const std::string& t) {
    const Instruction* in = Find(list, t);
    REQUIRE(in != nullptr);
    return std::make_pair(in->goal_x, in->goal_y);
  };
  CHECK(goal("go to the heart") == std::make_pair(4, 4));
  CHECK(goal("go to the cell two above and one left of the heart") == std::make_pair(3, 2));
  CHECK(goal("go to the cell one below the heart") == std::make_pair(4, 5));
  CHECK(goal("go to the cell two right of the heart") == std::make_pair(6, 4));
  CHECK(goal("go to the cell two below and two left of the heart") == std::make_pair(2, 6));
  CHECK(Find(list, "go to the cell one right of the heart") == nullptr);      // water
  CHECK(Find(list, "go to the cell one below the triangle") == nullptr);  // off the map (the triangle is on row 9)
  int heart = 0;
  for (const auto& in : list) heart += in.object == 4;
  CHECK(heart == 24);  // 25 offsets less the water cell
}

TEST_CASE("puddle global templates: extremes, their neighbours and corners; ties and thin kinds dropped", "[puddle]") {
  Map m = Blank(10);
  PlaceUniques(&m, 9);
  const int rock = kUnique + 0, tree = kUnique + 1, horse = kUnique + 2;
  Put(&m, 2, 1, rock), Put(&m, 7, 3, rock), Put(&m, 4, 6, rock);        // three rocks
  Put(&m, 1, 2, tree), Put(&m, 8, 2, tree), Put(&m, 5, 5, tree);        // trees: two share the top row
  Put(&m, 3, 3, horse), Put(&m, 6, 6, horse);                           // only two horses
  Wet(&m, 9, 0);                                                         // the top right corner is water
  std::vector<Instruction> list;
  ListInstructions(m, false, true, Split::kAll, &list);
  auto goal = [&](const std::string& t) {
    const Instruction* in = Find(list, t);
    REQUIRE(in != nullptr);
    return std::make_pair(in->goal_x, in->goal_y);
  };
  CHECK(goal("go to the northernmost rock") == std::make_pair(2, 1));
  CHECK(goal("go to the southernmost rock") == std::make_pair(4, 6));
  CHECK(goal("go to the easternmost rock") == std::make_pair(7, 3));
  CHECK(goal("go to the westernmost rock") == std::make_pair(2, 1));
  CHECK(goal("go to the cell above the northernmost rock") == std::make_pair(2, 0));
  CHECK(goal("go to the cell left of the easternmost rock") == std::make_pair(6, 3));
  CHECK(goal("go to the cell below the southernmost tree") == std::make_pair(5, 6));
  CHECK(Find(list, "go to the northernmost tree") == nullptr);  // a tie between two trees
  CHECK(goal("go to the westernmost tree") == std::make_pair(1, 2));
  CHECK(Find(list, "go to the northernmost horse") == nullptr);  // fewer than three horses
  CHECK(goal("go to the top left corner") == std::make_pair(0, 0));
  CHECK(goal("go to the bottom right corner") == std::make_pair(9, 9));
  CHECK(Find(list, "go to the top right corner") == nullptr);  // water
}

TEST_CASE("puddle instructions: on generated maps every one names exactly one cell, not water, by an independent reading",
          "[puddle]") {
  MapRules rules;
  Map m;
  Rng rng(3);
  std::vector<Instruction> list;
  size_t seen = 0;
  for (int i = 0; i < 300; ++i) {
    GenerateMap(rules, rng, &m);
    ListInstructions(m, true, true, Split::kAll, &list);
    for (const auto& in : list) {
      const auto cells = Interpret(m, in.Text());
      REQUIRE(cells.size() == 1);
      REQUIRE(*cells.begin() == std::make_pair(in.goal_x, in.goal_y));
      REQUIRE_FALSE(m.Water(in.goal_x, in.goal_y));
      ++seen;
    }
  }
  CHECK(seen > 300 * 50);
}

TEST_CASE("puddle split: 30 of 150 local and 16 of 80 global combinations held out, plus one corner", "[puddle]") {
  int local = 0, global = 0;
  for (int u = 0; u < kUnique; ++u)
    for (int k = 0; k < kLocalTemplates; ++k) {
      Instruction in;
      in.kind = Kind::kLocal, in.template_id = k, in.object = u;
      local += in.held_out();
    }
  for (int r = 0; r < kRepeatable; ++r)
    for (int t = 0; t < 20; ++t) {
      Instruction in;
      in.kind = Kind::kGlobal, in.template_id = t, in.object = kUnique + r;
      global += in.held_out();
    }
  CHECK(local == 30);
  CHECK(global == 16);
  for (int c = 0; c < 4; ++c) {
    Instruction in;
    in.kind = Kind::kGlobal, in.template_id = 20 + c;
    CHECK(in.held_out() == (c == 3));
  }
  // The lists by split partition the whole list on a generated map.
  MapRules rules;
  Map m;
  Rng rng(5);
  GenerateMap(rules, rng, &m);
  std::vector<Instruction> all, train, test;
  ListInstructions(m, true, true, Split::kAll, &all);
  ListInstructions(m, true, true, Split::kTrain, &train);
  ListInstructions(m, true, true, Split::kTest, &test);
  CHECK(train.size() + test.size() == all.size());
  for (const auto& in : train) CHECK_FALSE(in.held_out());
  for (const auto& in : test) CHECK(in.held_out());
}

TEST_CASE("puddle tokens: ids from the vocabulary, 0 after the last word, the longest fits L", "[puddle]") {
  const auto& v = Vocabulary();
  // The ids are part of every trained encoder (and listed in docs/grids.md): pinned in order.
  const std::vector<std::string> pinned = {
      "<pad>", "go", "to", "the", "cell", "of", "and", "one", "two", "above", "below", "left", "right", "top", "bottom",
      "corner", "northernmost", "southernmost", "westernmost", "easternmost", "triangle", "star", "diamond", "circle",
      "heart", "spade", "rock", "tree", "horse", "house"};
  CHECK(v == pinned);
  CHECK(v[0] == "<pad>");
  CHECK(std::set<std::string>(v.begin(), v.end()).size() == v.size());
  for (size_t i = 0; i < v.size(); ++i) CHECK(WordId(v[i]) == static_cast<int>(i));
  CHECK(WordId("elephant") == -1);
  Map m = Blank(10);
  PlaceUniques(&m, 5);
  std::vector<Instruction> list;
  ListInstructions(m, true, false, Split::kAll, &list);
  const Instruction* in = Find(list, "go to the cell two above and two left of the diamond");
  REQUIRE(in != nullptr);
  CHECK(in->length == kMaxLength);
  in = Find(list, "go to the star");
  REQUIRE(in != nullptr);
  CHECK(in->length == 4);
  CHECK(in->tokens[0] == WordId("go"));
  CHECK(in->tokens[3] == WordId("star"));
  for (int i = 4; i < kMaxLength; ++i) CHECK(in->tokens[static_cast<size_t>(i)] == 0);
}

TEST_CASE("puddle optimal return: value iteration matches the hand-computed best path", "[puddle]") {
  Map m = Blank(5);
  for (int y = 0; y < 4; ++y) Wet(&m, 2, y);  // a water wall at x = 2 with a gap at the bottom
  Returns ret;                                // goal 3, water -1
  std::vector<double> v, scratch;
  const double g = 0.9;
  OptimalReturns(m, 4, 0, ret, g, 50, &v, &scratch);
  // From (0, 0): straight through one water cell (entered at step 2) and 4 steps in all:
  // -1 * g + 3 * g^3 = 1.287; around the wall 12 steps: 3 g^11 = 0.941. The straight path wins.
  CHECK(v[0] == Approx(-g + 3 * g * g * g).epsilon(1e-12));
  // From (3, 0): one step.
  CHECK(v[3] == Approx(3.0).epsilon(1e-12));
  // From (0, 4) (bottom left): the gap path, 4 right + 4 up = 8 steps on grass: 3 g^7; through
  // water instead is no shorter.
  CHECK(v[20] == Approx(3 * std::pow(g, 7)).epsilon(1e-12));
  // A horizon too short to reach the goal: the best is 0 (stay on grass).
  OptimalReturns(m, 4, 0, ret, g, 3, &v, &scratch);
  CHECK(v[0] == Approx(0.0).margin(1e-12));
  ret.step_cost = 0.1;  // a step cost now makes waiting worse than walking
  OptimalReturns(m, 4, 0, ret, g, 50, &v, &scratch);
  CHECK(v[3] == Approx(2.9).epsilon(1e-6));  // float rewards
}

namespace {
struct Episode {
  infobot::scenarios::ScenarioPtr s;
  infobot::scenarios::VectorEnv env;
  explicit Episode(const Json& p) : s(infobot::scenarios::MakeScenario("gridworld/puddle", p)), env(s, 1, 42) { env.Reset(); }
};
}  // namespace

TEST_CASE("puddle episode: greedy on the exact values is optimal (quality 1); the goal channel carries the words",
          "[puddle]") {
  for (const char* kinds : {"local", "global"}) {
    Episode e(Json{{"instructions", kinds}, {"max_steps", 60}});
    const auto& spec = static_cast<const gridworld::Puddle&>(*e.s);
    for (int episode = 0; episode < 20; ++episode) {
      // Read the state back from the observation: the map's water and objects, the agent.
      const float* obs = e.env.obs();
      Map m = Blank(10);
      int ax = -1, ay = -1;
      for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) {
          const float* c = obs + (y * 10 + x) * gridworld::Puddle::kChannels;
          if (c[0] == 1.f) Wet(&m, x, y);
          for (int o = 0; o < kObjects; ++o)
            if (c[1 + o] == 1.f) Put(&m, x, y, o);
          if (c[11] == 1.f) ax = x, ay = y;
        }
      REQUIRE(ax >= 0);
      const float* goal = e.env.goal();
      const int length = static_cast<int>(goal[kMaxLength]);
      std::string text;
      for (int i = 0; i < kMaxLength; ++i) {
        if (i < length) text += (i ? " " : "") + Vocabulary()[static_cast<size_t>(goal[i])];
        else REQUIRE(goal[i] == 0.f);
      }
      const auto cells = Interpret(m, text);
      REQUIRE(cells.size() == 1);
      const auto [gx, gy] = *cells.begin();
      std::vector<double> v, scratch;
      OptimalReturns(m, gx, gy, spec.returns(), 0.9, 60, &v, &scratch);
      REQUIRE(v[static_cast<size_t>(ay * 10 + ax)] > 0);  // the start is one where reaching the goal pays
      OptimalReturns(m, gx, gy, spec.returns(), 0.9, 59, &v, &scratch);  // what follows the first step
      for (int t = 0; t < 60; ++t) {
        int pick = 0;
        double q_best = -1e300;
        for (int a = 0; a < 4; ++a) {
          int nx = ax + kMoveDx[a], ny = ay + kMoveDy[a];
          if (!m.Inside(nx, ny)) nx = ax, ny = ay;
          const bool at_goal = nx == gx && ny == gy;
          const double q = spec.returns().Enter(m, nx, ny, gx, gy) + (at_goal ? 0.0 : 0.9 * v[static_cast<size_t>(ny * 10 + nx)]);
          if (q > q_best + 1e-12) q_best = q, pick = a;
        }
        e.env.discrete_actions()[0] = pick;
        int nx = ax + kMoveDx[pick], ny = ay + kMoveDy[pick];
        if (m.Inside(nx, ny)) ax = nx, ay = ny;
        e.env.Step();
        OptimalReturns(m, gx, gy, spec.returns(), 0.9, 60 - t - 2, &v, &scratch);  // the horizon shrinks
        if (e.env.episode_done()[0]) break;
      }
      REQUIRE(e.env.episode_done()[0]);
      CHECK(e.env.terminated()[0]);
      const auto& names = e.s->info().metric_names;
      const size_t quality = static_cast<size_t>(std::find(names.begin(), names.end(), "quality") - names.begin());
      const size_t local = static_cast<size_t>(std::find(names.begin(), names.end(), "local") - names.begin());
      CHECK(e.env.episode_metrics()[quality] == Approx(1.0).epsilon(1e-5));
      CHECK(e.env.episode_metrics()[0] == 1.f);
      CHECK(e.env.episode_metrics()[local] == (std::string(kinds) == "local" ? 1.f : 0.f));
    }
  }
}

namespace {
// The state of instance 0 read back from its whole-map observation (hwc).
struct Seen {
  Map m = Blank(10);
  int ax = -1, ay = -1;
};
Seen Read(const float* obs) {
  Seen r;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      const float* c = obs + (y * 10 + x) * gridworld::Puddle::kChannels;
      if (c[0] == 1.f) Wet(&r.m, x, y);
      for (int o = 0; o < kObjects; ++o)
        if (c[1 + o] == 1.f) Put(&r.m, x, y, o);
      if (c[11] == 1.f) r.ax = x, r.ay = y;
    }
  return r;
}
size_t Metric(const infobot::scenarios::ScenarioPtr& s, const char* name) {
  const auto& names = s->info().metric_names;
  return static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}
}  // namespace

TEST_CASE("puddle episode: a wall bump stays, water pays its penalty, a detour's quality is its return over the optimum",
          "[puddle]") {
  Episode e(Json{{"instructions", "both"}, {"max_steps", 100}});
  const auto& spec = static_cast<const gridworld::Puddle&>(*e.s);
  Rng rng(1);
  int checked = 0, wet_steps = 0;
  for (int episode = 0; episode < 30; ++episode) {
    Seen st = Read(e.env.obs());
    const float* goal = e.env.goal();
    std::string text;
    for (int i = 0; i < static_cast<int>(goal[kMaxLength]); ++i)
      text += (i ? " " : "") + Vocabulary()[static_cast<size_t>(goal[i])];
    const auto [gx, gy] = *Interpret(st.m, text).begin();
    std::vector<double> v, scratch;
    OptimalReturns(st.m, gx, gy, spec.returns(), 0.9, 100, &v, &scratch);
    const double optimal = v[static_cast<size_t>(st.ay * 10 + st.ax)];
    double ret = 0, disc = 1;
    int water = 0;
    for (int t = 0; t < 100; ++t) {
      const int a = static_cast<int>(rng.UniformInt(4));  // a random walk: a detour
      int nx = st.ax + kMoveDx[a], ny = st.ay + kMoveDy[a];
      if (!st.m.Inside(nx, ny)) nx = st.ax, ny = st.ay;  // the bump: stays
      const bool wet = st.m.Water(nx, ny), at_goal = nx == gx && ny == gy;
      e.env.discrete_actions()[0] = a;
      e.env.Step();
      const float want = (wet ? -1.f : 0.f) + (at_goal ? 3.f : 0.f);
      REQUIRE(e.env.reward()[0] == want);
      ret += disc * want, disc *= 0.9, water += wet;
      st.ax = nx, st.ay = ny;
      if (e.env.episode_done()[0]) break;
      REQUIRE(Read(e.env.obs()).ax == nx);
      REQUIRE(Read(e.env.obs()).ay == ny);
    }
    REQUIRE(e.env.episode_done()[0]);
    CHECK(e.env.episode_metrics()[Metric(e.s, "quality")] == Approx(ret / optimal).epsilon(1e-5));
    CHECK(e.env.episode_metrics()[Metric(e.s, "water_steps")] == static_cast<float>(water));
    CHECK(e.env.episode_metrics()[Metric(e.s, "success")] == (e.env.terminated()[0] ? 1.f : 0.f));
    ++checked, wet_steps += water;
  }
  CHECK(checked == 30);
  CHECK(wet_steps > 0);
}

TEST_CASE("puddle checkpoint: a state saved mid-episode ends with the same quality, measured from the episode's start",
          "[puddle]") {
  auto s = infobot::scenarios::MakeScenario("gridworld/puddle", Json{{"max_steps", 200}});
  infobot::scenarios::VectorEnv a(s, 4, 5), b(s, 4, 999);
  a.Reset();
  b.Reset();
  Rng policy(2);
  for (int t = 0; t < 3; ++t) {
    for (int i = 0; i < 4; ++i) a.discrete_actions()[i] = static_cast<int32_t>(policy.UniformInt(4));
    a.Step();
  }
  b.LoadState(a.SaveState());
  int ended = 0;
  for (int t = 0; t < 400 && ended < 4; ++t) {
    for (int i = 0; i < 4; ++i) a.discrete_actions()[i] = b.discrete_actions()[i] = static_cast<int32_t>(policy.UniformInt(4));
    a.Step();
    b.Step();
    for (int i = 0; i < 4; ++i) {
      if (!a.episode_done()[i]) continue;
      REQUIRE(b.episode_done()[i]);
      const size_t q = static_cast<size_t>(i) * s->info().metric_names.size() + Metric(s, "quality");
      REQUIRE(a.episode_metrics()[q] == b.episode_metrics()[q]);
      REQUIRE(a.episode_metrics()[q] <= 1.f + 1e-5f);
      ++ended;
    }
  }
  CHECK(ended >= 4);
}

TEST_CASE("puddle observation: the egocentric window is the map around the agent; chw is hwc transposed", "[puddle]") {
  for (const char* view : {"map", "egocentric"}) {
    Json p{{"observation", view}, {"view_size", 7}, {"instructions", "both"}};
    auto hwc = infobot::scenarios::MakeScenario("gridworld/puddle", p);
    p["layout"] = "chw";
    auto chw = infobot::scenarios::MakeScenario("gridworld/puddle", p);
    infobot::scenarios::VectorEnv eh(hwc, 1, 8), ec(chw, 1, 8);
    p["observation"] = "map", p["layout"] = "hwc";
    infobot::scenarios::VectorEnv whole(infobot::scenarios::MakeScenario("gridworld/puddle", p), 1, 8);
    eh.Reset(), ec.Reset(), whole.Reset();
    const int side = std::string(view) == "map" ? 10 : 7, C = gridworld::Puddle::kChannels;
    CHECK(chw->info().agents[0].observation.shape() == std::vector<int>{C, side, side});
    for (int t = 0; t < 40; ++t) {
      const Seen st = Read(whole.obs());  // the same seed: the same maps and moves
      for (int row = 0; row < side; ++row)
        for (int col = 0; col < side; ++col)
          for (int ch = 0; ch < C; ++ch) {
            const float h = eh.obs()[(row * side + col) * C + ch];
            REQUIRE(h == ec.obs()[(ch * side + row) * side + col]);
            if (side == 10) continue;
            const int x = st.ax - 3 + col, y = st.ay - 3 + row;
            float want = 0.f;
            if (!st.m.Inside(x, y)) want = ch == C - 1 ? 1.f : 0.f;
            else if (ch == 0) want = st.m.Water(x, y) ? 1.f : 0.f;
            else if (ch <= kObjects) want = st.m.Object(x, y) == ch - 1 ? 1.f : 0.f;
            REQUIRE(h == want);
          }
      const int a = t % 4;
      eh.discrete_actions()[0] = ec.discrete_actions()[0] = whole.discrete_actions()[0] = a;
      eh.Step(), ec.Step(), whole.Step();
    }
  }
}

TEST_CASE("puddle refusals: bad parameters and damaged states are refused by name", "[puddle]") {
  using infobot::scenarios::MakeScenario;
  CHECK_THROWS_WITH(MakeScenario("gridworld/puddle", Json{{"goal_reward", 0.0}}), Catch::Contains("goal_reward"));
  CHECK_THROWS_WITH(MakeScenario("gridworld/puddle", Json{{"view_size", 6}}), Catch::Contains("odd"));
  CHECK_THROWS_WITH(MakeScenario("gridworld/puddle", Json{{"repeatable_min", 9}, {"repeatable_max", 8}}),
                    Catch::Contains("repeatable_min"));
  CHECK_THROWS_WITH(MakeScenario("gridworld/puddle", Json{{"size", 5}, {"repeatable_max", 11}}), Catch::Contains("grass cells"));
  CHECK_THROWS_WITH(MakeScenario("gridworld/puddle", Json{{"size", 20}, {"carve_steps", 1}, {"repeatable_max", 30}}),
                    Catch::Contains("carve_steps"));
  // States: the map is the first 100 + 100 bytes (water, objects), after the batch's own header.
  auto s = MakeScenario("gridworld/puddle");
  infobot::scenarios::VectorEnv a(s, 1, 3);
  a.Reset();
  const std::vector<uint8_t> good = a.SaveState();
  // Find the map block: the water bytes of the observation's map, then the object bytes.
  const Seen st = Read(a.obs());
  std::vector<uint8_t> water(100), object(100);
  for (int c = 0; c < 100; ++c) {
    water[static_cast<size_t>(c)] = st.m.water[static_cast<size_t>(c)];
    object[static_cast<size_t>(c)] = static_cast<uint8_t>(st.m.object[static_cast<size_t>(c)]);
  }
  const auto at = std::search(good.begin(), good.end(), water.begin(), water.end());
  REQUIRE(at != good.end());
  const size_t w0 = static_cast<size_t>(at - good.begin()), o0 = w0 + 100;
  REQUIRE(std::equal(object.begin(), object.end(), good.begin() + static_cast<long>(o0)));
  auto refused = [&](std::vector<uint8_t> bytes, const char* what) {
    infobot::scenarios::VectorEnv b(s, 1, 4);
    b.Reset();
    CHECK_THROWS_WITH(b.LoadState(bytes), Catch::Contains(what));
  };
  int heart = -1, wet = -1;
  for (int c = 0; c < 100; ++c) {
    if (st.m.object[static_cast<size_t>(c)] == 4) heart = c;
    if (st.m.water[static_cast<size_t>(c)] && wet < 0) wet = c;
  }
  REQUIRE((heart >= 0 && wet >= 0));
  auto bytes = good;
  bytes[o0 + static_cast<size_t>(wet)] = 7;  // a tree in water
  refused(bytes, "in water");
  bytes = good;
  bytes[o0 + static_cast<size_t>(heart)] = static_cast<uint8_t>(kNoObject);  // no heart
  refused(bytes, "heart appears 0 times");
  bytes = good;
  bytes[w0 + static_cast<size_t>(heart)] = 1;  // the heart's cell flooded: the heart now stands in water
  refused(bytes, "in water");
  bytes = good;
  bytes[o0 + 100 + 1] ^= 0x7;  // the instruction's template: another template, not one this map gives here
  infobot::scenarios::VectorEnv b(s, 1, 4);
  b.Reset();
  try {
    b.LoadState(bytes);
    FAIL("a changed template loaded");
  } catch (const std::exception& ex) {
    CHECK_THAT(ex.what(), Catch::Contains("puddle instruction"));
  }
}
