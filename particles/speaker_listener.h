// particles/speaker_listener.h — "particles/speaker_listener": MPE's simple_speaker_listener.
//
// A static speaker (agent 0, "speaker") sees the colour of the goal landmark and can only talk; a
// listener (agent 1, "listener") moves but is silent, and must reach the landmark the speaker names.
// Three landmarks (MPE's colours for this scenario), radius 0.04; agents radius 0.075; vocabulary 3.
// Reward, every step, to both agents: -2 || p_listener - p_goal ||^2. MPE's reward() gives each
// agent -d^2, and MPE marks this world collaborative (world.collaborative in
// simple_speaker_listener.py's current version), so its environment gives every agent the sum over
// the agents (shared_reward, multiagent/environment.py). Older MPE commits, without the flag, and
// PettingZoo, which ignores it, give each agent -d^2. No termination; truncated at `max_steps` (25).
//
//   speaker   observation [0, 3): the goal landmark's colour (RGB); actions MultiDiscrete{V}
//             (V + 1 with `silence`); goal channel empty.
//   listener  observation [0, 2) own velocity, [2, 8) the three landmarks relative to it,
//             [8, 8+V) the speaker's last utterance (message_channel "observation" only);
//             goal channel: the speaker's utterance, one-hot V (message_channel "goal");
//             actions MultiDiscrete{5} moves, or Box(2) with movement "continuous".
// Metrics: final_distance, mean_distance (listener to goal).
#pragma once

#include "scenarios/scenario.h"

namespace infobot::particles {

scenarios::ParamTable SpeakerListenerTable();
scenarios::ScenarioPtr MakeSpeakerListener(const scenarios::Params& p, const std::string& path);

}  // namespace infobot::particles
