// particles/reference.cpp — see reference.h.
#include "particles/reference.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "particles/common.h"
#include "core/error.h"

namespace infobot::particles {

using scenarios::AgentSpec;
using scenarios::EnvIO;
using scenarios::ParamTable;
using scenarios::Params;
using scenarios::ScenarioInfo;
using scenarios::Space;

namespace {

constexpr int kAgents = 2;
constexpr int kLandmarks = 3;
// MPE's simple_reference landmark colours.
constexpr float kColour[kLandmarks][3] = {{0.75f, 0.25f, 0.25f}, {0.25f, 0.75f, 0.25f}, {0.25f, 0.25f, 0.75f}};

class Reference : public scenarios::Scenario {
 public:
  Reference(ScenarioInfo info, Params params) : Scenario(std::move(info), std::move(params)) {
    const Params& p = this->params();
    vocab = static_cast<int>(p.Int("vocab_size"));
    silence = p.Bool("silence");
    continuous = p.Str("movement") == "continuous";
    messages_in_obs = p.Str("message_channel") == "observation";
    accel = static_cast<float>(p.Float("accel"));
    world = PhysicsDef(p);
    const bool solid = p.Bool("solid_landmarks");
    for (int k = 0; k < kAgents; ++k) bodies.push_back({static_cast<float>(p.Float("agent_size")), 1.f, Shape::kCircle, true, true});
    for (int l = 0; l < kLandmarks; ++l)
      bodies.push_back({static_cast<float>(p.Float("landmark_size")), 1.f, Shape::kCircle, false, solid});
  }
  std::unique_ptr<scenarios::Env> MakeEnv(uint64_t seed) const override;

  int vocab = 10;
  bool silence = false, continuous = false, messages_in_obs = false;
  float accel = 5.f;
  WorldDef world;
  std::vector<BodyDef> bodies;
};

class ReferenceEnv : public scenarios::Env {
 public:
  ReferenceEnv(const Reference& spec, uint64_t seed) : Env(seed), spec_(spec), world_(spec.world, spec.bodies) {}

  void Reset(const EnvIO& io) override {
    for (int k = 0; k < kAgents; ++k) target_[k] = static_cast<int>(rng_.UniformInt(kLandmarks));
    for (int i = 0; i < kAgents + kLandmarks; ++i)
      world_.Set(i, static_cast<float>(rng_.Uniform(-1.0, 1.0)), static_cast<float>(rng_.Uniform(-1.0, 1.0)));
    world_.Sync();
    said_[0] = said_[1] = -1;
    steps_ = 0;
    distance_sum_ = 0.f;
    io.metrics[0] = io.metrics[1] = 0.f;
    Write(io);
  }

  bool Step(const EnvIO& io) override {
    float force[2 * (kAgents + kLandmarks)] = {};
    for (int k = 0; k < kAgents; ++k) {
      const int32_t* d = io.discrete_actions + k * (spec_.continuous ? 1 : 2);
      if (spec_.continuous)
        ContinuousMove(io.continuous_actions + 2 * k, spec_.accel, force + 2 * k);
      else
        DiscreteMove(d[0], spec_.accel, force + 2 * k);
      const int32_t s = d[spec_.continuous ? 0 : 1];
      next_said_[k] = s == spec_.vocab ? -1 : s;  // index V is silence (only with `silence`)
    }
    world_.Step(force);
    said_[0] = next_said_[0];
    said_[1] = next_said_[1];
    ++steps_;
    float r = 0.f, dist = 0.f;
    for (int k = 0; k < kAgents; ++k) {
      const float d2 = Distance2(1 - k, kAgents + target_[k]);
      r -= d2;
      dist += std::sqrt(d2);
    }
    dist /= kAgents;
    distance_sum_ += dist;
    io.reward[0] = io.reward[1] = r;
    io.metrics[0] = dist;
    io.metrics[1] = distance_sum_ / static_cast<float>(steps_);
    Write(io);
    return false;
  }

  void SaveState(scenarios::StateWriter& w) const override {
    SaveWorld(world_, w);
    for (int k = 0; k < kAgents; ++k) {
      w.Put(target_[k]);
      w.Put(said_[k]);
    }
    w.Put(steps_);
    w.Put(distance_sum_);
    w.PutRng(rng_);
  }
  void LoadState(scenarios::StateReader& r) override {
    LoadWorld(world_, r);
    for (int k = 0; k < kAgents; ++k) {
      target_[k] = r.GetIn("reference target landmark", 0, kLandmarks - 1);
      said_[k] = r.GetIn<int32_t>("reference utterance", -1, spec_.vocab - 1);
    }
    steps_ = r.GetIn("reference step count", 0, 1 << 30);
    distance_sum_ = r.GetFinite("reference distance sum", 1e30f);
    r.GetRng(rng_);
  }

  bool Render(render::Canvas& c) const override {
    BeginFrame(c, spec_.world.walls);
    const float* p = world_.pos();
    for (int l = 0; l < kLandmarks; ++l) {
      const float* col = kColour[l];
      DrawLandmark(c, p[2 * (kAgents + l)], p[2 * (kAgents + l) + 1], world_.body(kAgents + l).size, Shape::kCircle,
                   {col[0], col[1], col[2]});
    }
    for (int k = 0; k < kAgents; ++k) {  // agent k tells agent 1-k to go to target_[k]
      const int o = 1 - k, l = kAgents + target_[k];
      const float* col = kColour[target_[k]];
      c.Line(p[2 * o], p[2 * o + 1], p[2 * l], p[2 * l + 1], {col[0], col[1], col[2]}, 1.5, true);
    }
    for (int k = 0; k < kAgents; ++k) {
      DrawAgent(c, p[2 * k], p[2 * k + 1], world_.body(k).size, {0.35, 0.35, 0.35}, std::to_string(k));
      if (said_[k] >= 0) DrawUtterance(c, p[2 * k], p[2 * k + 1], world_.body(k).size, said_[k], true);
    }
    char caption[64];
    std::snprintf(caption, sizeof(caption), "particles/reference  step %d", steps_);
    c.TextPx(8, 18, caption, 13, {0.1, 0.1, 0.1});
    return true;
  }

 private:
  float Distance2(int a, int b) const {
    const float* p = world_.pos();
    const float dx = p[2 * a] - p[2 * b], dy = p[2 * a + 1] - p[2 * b + 1];
    return dx * dx + dy * dy;
  }

  void Write(const EnvIO& io) const {
    const int obs_n = 11 + (spec_.messages_in_obs ? spec_.vocab : 0);
    const float* p = world_.pos();
    const float* v = world_.vel();
    for (int k = 0; k < kAgents; ++k) {
      float* o = io.obs + k * obs_n;
      o[0] = v[2 * k];
      o[1] = v[2 * k + 1];
      for (int l = 0; l < kLandmarks; ++l) {
        o[2 + 2 * l] = p[2 * (kAgents + l)] - p[2 * k];
        o[3 + 2 * l] = p[2 * (kAgents + l) + 1] - p[2 * k + 1];
      }
      for (int c = 0; c < 3; ++c) o[8 + c] = kColour[target_[k]][c];
      float* m = spec_.messages_in_obs ? o + 11 : io.goal + k * spec_.vocab;
      WriteMessages(said_, kAgents, k, spec_.vocab, io.delivery, m);
      if (io.labels) io.labels[k] = target_[k];  // what agent k should tell the other
    }
  }

  const Reference& spec_;
  World world_;
  int target_[kAgents] = {0, 0};
  int32_t said_[kAgents] = {-1, -1}, next_said_[kAgents] = {-1, -1};
  int steps_ = 0;
  float distance_sum_ = 0.f;
};

std::unique_ptr<scenarios::Env> Reference::MakeEnv(uint64_t seed) const {
  return std::make_unique<ReferenceEnv>(*this, seed);
}

}  // namespace

ParamTable ReferenceTable() {
  ParamTable t;
  t.Int("vocab_size", 10, 1, 64, "symbols an agent can say (MPE's dim_c 10)")
      .Bool("silence", false, "add a 'say nothing' symbol (reads as zeros); MPE has none")
      .Choice("movement", "discrete", {"discrete", "continuous"}, "Discrete(5) moves or Box(2) forces in [-1, 1]")
      .Choice("message_channel", "goal", {"goal", "observation"},
              "received utterances on the goal channel (side information) or appended to the observation")
      .Int("max_steps", 25, 1, 100000, "episode length (truncation; MPE's convention is 25)")
      .Float("agent_size", 0.05, 0.005, 1.0, "agent radius (MPE 0.05)")
      .Float("landmark_size", 0.05, 0.005, 1.0, "landmark radius (MPE 0.05)");
  AddPhysicsParams(t, "none");
  return t;
}

scenarios::ScenarioPtr MakeReference(const Params& p, const std::string& path) {
  ValidatePhysics(p, path, static_cast<float>(std::max(p.Float("agent_size"), p.Float("landmark_size"))));
  const int V = static_cast<int>(p.Int("vocab_size"));
  const bool in_obs = p.Str("message_channel") == "observation";
  const bool continuous = p.Str("movement") == "continuous";
  const int speak = V + (p.Bool("silence") ? 1 : 0);
  ScenarioInfo info;
  info.name = "particles/reference";
  for (int k = 0; k < kAgents; ++k) {
    AgentSpec a;
    a.name = "agent_" + std::to_string(k);
    a.observation = Space::Box({11 + (in_obs ? V : 0)});
    a.goal = in_obs ? Space::Empty() : Space::Box({V}, 0.f, 1.f);
    a.discrete_actions = continuous ? Space::MultiDiscrete({speak}) : Space::MultiDiscrete({5, speak});
    a.continuous_actions = continuous ? Space::Box({2}, -1.f, 1.f) : Space::Empty();
    a.message_blocks = in_obs ? 0 : 1;
    a.utterance_component = continuous ? 0 : 1;
    a.silent_symbol = p.Bool("silence") ? V : -1;
    info.agents.push_back(a);
  }
  info.max_episode_steps = static_cast<int>(p.Int("max_steps"));
  info.metric_names = {"final_distance", "mean_distance"};
  info.label_names = {"target"};  // the landmark the OTHER agent must reach
  info.label_values = {{"red", "green", "blue"}};
  info.goal_doc = in_obs ? "none (utterances are in the observation)" : "the other agent's last utterance, one-hot";
  return std::make_shared<Reference>(std::move(info), p);
}

INFOBOT_REGISTER_SCENARIO(kReferenceRegistered, "particles/reference",
                          "MPE simple_reference: two agents tell each other which landmark to reach",
                          ReferenceTable(), &MakeReference);

}  // namespace infobot::particles
