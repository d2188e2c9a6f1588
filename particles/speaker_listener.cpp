// particles/speaker_listener.cpp — see speaker_listener.h.
#include "particles/speaker_listener.h"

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

constexpr int kLandmarks = 3;
constexpr int kSpeaker = 0, kListener = 1;
// MPE's simple_speaker_listener landmark colours.
constexpr float kColour[kLandmarks][3] = {{0.65f, 0.15f, 0.15f}, {0.15f, 0.65f, 0.15f}, {0.15f, 0.15f, 0.65f}};

class SpeakerListener : public scenarios::Scenario {
 public:
  SpeakerListener(ScenarioInfo info, Params params) : Scenario(std::move(info), std::move(params)) {
    const Params& p = this->params();
    vocab = static_cast<int>(p.Int("vocab_size"));
    continuous = p.Str("movement") == "continuous";
    messages_in_obs = p.Str("message_channel") == "observation";
    accel = static_cast<float>(p.Float("accel"));
    world = PhysicsDef(p);
    const bool solid = p.Bool("solid_landmarks");
    const float agent = static_cast<float>(p.Float("agent_size"));
    bodies.push_back({agent, 1.f, Shape::kCircle, false, true});  // the speaker does not move
    bodies.push_back({agent, 1.f, Shape::kCircle, true, true});
    for (int l = 0; l < kLandmarks; ++l)
      bodies.push_back({static_cast<float>(p.Float("landmark_size")), 1.f, Shape::kCircle, false, solid});
  }
  std::unique_ptr<scenarios::Env> MakeEnv(uint64_t seed) const override;

  int vocab = 3;
  bool continuous = false, messages_in_obs = false;
  float accel = 5.f;
  WorldDef world;
  std::vector<BodyDef> bodies;
};

class SpeakerListenerEnv : public scenarios::Env {
 public:
  SpeakerListenerEnv(const SpeakerListener& spec, uint64_t seed)
      : Env(seed), spec_(spec), world_(spec.world, spec.bodies) {}

  void Reset(const EnvIO& io) override {
    goal_ = static_cast<int>(rng_.UniformInt(kLandmarks));
    for (int i = 0; i < 2 + kLandmarks; ++i)
      world_.Set(i, static_cast<float>(rng_.Uniform(-1.0, 1.0)), static_cast<float>(rng_.Uniform(-1.0, 1.0)));
    world_.Sync();
    said_[0] = said_[1] = -1;
    steps_ = 0;
    distance_sum_ = 0.f;
    io.metrics[0] = io.metrics[1] = 0.f;
    Write(io);
  }

  bool Step(const EnvIO& io) override {
    float force[2 * (2 + kLandmarks)] = {};
    const int32_t s = io.discrete_actions[0];
    if (spec_.continuous)
      ContinuousMove(io.continuous_actions, spec_.accel, force + 2 * kListener);
    else
      DiscreteMove(io.discrete_actions[1], spec_.accel, force + 2 * kListener);
    world_.Step(force);
    said_[kSpeaker] = s == spec_.vocab ? -1 : s;
    ++steps_;
    const float* p = world_.pos();
    const float dx = p[2 * kListener] - p[2 * (2 + goal_)], dy = p[2 * kListener + 1] - p[2 * (2 + goal_) + 1];
    const float d2 = dx * dx + dy * dy;
    distance_sum_ += std::sqrt(d2);
    io.reward[0] = io.reward[1] = -2.f * d2;  // each agent's -d2, summed: MPE's world is collaborative
    io.metrics[0] = std::sqrt(d2);
    io.metrics[1] = distance_sum_ / static_cast<float>(steps_);
    Write(io);
    return false;
  }

  void SaveState(scenarios::StateWriter& w) const override {
    SaveWorld(world_, w);
    w.Put(goal_);
    w.Put(said_[0]);
    w.Put(steps_);
    w.Put(distance_sum_);
    w.PutRng(rng_);
  }
  void LoadState(scenarios::StateReader& r) override {
    LoadWorld(world_, r);
    goal_ = r.GetIn("speaker_listener goal landmark", 0, kLandmarks - 1);
    said_[0] = r.GetIn<int32_t>("speaker_listener utterance", -1, spec_.vocab - 1);
    steps_ = r.GetIn("speaker_listener step count", 0, 1 << 30);
    distance_sum_ = r.GetFinite("speaker_listener distance sum", 1e30f);
    r.GetRng(rng_);
  }

  bool Render(render::Canvas& c) const override {
    BeginFrame(c, spec_.world.walls);
    const float* p = world_.pos();
    for (int l = 0; l < kLandmarks; ++l) {
      const float* col = kColour[l];
      DrawLandmark(c, p[2 * (2 + l)], p[2 * (2 + l) + 1], world_.body(2 + l).size, Shape::kCircle,
                   {col[0], col[1], col[2]});
    }
    const float* g = kColour[goal_];
    c.Line(p[2 * kListener], p[2 * kListener + 1], p[2 * (2 + goal_)], p[2 * (2 + goal_) + 1], {g[0], g[1], g[2]}, 1.5,
           true);
    DrawAgent(c, p[0], p[1], world_.body(0).size, {g[0] + 0.3, g[1] + 0.3, g[2] + 0.3}, "S");
    DrawAgent(c, p[2], p[3], world_.body(1).size, {0.35, 0.35, 0.35}, "L");
    if (said_[kSpeaker] >= 0) DrawUtterance(c, p[0], p[1], world_.body(0).size, said_[kSpeaker], true);
    char caption[64];
    std::snprintf(caption, sizeof(caption), "particles/speaker_listener  step %d", steps_);
    c.TextPx(8, 18, caption, 13, {0.1, 0.1, 0.1});
    return true;
  }

 private:
  void Write(const EnvIO& io) const {
    const float* p = world_.pos();
    const float* v = world_.vel();
    for (int c = 0; c < 3; ++c) io.obs[c] = kColour[goal_][c];
    float* o = io.obs + 3;
    o[0] = v[2 * kListener];
    o[1] = v[2 * kListener + 1];
    for (int l = 0; l < kLandmarks; ++l) {
      o[2 + 2 * l] = p[2 * (2 + l)] - p[2 * kListener];
      o[3 + 2 * l] = p[2 * (2 + l) + 1] - p[2 * kListener + 1];
    }
    // The listener's goal slice starts at 0 (the speaker's goal is empty).
    float* m = spec_.messages_in_obs ? o + 8 : io.goal;
    WriteMessages(said_, 2, kListener, spec_.vocab, io.delivery, m);
    if (io.labels) {
      io.labels[kSpeaker] = goal_;
      io.labels[kListener] = -1;
    }
  }

  const SpeakerListener& spec_;
  World world_;
  int goal_ = 0;
  int32_t said_[2] = {-1, -1};  // the listener is silent: said_[1] stays -1
  int steps_ = 0;
  float distance_sum_ = 0.f;
};

std::unique_ptr<scenarios::Env> SpeakerListener::MakeEnv(uint64_t seed) const {
  return std::make_unique<SpeakerListenerEnv>(*this, seed);
}

}  // namespace

ParamTable SpeakerListenerTable() {
  ParamTable t;
  t.Int("vocab_size", 3, 1, 64, "symbols the speaker can say (MPE's dim_c 3)")
      .Bool("silence", false, "add a 'say nothing' symbol (reads as zeros); MPE has none")
      .Choice("movement", "discrete", {"discrete", "continuous"}, "listener: Discrete(5) moves or Box(2) forces")
      .Choice("message_channel", "goal", {"goal", "observation"},
              "the listener receives the utterance on its goal channel or at the end of its observation")
      .Int("max_steps", 25, 1, 100000, "episode length (truncation)")
      .Float("agent_size", 0.075, 0.005, 1.0, "agent radius (MPE 0.075)")
      .Float("landmark_size", 0.04, 0.005, 1.0, "landmark radius (MPE 0.04)");
  AddPhysicsParams(t, "none");
  return t;
}

scenarios::ScenarioPtr MakeSpeakerListener(const Params& p, const std::string& path) {
  ValidatePhysics(p, path, static_cast<float>(std::max(p.Float("agent_size"), p.Float("landmark_size"))));
  const int V = static_cast<int>(p.Int("vocab_size"));
  const bool in_obs = p.Str("message_channel") == "observation";
  const bool continuous = p.Str("movement") == "continuous";
  ScenarioInfo info;
  info.name = "particles/speaker_listener";
  AgentSpec speaker;
  speaker.name = "speaker";
  speaker.observation = Space::Box({3}, 0.f, 1.f);
  speaker.discrete_actions = Space::MultiDiscrete({V + (p.Bool("silence") ? 1 : 0)});
  speaker.utterance_component = 0;
  speaker.silent_symbol = p.Bool("silence") ? V : -1;
  AgentSpec listener;
  listener.name = "listener";
  listener.observation = Space::Box({8 + (in_obs ? V : 0)});
  listener.goal = in_obs ? Space::Empty() : Space::Box({V}, 0.f, 1.f);
  listener.discrete_actions = continuous ? Space::MultiDiscrete({}) : Space::MultiDiscrete({5});
  listener.continuous_actions = continuous ? Space::Box({2}, -1.f, 1.f) : Space::Empty();
  listener.message_blocks = in_obs ? 0 : 1;
  info.agents = {speaker, listener};
  info.max_episode_steps = static_cast<int>(p.Int("max_steps"));
  info.metric_names = {"final_distance", "mean_distance"};
  info.label_names = {"goal"};  // the speaker's: the goal landmark
  info.label_values = {{"red", "green", "blue"}};
  info.goal_doc = in_obs ? "none (the utterance is in the listener's observation)"
                         : "listener: the speaker's last utterance, one-hot; speaker: none";
  return std::make_shared<SpeakerListener>(std::move(info), p);
}

INFOBOT_REGISTER_SCENARIO(kSpeakerListenerRegistered, "particles/speaker_listener",
                          "MPE simple_speaker_listener: a static speaker names the goal, a silent listener moves",
                          SpeakerListenerTable(), &MakeSpeakerListener);

}  // namespace infobot::particles
