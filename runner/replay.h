// runner/replay.h — `infobot replay`: plays episodes with an ActionSource (a trained policy, see
// checkpoint_play.h) and writes one self-contained HTML viewer (runner/assets/replay.html, with
// the episodes' data inline: no network access, opens from disk in any browser).
//
// Per step the page shows the scene (the scenario's own Env::Render, recorded as canvas commands:
// render/canvas.h, Record), each agent's action distribution and bottleneck KL, each received
// message's KL against the habit and whether the gate delivered it, the reward; per episode, the
// KL and reward over time. No LibTorch here: the insight comes from ActionSource::Insight().
#pragma once

#include <string>

#include "core/json_reader.h"
#include "runner/render_run.h"
#include "scenarios/scenario.h"

namespace infobot::runner {

struct ReplayOptions {
  std::string out_file;  // the .html file (its folder is created)
  uint64_t seed = 0;     // the environment instance's seed (instance 0 of a VectorEnv with it)
  int episodes = 1;
  int size = 480;        // the scene's side in pixels
  bool force = false;    // overwrite an existing out_file
  ActionSource* actor = nullptr;  // required
  Json header = Json::object();   // shown above the viewer: title, checkpoint, env_steps, config...
};

struct ReplayResult {
  std::string file;
  std::vector<int> lengths;     // per episode, steps
  std::vector<double> returns;  // per episode, mean over agents
  size_t bytes = 0;
};

// The page's data (what replay.html reads from its inline JSON), as text: {"cmds": [the distinct
// drawing commands], "header", "agents", "labels", "gate" ({"filters", "tau"} or null), "episodes": [{"frames": [[command index...]
// per state, length + 1 of them], "steps": [{"r", "a", "msg", "lab"} per step], "return",
// "length", "metrics"}]}. ConfigError when the scenario cannot draw itself (path "TARGET").
std::string RecordReplay(const scenarios::ScenarioPtr& scenario, const ReplayOptions& options, ReplayResult* result);

// The page around `data` (RecordReplay's text), every '<' escaped (\u003c) so that no text in the
// data can end or disturb its script block.
std::string ReplayPage(const std::string& data);

// RecordReplay, then the page written atomically to options.out_file. ConfigError (path "--out")
// when the file exists and !force; RuntimeError when it cannot be written.
ReplayResult WriteReplay(const scenarios::ScenarioPtr& scenario, const ReplayOptions& options);

}  // namespace infobot::runner
