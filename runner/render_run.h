// runner/render_run.h — `infobot render`: play episodes of a scenario and write each
// state as a PNG frame plus one animated GIF, drawn by the scenario's own Env::Render.
//
// The actions come from RenderOptions::actor: a trained policy (`infobot render --checkpoint`, see
// train_run.h) or, by default, the uniform random policy. The environment is seeded as instance 0
// of a VectorEnv with the same seed, so a render shows exactly the episode a run with that seed
// starts with.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace infobot::runner {

// What a trained policy computed for the actions it just chose, per agent (`infobot replay`).
struct AgentInsight {
  std::vector<std::vector<float>> probs;  // per discrete component: its action probabilities
  std::vector<float> mean, std;           // the Gaussian part's mean and standard deviation (box actions)
  float kl = 0;                           // the bottleneck's KL(p(z|s,g) || q(z|s)), nats (0 without one)
};
// A received message (a non-zero block of the listener's goal channel) and what the listener's
// gate made of it: its KL(pi(a|s,m) || pi(a|s)) against the habit, and whether it was delivered.
struct MessageMark {
  int listener = 0, speaker = 0;
  int symbol = -1;  // the block's largest entry (its one-hot symbol)
  float kl = 0;
  bool delivered = true;
};
struct StepInsight {
  std::vector<AgentInsight> agents;
  std::vector<MessageMark> messages;
  bool gated = false;  // a gate decided the deliveries (else every present message was delivered)
  double tau = 0;      // the gate's threshold
};

// Chooses one instance's actions from its observation and goal rows (EnvIO layout: agent after
// agent). The random policy is the default; checkpoint_play.h adapts a trained policy.
class ActionSource {
 public:
  virtual ~ActionSource() = default;
  virtual void EpisodeStart() {}
  virtual void Act(const float* obs, const float* goal, int32_t* discrete, float* continuous) = 0;
  // The delivery mask to step with (EnvIO::delivery), or nullptr for "deliver everything".
  virtual const uint8_t* Delivery() const { return nullptr; }
  virtual std::string Name() const = 0;  // "random policy", "checkpoint ... (greedy)"
  // What the last Act() computed, or nullptr when the source has nothing to show (the random policy).
  virtual const StepInsight* Insight() const { return nullptr; }
};

struct RenderOptions {
  std::string out_dir;  // created if missing
  uint64_t seed = 0;
  int episodes = 1;
  int max_frames = 0;   // 0: no limit beyond the episodes
  int size = 480;       // image side in pixels
  int frame_ms = 150;   // GIF delay per frame
  bool pngs = true;     // also write frame_NNN.png
  bool force = false;   // overwrite an earlier render in out_dir
  ActionSource* actor = nullptr;  // nullptr: the uniform random policy
};

struct RenderResult {
  std::vector<std::string> pngs;
  std::string gif;
  int frames = 0;
  std::vector<double> returns;  // per episode, mean over agents
  std::string actor;            // ActionSource::Name() of what chose the actions
};

// Throws ConfigError when the scenario has no renderer (path "TARGET") or out_dir already holds a
// render and !force (path "--out"), before writing anything; RuntimeError when a file cannot be
// written. The GIF appears only when complete (written to episode.gif.tmp, then renamed).
RenderResult RenderEpisodes(const scenarios::ScenarioPtr& scenario, const RenderOptions& options);

// The scenario named by `target`: a registered name, or an experiment / scenario JSON file (its
// "scenario" object, or the whole document if it has "name" and "params" only). `params` are
// name=value overrides (value read as JSON, else as a string), checked like any parameter.
scenarios::ScenarioPtr ScenarioFromTarget(const std::string& target, const std::vector<std::string>& params);

}  // namespace infobot::runner
