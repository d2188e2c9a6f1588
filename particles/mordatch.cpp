// particles/mordatch.cpp — see mordatch.h.
#include "particles/mordatch.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <utility>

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

constexpr int kMaxAgents = 6;
constexpr int kMaxLandmarks = 9;
constexpr int kGazeDirections = 8;
constexpr int kMetrics = 8;
constexpr float kPi = 3.14159265358979f;

enum class Split { kTrain, kTest, kAll };

bool Allowed(Split split, int type, int colour, int shape) {
  if (split == Split::kAll) return true;
  return IsTestComposition(type, colour, shape) == (split == Split::kTest);
}

class Mordatch : public scenarios::Scenario {
 public:
  Mordatch(ScenarioInfo info, Params params) : Scenario(std::move(info), std::move(params)) {
    const Params& p = this->params();
    n = static_cast<int>(p.Int("num_agents"));
    m = static_cast<int>(p.Int("num_landmarks"));
    colours = static_cast<int>(p.Int("num_colours"));
    shapes = static_cast<int>(p.Int("num_shapes"));
    vocab = static_cast<int>(p.Int("vocab_size"));
    silence = p.Bool("silence");
    move_continuous = p.Str("movement") == "continuous";
    gaze_continuous = p.Str("gaze") == "continuous";
    messages_in_obs = p.Str("message_channel") == "observation";
    const std::string& s = p.Str("split");
    split = s == "train" ? Split::kTrain : (s == "test" ? Split::kTest : Split::kAll);
    accel = static_cast<float>(p.Float("accel"));
    movement_cost = static_cast<float>(p.Float("movement_cost"));
    utterance_cost = static_cast<float>(p.Float("utterance_cost"));
    world = PhysicsDef(p);
    const bool solid = p.Bool("solid_landmarks");
    landmark_size = static_cast<float>(p.Float("landmark_size"));
    for (int k = 0; k < n; ++k) bodies.push_back({static_cast<float>(p.Float("agent_size")), 1.f, Shape::kCircle, true, true});
    // Landmark identities change per episode; the physics shape of landmark slot l is fixed at
    // (l mod S) (MordatchEnv::LandmarkShapes) and matters only for solid landmarks.
    for (int l = 0; l < m; ++l) bodies.push_back({landmark_size, 1.f, Shape::kCircle, false, solid});
    landmark_len = 2 + colours + shapes;
    others_off = 4 + m * landmark_len;
    goal_off = others_off + 6 * (n - 1);
    msg_off = goal_off + 3 + (n - 1) + colours + shapes;
    obs_n = msg_off + (messages_in_obs ? (n - 1) * vocab : 0);
    goal_n = messages_in_obs ? 0 : (n - 1) * vocab;
    disc_n = (move_continuous ? 0 : 1) + 1 + (gaze_continuous ? 0 : 1);
    cont_n = (move_continuous ? 2 : 0) + (gaze_continuous ? 1 : 0);
  }
  std::unique_ptr<scenarios::Env> MakeEnv(uint64_t seed) const override;

  int n = 3, m = 3, colours = 3, shapes = 2, vocab = 20;
  bool silence = true, move_continuous = false, gaze_continuous = false, messages_in_obs = false;
  Split split = Split::kTrain;
  float accel = 5.f, movement_cost = 0.f, utterance_cost = 0.f, landmark_size = 0.05f;
  WorldDef world;
  std::vector<BodyDef> bodies;
  int landmark_len = 0, others_off = 0, goal_off = 0, msg_off = 0, obs_n = 0, goal_n = 0, disc_n = 0, cont_n = 0;
};

struct Goal {
  int type = 2;      // GoalType
  int target = 0;    // agent index
  int landmark = -1; // landmark index (goto, lookat)
};

class MordatchEnv : public scenarios::Env {
 public:
  MordatchEnv(const Mordatch& spec, uint64_t seed)
      : Env(seed), spec_(spec), world_(spec.world, LandmarkShapes(spec)) {}

  // Box2D bodies keep their shape for the world's lifetime, so landmark slot l has shape (l mod S);
  // with solid landmarks DrawLandmarks gives slot l only pairs of that shape, so what is drawn and
  // observed is what collides.
  static std::vector<BodyDef> LandmarkShapes(const Mordatch& spec) {
    std::vector<BodyDef> b = spec.bodies;
    for (int l = 0; l < spec.m; ++l) b[spec.n + l].shape = static_cast<Shape>(l % spec.shapes);
    return b;
  }

  void Reset(const EnvIO& io) override {
    const Mordatch& s = spec_;
    DrawLandmarks();
    for (int i = 0; i < s.n + s.m; ++i)
      world_.Set(i, static_cast<float>(rng_.Uniform(-1.0, 1.0)), static_cast<float>(rng_.Uniform(-1.0, 1.0)));
    world_.Sync();
    for (int k = 0; k < s.n; ++k) {
      gaze_[k] = s.gaze_continuous ? static_cast<float>(rng_.Uniform(-kPi, kPi))
                                   : static_cast<float>(rng_.UniformInt(kGazeDirections)) * (kPi / 4.f);
      said_[k] = -1;
      spoke_to_any_[k] = false;
    }
    DrawGoals();
    steps_ = 0;
    std::memset(sums_, 0, sizeof(sums_));
    std::fill(io.metrics, io.metrics + kMetrics, 0.f);
    for (int k = 0; k < s.n; ++k) io.metrics[4 + goals_[k].type] += 1.f / static_cast<float>(s.n);
    Write(io);
  }

  bool Step(const EnvIO& io) override {
    const Mordatch& s = spec_;
    float force[2 * (kMaxAgents + kMaxLandmarks)] = {};
    float effort = 0.f;
    int spoke = 0;
    for (int k = 0; k < s.n; ++k) {
      const int32_t* d = io.discrete_actions + k * s.disc_n;
      const float* c = io.continuous_actions + k * s.cont_n;
      float u[2];
      if (s.move_continuous) {
        u[0] = Clip1(c[0]);
        u[1] = Clip1(c[1]);
        c += 2;
      } else {
        DiscreteMove(*d++, 1.f, u);
      }
      force[2 * k] = u[0] * s.accel;
      force[2 * k + 1] = u[1] * s.accel;
      effort += u[0] * u[0] + u[1] * u[1];
      const int32_t sym = *d++;
      said_[k] = sym == s.vocab ? -1 : sym;
      spoke += said_[k] >= 0;
      gaze_[k] = s.gaze_continuous ? kPi * Clip1(*c) : static_cast<float>(*d) * (kPi / 4.f);
    }
    world_.Step(force);
    for (int k = 0; k < s.n; ++k) {
      spoke_to_any_[k] = false;
      if (said_[k] < 0) continue;
      for (int j = 0; j < s.n; ++j)
        if (j != k && Delivered(io.delivery, s.n, j, k)) spoke_to_any_[k] = true;
    }
    ++steps_;
    float part[3] = {0.f, 0.f, 0.f};
    for (int k = 0; k < s.n; ++k) part[goals_[k].type] -= Error(goals_[k]) / static_cast<float>(s.n);
    const float physical = part[0] + part[1] + part[2];
    const float inv_n = 1.f / static_cast<float>(s.n);
    const float r = physical - s.movement_cost * effort * inv_n - s.utterance_cost * static_cast<float>(spoke) * inv_n;
    for (int k = 0; k < s.n; ++k) io.reward[k] = r;
    sums_[0] += physical;
    for (int t = 0; t < 3; ++t) sums_[1 + t] += part[t];
    sums_[7] += static_cast<float>(spoke) * inv_n;
    const float inv_t = 1.f / static_cast<float>(steps_);
    for (int q = 0; q < 4; ++q) io.metrics[q] = sums_[q] * inv_t;
    io.metrics[7] = sums_[7] * inv_t;
    Write(io);
    return false;
  }

  void SaveState(scenarios::StateWriter& w) const override {
    const Mordatch& s = spec_;
    SaveWorld(world_, w);
    for (int l = 0; l < s.m; ++l) {
      w.Put(colour_[l]);
      w.Put(shape_[l]);
    }
    for (int k = 0; k < s.n; ++k) {
      w.Put(goals_[k].type);
      w.Put(goals_[k].target);
      w.Put(goals_[k].landmark);
      w.Put(gaze_[k]);
      w.Put(said_[k]);
      w.Put(spoke_to_any_[k]);
    }
    w.Put(steps_);
    for (float v : sums_) w.Put(v);
    w.PutRng(rng_);
  }
  void LoadState(scenarios::StateReader& r) override {
    const Mordatch& s = spec_;
    LoadWorld(world_, r);
    for (int l = 0; l < s.m; ++l) {
      colour_[l] = r.GetIn("mordatch landmark colour", 0, s.colours - 1);
      shape_[l] = r.GetIn("mordatch landmark shape", 0, s.shapes - 1);
    }
    for (int k = 0; k < s.n; ++k) {
      goals_[k].type = r.GetIn("mordatch goal type", 0, 2);
      goals_[k].target = r.GetIn("mordatch goal's agent", 0, s.n - 1);
      goals_[k].landmark = r.GetIn("mordatch goal's landmark", -1, s.m - 1);
      gaze_[k] = r.GetFinite("mordatch gaze", 1e6f);
      said_[k] = r.GetIn<int32_t>("mordatch utterance", -1, s.vocab - 1);
      spoke_to_any_[k] = r.GetIn<uint8_t>("mordatch spoke flag", 0, 1) != 0;
    }
    steps_ = r.GetIn("mordatch step count", 0, 1 << 30);
    for (float& v : sums_) v = r.GetFinite("mordatch metric sum", 1e30f);
    r.GetRng(rng_);
  }

  bool Render(render::Canvas& c) const override;

 private:
  // M distinct (colour, shape) pairs such that both goto and lookat have at least one landmark whose
  // composition the split allows (Make checked that such a set exists). With solid landmarks,
  // landmark l's shape is fixed to its body's (l mod S).
  void DrawLandmarks() {
    const Mordatch& s = spec_;
    const bool fixed_shapes = s.bodies[s.n].collide && s.world.contacts == Contacts::kBox2D;
    for (int attempt = 0;; ++attempt) {
      INFOBOT_CHECK(attempt < 10000);
      bool used[kMaxColours * kMaxShapes] = {};
      bool ok = true;
      for (int l = 0; l < s.m && ok; ++l) {
        int free_count = 0, pick = -1;
        for (int q = 0; q < s.colours * s.shapes; ++q)
          if (!used[q] && (!fixed_shapes || q % s.shapes == l % s.shapes)) ++free_count;
        if (free_count == 0) {
          ok = false;
          break;
        }
        int r = static_cast<int>(rng_.UniformInt(static_cast<uint32_t>(free_count)));
        for (int q = 0; q < s.colours * s.shapes; ++q)
          if (!used[q] && (!fixed_shapes || q % s.shapes == l % s.shapes) && r-- == 0) pick = q;
        used[pick] = true;
        colour_[l] = pick / s.shapes;
        shape_[l] = pick % s.shapes;
      }
      if (!ok) continue;
      bool type_ok[2] = {false, false};
      for (int t = 0; t < 2; ++t)
        for (int l = 0; l < s.m; ++l) type_ok[t] = type_ok[t] || Allowed(s.split, t, colour_[l], shape_[l]);
      if (type_ok[0] && type_ok[1]) return;
    }
  }

  void DrawGoals() {
    const Mordatch& s = spec_;
    int perm[kMaxAgents];
    for (;;) {  // a uniformly random derangement (rejection; about e tries on average)
      for (int k = 0; k < s.n; ++k) perm[k] = k;
      for (int k = s.n - 1; k > 0; --k) std::swap(perm[k], perm[rng_.UniformInt(static_cast<uint32_t>(k + 1))]);
      bool fixed = false;
      for (int k = 0; k < s.n; ++k) fixed = fixed || perm[k] == k;
      if (!fixed) break;
    }
    for (int k = 0; k < s.n; ++k) {
      Goal& g = goals_[k];
      g.target = perm[k];
      g.type = static_cast<int>(rng_.UniformInt(3));
      g.landmark = -1;
      if (g.type == static_cast<int>(GoalType::kNothing)) continue;
      int count = 0;
      for (int l = 0; l < s.m; ++l) count += Allowed(s.split, g.type, colour_[l], shape_[l]);
      int r = static_cast<int>(rng_.UniformInt(static_cast<uint32_t>(count)));
      for (int l = 0; l < s.m; ++l)
        if (Allowed(s.split, g.type, colour_[l], shape_[l]) && r-- == 0) g.landmark = l;
    }
  }

  float Error(const Goal& g) const {
    const float* p = world_.pos();
    const float* v = world_.vel();
    const int j = g.target, l = spec_.n + g.landmark;
    switch (static_cast<GoalType>(g.type)) {
      case GoalType::kGoto:
        return std::hypot(p[2 * l] - p[2 * j], p[2 * l + 1] - p[2 * j + 1]);
      case GoalType::kLookAt:
        return 1.f - std::cos(gaze_[j] - std::atan2(p[2 * l + 1] - p[2 * j + 1], p[2 * l] - p[2 * j]));
      case GoalType::kNothing:
        return std::hypot(v[2 * j], v[2 * j + 1]);
    }
    return 0.f;
  }

  void Write(const EnvIO& io) const {
    const Mordatch& s = spec_;
    const float* p = world_.pos();
    const float* v = world_.vel();
    for (int i = 0; i < s.n; ++i) {
      float* o = io.obs + i * s.obs_n;
      std::memset(o, 0, sizeof(float) * s.obs_n);
      o[0] = v[2 * i];
      o[1] = v[2 * i + 1];
      o[2] = std::cos(gaze_[i]);
      o[3] = std::sin(gaze_[i]);
      for (int l = 0; l < s.m; ++l) {
        float* e = o + 4 + l * s.landmark_len;
        e[0] = p[2 * (s.n + l)] - p[2 * i];
        e[1] = p[2 * (s.n + l) + 1] - p[2 * i + 1];
        e[2 + colour_[l]] = 1.f;
        e[2 + s.colours + shape_[l]] = 1.f;
      }
      float* e = o + s.others_off;
      for (int k = 0; k < s.n; ++k) {
        if (k == i) continue;
        e[0] = p[2 * k] - p[2 * i];
        e[1] = p[2 * k + 1] - p[2 * i + 1];
        e[2] = v[2 * k];
        e[3] = v[2 * k + 1];
        e[4] = std::cos(gaze_[k]);
        e[5] = std::sin(gaze_[k]);
        e += 6;
      }
      const Goal& g = goals_[i];
      float* q = o + s.goal_off;
      q[g.type] = 1.f;
      q[3 + (g.target < i ? g.target : g.target - 1)] = 1.f;
      if (g.landmark >= 0) {
        q[3 + (s.n - 1) + colour_[g.landmark]] = 1.f;
        q[3 + (s.n - 1) + s.colours + shape_[g.landmark]] = 1.f;
      }
      float* msg = s.messages_in_obs ? o + s.msg_off : io.goal + i * s.goal_n;
      WriteMessages(said_, s.n, i, s.vocab, io.delivery, msg);
      if (io.labels) {  // agent i's private goal (what its utterances should convey)
        io.labels[3 * i] = g.type;
        io.labels[3 * i + 1] = g.landmark >= 0 ? colour_[g.landmark] : -1;
        io.labels[3 * i + 2] = g.landmark >= 0 ? shape_[g.landmark] : -1;
      }
    }
  }

  const Mordatch& spec_;
  World world_;
  int colour_[kMaxLandmarks] = {}, shape_[kMaxLandmarks] = {};
  Goal goals_[kMaxAgents];
  float gaze_[kMaxAgents] = {};
  int32_t said_[kMaxAgents] = {};
  bool spoke_to_any_[kMaxAgents] = {};
  int steps_ = 0;
  float sums_[kMetrics] = {};
};

bool MordatchEnv::Render(render::Canvas& c) const {
  const Mordatch& s = spec_;
  BeginFrame(c, s.world.walls);
  const float* p = world_.pos();
  for (int l = 0; l < s.m; ++l)
    DrawLandmark(c, p[2 * (s.n + l)], p[2 * (s.n + l) + 1], world_.body(s.n + l).size, static_cast<Shape>(shape_[l]),
                 ColourRgb(colour_[l]));
  for (int k = 0; k < s.n; ++k) {  // what each goal asks of its target, dashed in the landmark's colour
    const Goal& g = goals_[k];
    if (g.landmark < 0) continue;
    const int j = g.target, l = s.n + g.landmark;
    c.Line(p[2 * j], p[2 * j + 1], p[2 * l], p[2 * l + 1], ColourRgb(colour_[g.landmark]), 1.2, true);
  }
  for (int k = 0; k < s.n; ++k) {
    const float x = p[2 * k], y = p[2 * k + 1], r = world_.body(k).size;
    c.Line(x, y, x + 3.f * r * std::cos(gaze_[k]), y + 3.f * r * std::sin(gaze_[k]), {0.1, 0.1, 0.1}, 1.5);
    DrawAgent(c, x, y, r, {0.35, 0.35, 0.35}, std::to_string(k));
    if (said_[k] >= 0) DrawUtterance(c, x, y, r, said_[k], spoke_to_any_[k]);
  }
  char line[128];
  std::snprintf(line, sizeof(line), "particles/mordatch  step %d", steps_);
  c.TextPx(8, 18, line, 13, {0.1, 0.1, 0.1});
  for (int k = 0; k < s.n; ++k) {
    const Goal& g = goals_[k];
    if (g.type == static_cast<int>(GoalType::kNothing))
      std::snprintf(line, sizeof(line), "%d's goal: agent %d stays still", k, g.target);
    else
      std::snprintf(line, sizeof(line), "%d's goal: agent %d %s %s %s", k, g.target,
                    g.type == static_cast<int>(GoalType::kGoto) ? "goes to" : "looks at", ColourName(colour_[g.landmark]),
                    ShapeName(shape_[g.landmark]));
    c.TextPx(8, c.height() - 10 - 16 * (s.n - 1 - k), line, 12, {0.15, 0.15, 0.15});
  }
  return true;
}

std::unique_ptr<scenarios::Env> Mordatch::MakeEnv(uint64_t seed) const {
  return std::make_unique<MordatchEnv>(*this, seed);
}

}  // namespace

ParamTable MordatchTable() {
  ParamTable t;
  t.Int("num_agents", 3, 2, kMaxAgents, "agents (each has a goal about another agent)")
      .Int("num_landmarks", 3, 1, kMaxLandmarks, "landmarks, each a distinct (colour, shape); at most num_colours * num_shapes")
      .Int("num_colours", 3, 1, kMaxColours, "landmark colours: red, green, blue (the first n)")
      .Int("num_shapes", 2, 1, kMaxShapes, "landmark shapes: circle, square, triangle (the first n)")
      .Int("vocab_size", 20, 1, 64, "symbols an agent can say")
      .Bool("silence", true, "add a 'say nothing' symbol (reads as zeros, costs nothing)")
      .Choice("movement", "discrete", {"discrete", "continuous"}, "Discrete(5) moves or Box(2) forces in [-1, 1]")
      .Choice("gaze", "discrete", {"discrete", "continuous"}, "8 gaze directions, or an angle pi * a, a in [-1, 1]")
      .Choice("message_channel", "goal", {"goal", "observation"},
              "received utterances on the goal channel (side information) or appended to the observation")
      .Choice("split", "train", {"train", "test", "all"},
              "goal compositions: training ones, the held-out test ones ((type + colour + shape) mod 3 == 0), or any")
      .Int("max_steps", 32, 1, 100000, "episode length (truncation)")
      .Float("movement_cost", 0.0, 0.0, 10.0, "reward cost per unit squared action norm (mean over agents)")
      .Float("utterance_cost", 0.0, 0.0, 10.0, "reward cost per non-silent utterance (mean over agents)")
      .Float("agent_size", 0.05, 0.005, 1.0, "agent radius")
      .Float("landmark_size", 0.05, 0.005, 1.0, "landmark inscribed radius");
  AddPhysicsParams(t, "box2d");
  return t;
}

scenarios::ScenarioPtr MakeMordatch(const Params& p, const std::string& path) {
  ValidatePhysics(p, path, static_cast<float>(std::max(p.Float("agent_size"), 2.0 * p.Float("landmark_size"))));
  const int n = static_cast<int>(p.Int("num_agents")), m = static_cast<int>(p.Int("num_landmarks"));
  const int C = static_cast<int>(p.Int("num_colours")), S = static_cast<int>(p.Int("num_shapes"));
  if (m > C * S)
    throw ConfigError(JoinPath(path, "num_landmarks"),
                      "must be at most num_colours * num_shapes = " + std::to_string(C * S) +
                          " (landmarks are distinct colour-shape pairs), got " + std::to_string(m));
  const std::string& split_name = p.Str("split");
  const Split split = split_name == "train" ? Split::kTrain : (split_name == "test" ? Split::kTest : Split::kAll);
  const bool fixed_shapes = p.Bool("solid_landmarks") && p.Str("contacts") == "box2d";
  // Feasibility: some choice of M distinct pairs (landmark l's shape fixed to l mod S when solid)
  // gives both goto and lookat an allowed landmark. Searched exhaustively: at most 9 slots x 9 pairs.
  bool feasible = false;
  {
    std::vector<int> pick(m, -1);
    std::function<bool(int, unsigned)> search = [&](int l, unsigned used) -> bool {
      if (l == m) {
        bool ok[2] = {false, false};
        for (int t = 0; t < 2; ++t)
          for (int q : pick) ok[t] = ok[t] || Allowed(split, t, q / S, q % S);
        return ok[0] && ok[1];
      }
      for (int q = 0; q < C * S; ++q) {
        if ((used >> q) & 1u) continue;
        if (fixed_shapes && q % S != l % S) continue;
        pick[l] = q;
        if (search(l + 1, used | (1u << q))) return true;
      }
      return false;
    };
    feasible = search(0, 0u);
  }
  if (!feasible)
    throw ConfigError(JoinPath(path, "split"),
                      "no set of " + std::to_string(m) + " landmarks gives both goto and lookat goals a \"" + split_name +
                          "\" composition with " + std::to_string(C) + " colour(s) and " + std::to_string(S) +
                          " shape(s); use more colours, shapes or landmarks, or \"split\": \"all\"");
  auto spec = std::make_shared<Mordatch>(ScenarioInfo{}, p);
  ScenarioInfo info;
  info.name = "particles/mordatch";
  const int V = spec->vocab;
  std::vector<int32_t> nvec;
  if (!spec->move_continuous) nvec.push_back(5);
  nvec.push_back(V + (spec->silence ? 1 : 0));
  if (!spec->gaze_continuous) nvec.push_back(kGazeDirections);
  for (int k = 0; k < n; ++k) {
    AgentSpec a;
    a.name = "agent_" + std::to_string(k);
    a.observation = Space::Box({spec->obs_n});
    a.goal = spec->goal_n > 0 ? Space::Box({spec->goal_n}, 0.f, 1.f) : Space::Empty();
    a.discrete_actions = Space::MultiDiscrete(nvec);
    a.continuous_actions = spec->cont_n > 0 ? Space::Box({spec->cont_n}, -1.f, 1.f) : Space::Empty();
    a.message_blocks = spec->goal_n > 0 ? n - 1 : 0;
    a.utterance_component = spec->move_continuous ? 0 : 1;
    a.silent_symbol = spec->silence ? V : -1;
    info.agents.push_back(a);
  }
  info.max_episode_steps = static_cast<int>(p.Int("max_steps"));
  info.metric_names = {"physical_reward", "goto_part",     "lookat_part",   "nothing_part",
                       "goto_share",      "lookat_share",  "nothing_share", "utterance_rate"};
  info.label_names = {"goal_type", "goal_colour", "goal_shape"};  // each agent's private goal
  info.label_values = {{"goto", "lookat", "nothing"}, {}, {}};
  for (int c = 0; c < C; ++c) info.label_values[1].push_back(ColourName(c));
  for (int k = 0; k < S; ++k) info.label_values[2].push_back(ShapeName(k));
  info.goal_doc = spec->goal_n > 0 ? "the other agents' last utterances, one-hot each (zeros: silent or withheld)"
                                   : "none (utterances are in the observation)";
  return std::make_shared<Mordatch>(std::move(info), p);
}

INFOBOT_REGISTER_SCENARIO(kMordatchRegistered, "particles/mordatch",
                          "Mordatch & Abbeel's game: private goals about other agents, gaze, utterances, shared reward",
                          MordatchTable(), &MakeMordatch);

}  // namespace infobot::particles
