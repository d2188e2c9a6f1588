// scenarios/scenario.h — the scenario API: an immutable Scenario (spec) and its Env instances
// (mutable state), plus the registry that maps names to factories and parameter tables.
//
//   Scenario  built once from validated Params; never changes. Declares per-agent spaces, the goal
//             (side-information) channel, the episode limit and the episode metrics it reports.
//   Env       one environment instance: its own state and its own Rng, seeded from
//             (run seed, instance index) by the VectorEnv. It reads actions from and writes
//             observations, goals, rewards and metrics into an EnvIO (views into preallocated batch
//             buffers). Env::Step must not allocate.
//
// Episode ends follow Gymnasium: `terminated` is the environment's own end (goal reached, lava,
// death); `truncated` is the time limit, applied by the VectorEnv at max_episode_steps. Envs never
// truncate themselves. See vector_env.h for the auto-reset rule.
//
// Adding a scenario: a .h/.cpp pair with a class deriving from Scenario and one registration line
//   INFOBOT_REGISTER_SCENARIO(kMyEntry, "folder/name", "one-line doc", MyParamTable(), &MyScenario::Make);
// and the .cpp in its folder's CMake list.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "scenarios/params.h"
#include "core/rng.h"
#include "scenarios/space.h"

namespace infobot::render {
class Canvas;
}

namespace infobot::scenarios {

// Views into one instance's rows of the batch buffers. Per-agent data is laid out agent after agent
// at the offsets given by ScenarioInfo (obs_offset, ...).
struct EnvIO {
  const int32_t* discrete_actions = nullptr;   // [sum of agents' discrete components]
  const float* continuous_actions = nullptr;   // [sum of agents' box sizes]
  // delivery[listener * num_agents + speaker] != 0 when the speaker's utterance reaches the
  // listener this step; nullptr means "deliver everything". Scenarios without messages ignore it.
  const uint8_t* delivery = nullptr;
  float* obs = nullptr;      // [sum of observation sizes]
  float* goal = nullptr;     // [sum of goal sizes]
  float* reward = nullptr;   // [num_agents]
  float* metrics = nullptr;  // [metric_names.size()]: the current episode's values so far
  // [num_agents][label_names.size()]: facts about each agent's current state for analysis (what a
  // speaker's private goal is, for the grounding of its utterances); -1 = not applicable. May be
  // nullptr (a caller that does not analyse): scenarios then skip writing them.
  int32_t* labels = nullptr;
};

struct ScenarioInfo {
  std::string name;
  std::vector<AgentSpec> agents;
  int max_episode_steps = 0;              // truncation limit (the VectorEnv applies it)
  std::vector<std::string> metric_names;  // per-episode metrics, e.g. "success"
  std::string goal_doc;                   // what the goal channel holds, one line
  // True when instances ignore their seed (a fixed level and start): every seed gives the same
  // trajectory for the same actions. The conformance suite checks either way.
  bool deterministic = false;
  // Categorical labels per agent and step (EnvIO::labels), with the names of their values, e.g.
  // "goal_colour" with {"red", "green", "blue"}. Empty for scenarios without any.
  std::vector<std::string> label_names;
  std::vector<std::vector<std::string>> label_values;

  int num_agents() const { return static_cast<int>(agents.size()); }
  // Offsets of agent a's slice within an instance row, and the row sizes.
  int obs_offset(int a) const;
  int goal_offset(int a) const;
  int discrete_offset(int a) const;
  int continuous_offset(int a) const;
  int obs_size() const { return obs_offset(num_agents()); }
  int goal_size() const { return goal_offset(num_agents()); }
  int discrete_size() const { return discrete_offset(num_agents()); }
  int continuous_size() const { return continuous_offset(num_agents()); }
};

// Byte streams for Env::SaveState / LoadState. Reading past the end, or a size mismatch, is a
// RuntimeError (a checkpoint from another scenario or version). Every LoadState validates what it
// reads (positions inside the level, enums and indices in range, finite floats) with GetIn /
// GetFinite, so a damaged or foreign state is refused by name instead of stepping out of bounds.
class StateWriter {
 public:
  template <typename T>
  void Put(const T& v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void PutRng(const Rng& rng) {
    uint64_t s[4];
    rng.GetState(s);
    for (uint64_t w : s) Put(w);
  }
  std::vector<uint8_t> bytes;
};
class StateReader {
 public:
  StateReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  template <typename T>
  T Get() {
    T v;
    Need(sizeof(T));
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  // Get<T>() refused (RuntimeError naming `field`) unless lo <= v <= hi.
  template <typename T>
  T GetIn(const char* field, T lo, T hi) {
    const T v = Get<T>();
    if (!(v >= lo && v <= hi))
      Refuse(field, std::to_string(v) + ", outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  // A float refused unless finite and |v| <= bound.
  float GetFinite(const char* field, float bound) {
    const float v = Get<float>();
    if (!(std::abs(v) <= bound)) Refuse(field, std::to_string(v) + ", not finite or beyond +-" + std::to_string(bound));
    return v;
  }
  // Throws RuntimeError: "environment state: <field> is <what> (a damaged checkpoint, ...)".
  [[noreturn]] static void Refuse(const std::string& field, const std::string& what);
  void GetRng(Rng& rng) {
    uint64_t s[4];
    for (auto& w : s) w = Get<uint64_t>();
    if (!Rng::ValidState(s)) Refuse("random generator state", "all zeros, which xoshiro256 cannot leave");
    rng.SetState(s);
  }
  bool done() const { return pos_ == size_; }

 private:
  void Need(size_t n) const;
  const uint8_t* data_;
  size_t size_, pos_ = 0;
};

// Values over the cells of a level, row after row (value[y * width + x]); NaN = no data.
struct CellMap {
  int width = 0, height = 0;
  std::vector<double> value;
  std::string title;  // drawn above the map, e.g. "mean KL (nats)"
  double Max() const;
};

class Env {
 public:
  virtual ~Env() = default;
  // Starts a new episode: writes obs and goal; zeroes metrics.
  virtual void Reset(const EnvIO& io) = 0;
  // Applies the actions (already checked against the spaces); writes obs, goal, reward and metrics.
  // Returns true when the episode terminated. Must not allocate.
  virtual bool Step(const EnvIO& io) = 0;
  // The instance's whole mutable state (generator included) as bytes, for checkpoints: loading it
  // into an instance of the same scenario continues the exact same trajectory.
  virtual void SaveState(StateWriter& w) const = 0;
  virtual void LoadState(StateReader& r) = 0;
  // Draws the current state for `infobot render` (render/canvas.h); false when the scenario has no
  // renderer. Scenarios that draw link infobot_render.
  virtual bool Render(render::Canvas& canvas) const {
    (void)canvas;
    return false;
  }
  // Cell-based scenarios (the grids) expose where an agent stands, what a cell is, and draw a
  // per-cell map over the level, for decision-state heatmaps (`infobot heatmap`). The defaults say
  // "not a cell world".
  virtual bool AgentCell(int agent, int* x, int* y) const {
    (void)agent, (void)x, (void)y;
    return false;
  }
  // A short name for what cell (x, y) is in the current level: "junction", "door", "corridor"...
  virtual std::string CellLabel(int x, int y) const {
    (void)x, (void)y;
    return "";
  }
  // Draws the current level with `map` over it (values per cell, NaN where there is none).
  virtual bool RenderCellMap(render::Canvas& canvas, const CellMap& map) const {
    (void)canvas, (void)map;
    return false;
  }

 protected:
  explicit Env(uint64_t seed) : rng_(seed) {}
  Rng rng_;
};

class Scenario {
 public:
  virtual ~Scenario() = default;
  const ScenarioInfo& info() const { return info_; }
  const Params& params() const { return params_; }
  // A new instance whose generator is seeded with `seed` (the VectorEnv passes SeedFor(run, index)).
  virtual std::unique_ptr<Env> MakeEnv(uint64_t seed) const = 0;

 protected:
  Scenario(ScenarioInfo info, Params params) : info_(std::move(info)), params_(std::move(params)) {}

 private:
  ScenarioInfo info_;
  Params params_;
};

using ScenarioPtr = std::shared_ptr<const Scenario>;

// `path` is the JSON pointer of the params object, for cross-parameter errors.
using ScenarioFactory = std::function<ScenarioPtr(const Params& params, const std::string& path)>;

struct ScenarioEntry {
  std::string name;
  std::string doc;
  ParamTable params;
  ScenarioFactory make;
};

class Registry {
 public:
  static Registry& Get();
  bool Add(ScenarioEntry entry);  // returns true (for static registration); a duplicate name aborts
  const ScenarioEntry* Find(const std::string& name) const;
  std::vector<std::string> Names() const;  // sorted

 private:
  std::vector<ScenarioEntry> entries_;
};

// Builds a scenario from a JSON object {"name": ..., "params": {...}} found at `path`.
ScenarioPtr MakeScenario(const Json& spec, const std::string& path);
// Builds a scenario by name with parameter overrides (a JSON object or null).
ScenarioPtr MakeScenario(const std::string& name, const Json& params = Json(), const std::string& path = "/scenario");

}  // namespace infobot::scenarios

#define INFOBOT_REGISTER_SCENARIO(var, name, doc, table, factory) \
  static const bool var = ::infobot::scenarios::Registry::Get().Add({name, doc, table, factory})
